//! The platforms an FMU carries binaries for: each one's directory name in FMI 2.0 and FMI 3.0,
//! its shared-library file names and the Rust target that builds it, and the cross build of
//! the platforms other than the host (docs/platforms.md).
//!
//! Names: FMI 3.0 (section 2.5.1.4.1) names a platform by its tuple `<arch>-<os>`
//! (`x86_64-linux`, `x86_64-windows`, `aarch64-linux`, `x86_64-darwin`, `aarch64-darwin`).
//! FMI 2.0 standardises `win32`, `win64`, `linux32`, `linux64`, `darwin32` and `darwin64` for
//! x86, and FMI 2.0.4 (section 2.3) says that any other platform uses the FMI 3.0 tuple: so
//! `aarch64-linux` and `aarch64-darwin` in the FMI 2.0 FMUs too.

use std::path::{Path, PathBuf};
use std::process::Command;

/// An operating system of the FMI platform names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Os {
    /// Linux with glibc.
    Linux,
    /// Windows.
    Windows,
    /// macOS.
    Darwin,
}

/// A processor architecture of the FMI platform names.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Arch {
    /// 32-bit x86.
    X86,
    /// 64-bit x86.
    X86_64,
    /// 64-bit ARM.
    Aarch64,
}

/// A platform: an operating system on an architecture.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Platform {
    /// The operating system.
    pub os: Os,
    /// The architecture.
    pub arch: Arch,
}

/// The platforms `--platforms all` builds: Linux and Windows on x86-64, Linux on ARM64.
pub const ALL: [Platform; 3] = [
    Platform::new(Os::Linux, Arch::X86_64),
    Platform::new(Os::Windows, Arch::X86_64),
    Platform::new(Os::Linux, Arch::Aarch64),
];

impl Platform {
    /// `os` on `arch`.
    pub const fn new(os: Os, arch: Arch) -> Self {
        Self { os, arch }
    }

    /// The platform of Rust's `target_os` and `target_arch` names, if FMI names it.
    pub fn from_rust(target_os: &str, target_arch: &str) -> Option<Self> {
        let os = match target_os {
            "linux" => Os::Linux,
            "windows" => Os::Windows,
            "macos" => Os::Darwin,
            _ => return None,
        };
        let arch = match target_arch {
            "x86" => Arch::X86,
            "x86_64" => Arch::X86_64,
            "aarch64" => Arch::Aarch64,
            _ => return None,
        };
        Some(Self { os, arch })
    }

    /// The platform this program was built for (the host's binaries are built by it).
    pub fn host() -> Result<Self, String> {
        Self::from_rust(std::env::consts::OS, std::env::consts::ARCH).ok_or_else(|| {
            format!(
                "FMI names no platform for {} on {}",
                std::env::consts::OS,
                std::env::consts::ARCH
            )
        })
    }

    /// The FMI 3.0 platform tuple, the directory under `binaries/` of an FMI 3.0 FMU.
    pub fn fmi3_dir(self) -> String {
        let arch = match self.arch {
            Arch::X86 => "x86",
            Arch::X86_64 => "x86_64",
            Arch::Aarch64 => "aarch64",
        };
        let os = match self.os {
            Os::Linux => "linux",
            Os::Windows => "windows",
            Os::Darwin => "darwin",
        };
        format!("{arch}-{os}")
    }

    /// The directory under `binaries/` of an FMI 2.0 FMU: the standardised x86 names, else
    /// the FMI 3.0 tuple (FMI 2.0.4, section 2.3).
    pub fn fmi2_dir(self) -> String {
        match (self.os, self.arch) {
            (Os::Windows, Arch::X86) => "win32".into(),
            (Os::Windows, Arch::X86_64) => "win64".into(),
            (Os::Linux, Arch::X86) => "linux32".into(),
            (Os::Linux, Arch::X86_64) => "linux64".into(),
            (Os::Darwin, Arch::X86) => "darwin32".into(),
            (Os::Darwin, Arch::X86_64) => "darwin64".into(),
            _ => self.fmi3_dir(),
        }
    }

    /// The file name of the model `id`'s binary in the FMU (`ID.so`, `ID.dll`, `ID.dylib`).
    pub fn fmu_file(self, id: &str) -> String {
        match self.os {
            Os::Linux => format!("{id}.so"),
            Os::Windows => format!("{id}.dll"),
            Os::Darwin => format!("{id}.dylib"),
        }
    }

    /// The file name cargo gives the cdylib of the library `lib_name`.
    pub fn cargo_file(self, lib_name: &str) -> String {
        match self.os {
            Os::Linux => format!("lib{lib_name}.so"),
            Os::Windows => format!("{lib_name}.dll"),
            Os::Darwin => format!("lib{lib_name}.dylib"),
        }
    }

