//! What building an FMU takes, for any [`Model`]: the workspace's paths, the cdylib build
//! with the same cargo, and the zip (modelDescription.xml from the table, the binary, the
//! documentation and the default experiment's reference result).
//!
//! The bindings (`flapping-wing-fmu`, `dc-motor-drive-fmu`) are rlibs without exported
//! symbols, so the one `packaging` executable links both; the `fmi2*` symbols are only in the
//! cdylib-only crates it builds (`flapping-wing-cdylib`, `dc-motor-drive-cdylib`).

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod icons;
pub mod platforms;
pub mod ssp;

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::Command;

use fmi_export::{reference, xml, xml3, Model};
use platforms::{CrossToolchain, Platform};

/// The workspace root (the parent of `packaging/`).
pub fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("packaging/ is inside the workspace")
        .to_path_buf()
}

/// The cargo target directory (`CARGO_TARGET_DIR` or `target/`).
pub fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("target"))
}

/// The cargo that runs this program (or `cargo`).
pub fn cargo() -> std::ffi::OsString {
    std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into())
}

/// `cargo build --release --lib -p PACKAGE` for the host; returns the path of the cdylib.
pub fn build_cdylib(package: &str, lib_name: &str) -> Result<PathBuf, String> {
    let status = Command::new(cargo())
        .args(["build", "--release", "--lib", "-p", package])
        .current_dir(workspace_root())
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if !status.success() {
        return Err(format!(
            "cargo build of the cdylib {package} failed: {status}"
        ));
    }
    let so = target_dir()
        .join("release")
        .join(Platform::host()?.cargo_file(lib_name));
    if so.is_file() {
        Ok(so)
    } else {
        Err(format!("the cdylib {} was not built", so.display()))
    }
}

/// One binary of an FMU: the platform it runs on and the built file.
#[derive(Debug, Clone)]
pub struct Binary {
    /// The platform.
    pub platform: Platform,
    /// The cdylib cargo wrote.
    pub path: PathBuf,
}

/// Builds the cdylibs `crates` (package, library name) for `platforms`: the host's with the
/// same cargo (as `build_cdylib`), the others in one cross build ([`CrossToolchain`]).
/// Returns each crate's binaries in the order of `platforms`.
pub fn build_binaries(
    crates: &[(&str, &str)],
    platforms: &[Platform],
) -> Result<Vec<Vec<Binary>>, String> {
    let host = Platform::host()?;
    let cross: Vec<Platform> = platforms.iter().copied().filter(|p| *p != host).collect();
    let cross_dirs = if cross.is_empty() {
        Vec::new()
    } else {
        let toolchain = CrossToolchain::find(&cross)?;
        let packages: Vec<&str> = crates.iter().map(|c| c.0).collect();
        toolchain.build(&packages, &cross, &workspace_root(), &target_dir())?
    };
    crates
        .iter()
        .map(|&(package, lib_name)| {
            platforms
                .iter()
                .map(|&platform| {
                    let path = if platform == host {
                        build_cdylib(package, lib_name)?
                    } else {
                        let i = cross
                            .iter()
                            .position(|p| *p == platform)
                            .expect("a cross target");
                        cross_dirs[i].join(platform.cargo_file(lib_name))
                    };
                    if path.is_file() {
                        Ok(Binary { platform, path })
                    } else {
                        Err(format!("the cdylib {} was not built", path.display()))
                    }
                })
                .collect()
        })
        .collect()
}

/// The zip entries of `binaries` under `binaries/<dir>/ID.<ext>`, `dir` the platform's name
/// in the standard (`fmi2_dir` or `fmi3_dir`).
fn binary_entries(
    id: &str,
    binaries: &[Binary],
    dir: impl Fn(Platform) -> String,
) -> Result<Vec<(String, Vec<u8>)>, String> {
    binaries
        .iter()
        .map(|b| {
            let bytes = std::fs::read(&b.path).map_err(|e| format!("{}: {e}", b.path.display()))?;
            Ok((
                format!("binaries/{}/{}", dir(b.platform), b.platform.fmu_file(id)),
                bytes,
            ))
        })
        .collect()
}

/// Escapes text for HTML.
pub fn html_escape(s: &str) -> String {
    s.replace('&', "&amp;")
        .replace('<', "&lt;")
        .replace('>', "&gt;")
}