    /// The Rust target triple that builds the platform's binaries (GNU toolchains on Linux and
    /// Windows: Debian's mingw-w64 links the DLL, so it needs no Microsoft tools).
    pub fn rust_target(self) -> &'static str {
        match (self.os, self.arch) {
            (Os::Linux, Arch::X86) => "i686-unknown-linux-gnu",
            (Os::Linux, Arch::X86_64) => "x86_64-unknown-linux-gnu",
            (Os::Linux, Arch::Aarch64) => "aarch64-unknown-linux-gnu",
            (Os::Windows, Arch::X86) => "i686-pc-windows-gnu",
            (Os::Windows, Arch::X86_64) => "x86_64-pc-windows-gnu",
            (Os::Windows, Arch::Aarch64) => "aarch64-pc-windows-gnullvm",
            (Os::Darwin, Arch::X86) => "i686-apple-darwin",
            (Os::Darwin, Arch::X86_64) => "x86_64-apple-darwin",
            (Os::Darwin, Arch::Aarch64) => "aarch64-apple-darwin",
        }
    }

    /// The C compiler that links the platform's binaries in a cross build from Debian.
    pub fn cross_linker(self) -> Option<&'static str> {
        match (self.os, self.arch) {
            (Os::Windows, Arch::X86_64) => Some("x86_64-w64-mingw32-gcc"),
            (Os::Linux, Arch::Aarch64) => Some("aarch64-linux-gnu-gcc"),
            (Os::Linux, Arch::X86_64) => Some("x86_64-linux-gnu-gcc"),
            _ => None,
        }
    }
}

impl std::fmt::Display for Platform {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.write_str(&self.fmi3_dir())
    }
}

impl std::str::FromStr for Platform {
    type Err = String;
    /// A platform by its FMI 3.0 tuple (`x86_64-windows`).
    fn from_str(s: &str) -> Result<Self, String> {
        [Os::Linux, Os::Windows, Os::Darwin]
            .into_iter()
            .flat_map(|os| [Arch::X86, Arch::X86_64, Arch::Aarch64].map(|a| Platform::new(os, a)))
            .find(|p| p.fmi3_dir() == s)
            .ok_or_else(|| {
                format!("unknown platform '{s}' (an FMI 3.0 tuple such as x86_64-windows)")
            })
    }
}

/// What a cross build needs: Debian's Rust toolchain with the standard library's source
/// (rustc-web, cargo-web, rust-web-src: its std is built for each target with
/// `-Zbuild-std`, since rustup's targets cannot be fetched here) and each target's linker.
/// `FMU_CROSS_CARGO` and `FMU_CROSS_RUSTC` name another cargo and rustc.
pub struct CrossToolchain {
    cargo: PathBuf,
    rustc: PathBuf,
}

/// The Debian packages a cross build of `ALL` needs (scripts/setup-cross.sh installs them).
pub const CROSS_PACKAGES: &str = "rustc-web cargo-web rust-web-src gcc-mingw-w64-x86-64 \
                                  gcc-aarch64-linux-gnu libc6-dev-arm64-cross";

impl CrossToolchain {
    /// Finds the toolchain for `targets`, or says what to install.
    pub fn find(targets: &[Platform]) -> Result<Self, String> {
        let env_or = |var: &str, default: &str| {
            std::env::var_os(var)
                .map(PathBuf::from)
                .unwrap_or_else(|| default.into())
        };
        Self::find_at(
            env_or("FMU_CROSS_CARGO", "/usr/bin/cargo"),
            env_or("FMU_CROSS_RUSTC", "/usr/bin/rustc"),
            targets,
        )
    }

    /// [`CrossToolchain::find`] with the cargo and rustc given.
    pub fn find_at(cargo: PathBuf, rustc: PathBuf, targets: &[Platform]) -> Result<Self, String> {
        let hint = format!(
            "cross builds need Debian's packages {CROSS_PACKAGES} (bash scripts/setup-cross.sh \
             installs them)"
        );
        for tool in [&cargo, &rustc] {
            if !tool.is_file() {
                return Err(format!("{} is missing: {hint}", tool.display()));
            }
        }
        let sysroot = Command::new(&rustc)
            .args(["--print", "sysroot"])
            .output()
            .map_err(|e| format!("cannot run {}: {e}", rustc.display()))?;
        let sysroot = PathBuf::from(String::from_utf8_lossy(&sysroot.stdout).trim());
        let library = sysroot.join("lib/rustlib/src/rust/library");
        if !library.join("std").is_dir() {
            return Err(format!(
                "the standard library's source ({}) is missing: {hint}",
                library.display()
            ));
        }
        for t in targets {
            if let Some(linker) = t.cross_linker() {
                if !on_path(linker) {
                    return Err(format!("{linker} (the linker for {t}) is missing: {hint}"));
                }
            }
        }
        Ok(Self { cargo, rustc })
    }

    /// Builds the cdylibs `packages` for `targets` in one cargo run, into
    /// `<target dir>/cross/<triple>/release/`; returns that directory per target.
    pub fn build(
        &self,
        packages: &[&str],
        targets: &[Platform],
        workspace: &Path,
        target_dir: &Path,
    ) -> Result<Vec<PathBuf>, String> {
        let dir = target_dir.join("cross");
        let mut cmd = Command::new(&self.cargo);
        cmd.current_dir(workspace)
            .args(["build", "--release", "--lib", "--locked"])
            .arg("--target-dir")
            .arg(&dir)
            .arg("-Zbuild-std=std,panic_unwind,panic_abort")
            // Debian's rustc is a release compiler: this lets it build its own std.
            .env("RUSTC_BOOTSTRAP", "1")
            .env("RUSTC", &self.rustc)
            // The symbol table only (the exported functions stay): 25 % smaller binaries.
            .env("CARGO_PROFILE_RELEASE_STRIP", "symbols")
            // rustup's variables would not apply to this cargo.
            .env_remove("RUSTUP_TOOLCHAIN")
            .env_remove("CARGO_TARGET_DIR");
        for p in packages {
            cmd.args(["-p", p]);
        }
        for t in targets {
            cmd.args(["--target", t.rust_target()]);
            if let Some(linker) = t.cross_linker() {
                let var = format!(
                    "CARGO_TARGET_{}_LINKER",
                    t.rust_target().to_uppercase().replace('-', "_")
                );
                cmd.env(var, linker);
            }
        }
        let status = cmd
            .status()
            .map_err(|e| format!("cannot run {}: {e}", self.cargo.display()))?;
        if !status.success() {
            return Err(format!(
                "the cross build for {} failed: {status}",
                targets
                    .iter()
                    .map(Platform::to_string)
                    .collect::<Vec<_>>()
                    .join(", ")
            ));
        }
        Ok(targets
            .iter()
            .map(|t| dir.join(t.rust_target()).join("release"))
            .collect())
    }
}

fn on_path(program: &str) -> bool {
    std::env::var_os("PATH")
        .is_some_and(|paths| std::env::split_paths(&paths).any(|d| d.join(program).is_file()))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn each_standard_names_the_platforms_as_it_says() {
        // (Rust's target_os, target_arch) -> FMI 2.0 directory, FMI 3.0 tuple, binary.
        let cases = [
            ("linux", "x86_64", "linux64", "x86_64-linux", "M.so"),
            ("windows", "x86_64", "win64", "x86_64-windows", "M.dll"),
            ("linux", "aarch64", "aarch64-linux", "aarch64-linux", "M.so"),
            ("macos", "x86_64", "darwin64", "x86_64-darwin", "M.dylib"),
            (
                "macos",
                "aarch64",
                "aarch64-darwin",
                "aarch64-darwin",
                "M.dylib",
            ),
            ("windows", "x86", "win32", "x86-windows", "M.dll"),
            ("linux", "x86", "linux32", "x86-linux", "M.so"),
        ];
        for (os, arch, fmi2, fmi3, file) in cases {
            let p = Platform::from_rust(os, arch).unwrap();
            assert_eq!(p.fmi2_dir(), fmi2, "{os} {arch}");
            assert_eq!(p.fmi3_dir(), fmi3, "{os} {arch}");
            assert_eq!(p.fmu_file("M"), file, "{os} {arch}");
            assert_eq!(fmi3.parse::<Platform>(), Ok(p));
        }
        assert_eq!(Platform::from_rust("freebsd", "x86_64"), None);
        assert_eq!(Platform::from_rust("linux", "riscv64"), None);
        assert!("x86_64-beos".parse::<Platform>().is_err());
    }

    #[test]
    fn cargo_names_the_cdylibs_as_each_platform_does() {
        let p = |s: &str| s.parse::<Platform>().unwrap();
        assert_eq!(p("x86_64-linux").cargo_file("m"), "libm.so");
        assert_eq!(p("x86_64-windows").cargo_file("m"), "m.dll");
        assert_eq!(p("aarch64-darwin").cargo_file("m"), "libm.dylib");
        assert_eq!(p("x86_64-windows").rust_target(), "x86_64-pc-windows-gnu");
        assert_eq!(
            p("aarch64-linux").rust_target(),
            "aarch64-unknown-linux-gnu"
        );
        assert_eq!(p("aarch64-darwin").rust_target(), "aarch64-apple-darwin");
    }

    #[test]
    fn a_missing_cross_toolchain_says_what_to_install() {
        let e = CrossToolchain::find_at(
            "/nonexistent/cargo".into(),
            "/nonexistent/rustc".into(),
            &ALL[1..],
        )
        .err()
        .expect("no toolchain there");
        assert!(e.contains("/nonexistent/cargo is missing"), "{e}");
        assert!(
            e.contains("scripts/setup-cross.sh") && e.contains("rust-web-src"),
            "{e}"
        );
    }

    #[test]
    fn the_host_is_a_named_platform_here() {
        let host = Platform::host().unwrap();
        assert!(host.rust_target().contains(std::env::consts::ARCH));
    }
}