/// Writes `out`: modelDescription.xml, model.png (`icon`), each of `binaries` under
/// binaries/<FMI 2.0 platform>/ (linux64/ID.so, win64/ID.dll, aarch64-linux/ID.so),
/// documentation/index.html (`html`) and documentation/ID_ref.csv (the default experiment).
pub fn write_fmu<M: Model>(
    binaries: &[Binary],
    out: &Path,
    html: &str,
    icon: &[u8],
) -> Result<(), String> {
    let id = M::MODEL_IDENTIFIER;
    let mut entries: Vec<(String, Vec<u8>)> = vec![
        (
            "modelDescription.xml".into(),
            xml::model_description::<M>().into_bytes(),
        ),
        ("model.png".into(), icon.to_vec()),
    ];
    entries.extend(binary_entries(id, binaries, Platform::fmi2_dir)?);
    entries.extend([
        ("documentation/index.html".into(), html.as_bytes().to_vec()),
        (
            format!("documentation/{id}_ref.csv"),
            reference::default_experiment_csv::<M>()?.into_bytes(),
        ),
    ]);
    write_zip(out, entries)
}

/// Writes the FMI 3.0 FMU `out`: modelDescription.xml (FMI 3.0), terminalsAndIcons/ (the
/// terminals and the icon of `look`), each of `binaries` under binaries/<platform tuple>/
/// (the same binaries: each exports both standards' functions), documentation/index.html and
/// documentation/ID_ref.csv.
pub fn write_fmu3<M: Model>(
    binaries: &[Binary],
    out: &Path,
    html: &str,
    look: &Look,
) -> Result<(), String> {
    let id = M::MODEL_IDENTIFIER;
    let mut entries: Vec<(String, Vec<u8>)> = vec![
        (
            "modelDescription.xml".into(),
            xml3::model_description::<M>().into_bytes(),
        ),
        (
            "terminalsAndIcons/terminalsAndIcons.xml".into(),
            look.terminals.as_bytes().to_vec(),
        ),
        ("terminalsAndIcons/icon.png".into(), look.icon.clone()),
    ];
    entries.extend(binary_entries(id, binaries, Platform::fmi3_dir)?);
    entries.extend([
        ("documentation/index.html".into(), html.as_bytes().to_vec()),
        (
            format!("documentation/{id}_ref.csv"),
            reference::default_experiment_csv::<M>()?.into_bytes(),
        ),
    ]);
    write_zip(out, entries)
}

/// Writes the zip `out` with `entries` (name, bytes) in that order, each deflated. The zip
/// crate's default timestamp (1980-01-01, no `time` feature) makes the file reproducible.
pub fn write_zip(
    out: &Path,
    entries: impl IntoIterator<Item = (String, Vec<u8>)>,
) -> Result<(), String> {
    let file = std::fs::File::create(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), opts)
            .map_err(|e| format!("zip {name}: {e}"))?;
        zip.write_all(&bytes)
            .map_err(|e| format!("zip {name}: {e}"))?;
    }
    zip.finish().map_err(|e| format!("zip: {e}"))?;
    Ok(())
}

/// What an FMU shows a tool: its icon (PNG) and its FMI 3.0 terminalsAndIcons.xml.
pub struct Look {
    /// The icon, `model.png` (FMI 2.0) and `terminalsAndIcons/icon.png` (FMI 3.0).
    pub icon: Vec<u8>,
    /// `terminalsAndIcons/terminalsAndIcons.xml`.
    pub terminals: String,
}

/// Writes `<dir>/ID.fmu` (FMI 2.0) and `<dir>/fmi3/ID.fmu` (FMI 3.0) with `binaries`;
/// returns their paths.
pub fn package<M: Model>(
    binaries: &[Binary],
    html: &str,
    look: &Look,
    dir: &Path,
) -> Result<[PathBuf; 2], String> {
    let dir3 = dir.join("fmi3");
    std::fs::create_dir_all(&dir3).map_err(|e| format!("{}: {e}", dir3.display()))?;
    let out = dir.join(format!("{}.fmu", M::MODEL_IDENTIFIER));
    write_fmu::<M>(binaries, &out, html, &look.icon)?;
    let out3 = dir3.join(format!("{}.fmu", M::MODEL_IDENTIFIER));
    write_fmu3::<M>(binaries, &out3, html, look)?;
    Ok([out, out3])
}
