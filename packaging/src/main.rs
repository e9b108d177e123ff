//! `cargo run --release -p packaging` builds the FMU `target/fmu/FlappingWing.fmu`:
//!
//! 1. `cargo build --release --lib -p flapping-wing` (the cdylib) with the same cargo;
//! 2. modelDescription.xml from the variable table;
//! 3. the default experiment simulated in-process through the same `Instance` code, as the
//!    reference result `documentation/FlappingWing_ref.csv`;
//! 4. the zip: modelDescription.xml, binaries/linux64/FlappingWing.so,
//!    documentation/index.html, documentation/FlappingWing_ref.csv.
//!
//! Other modes:
//! - `--write-model-description PATH`: writes the generated modelDescription.xml only;
//! - `--write-reference PATH`: writes the reference CSV only (tests/reference/ is made so);
//! - `--print-cycle-means`: prints the library's constant-speed cycle means as JSON;
//! - `--print-variables`: prints the variable table as Markdown.

use std::io::Write;
use std::path::{Path, PathBuf};
use std::process::{Command, ExitCode};

use flapping_wing::fmi2::VehicleFmu;
use flapping_wing::model::{cycle, Params, Vehicle};
use fmi2_slave::{reference, xml, Model};

fn workspace_root() -> PathBuf {
    Path::new(env!("CARGO_MANIFEST_DIR"))
        .parent()
        .expect("packaging/ is inside the workspace")
        .to_path_buf()
}

fn target_dir() -> PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(PathBuf::from)
        .unwrap_or_else(|| workspace_root().join("target"))
}

fn build_cdylib() -> Result<PathBuf, String> {
    let cargo = std::env::var_os("CARGO").unwrap_or_else(|| "cargo".into());
    let status = Command::new(cargo)
        .args(["build", "--release", "--lib", "-p", "flapping-wing"])
        .current_dir(workspace_root())
        .status()
        .map_err(|e| format!("cannot run cargo: {e}"))?;
    if !status.success() {
        return Err(format!("cargo build of the cdylib failed: {status}"));
    }
    let so = target_dir().join("release").join("libflapping_wing.so");
    if so.is_file() {
        Ok(so)
    } else {
        Err(format!("the cdylib {} was not built", so.display()))
    }
}

fn documentation() -> String {
    let (t0, t1, h) = VehicleFmu::DEFAULT_EXPERIMENT;
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>FlappingWing</title></head><body>\n\
         <h1>FlappingWing FMU</h1>\n\
         <p>Flapping-wing micro air vehicle of Madangopal, Khan and Agrawal (J. Mech. Design 127, 2005): a crank \
         drives two four-bar linkages that flap the wings; rigid-link dynamics, DeLaurier's strip aerodynamics and \
         tension springs. FMI 2.0 model exchange and co-simulation, linux64, version {}.</p>\n\
         <p>Default: torque-driven by the input <code>crankTorque</code>, integrated with an adaptive Dormand-Prince \
         5(4) method across each communication step. With <code>prescribedSpeed</code> = true the crank turns at \
         2&pi;&middot;<code>flappingFrequency</code> and <code>loadTorque</code> is the torque the motor must supply.</p>\n\
         <p>Default experiment: {t0} s to {t1} s, step {h} s; its result is <code>FlappingWing_ref.csv</code>.</p>\n\
         <h2>Variables</h2>\n<pre>\n{}</pre>\n</body></html>\n",
        env!("CARGO_PKG_VERSION"),
        xml::variables_markdown::<VehicleFmu>().replace('&', "&amp;").replace('<', "&lt;").replace('>', "&gt;")
    )
}

fn write_fmu(so: &Path, out: &Path) -> Result<(), String> {
    let file = std::fs::File::create(out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    let binary = std::fs::read(so).map_err(|e| format!("{}: {e}", so.display()))?;
    let entries: [(&str, Vec<u8>); 4] = [
        (
            "modelDescription.xml",
            xml::model_description::<VehicleFmu>().into_bytes(),
        ),
        ("binaries/linux64/FlappingWing.so", binary),
        ("documentation/index.html", documentation().into_bytes()),
        (
            "documentation/FlappingWing_ref.csv",
            reference::default_experiment_csv::<VehicleFmu>()?.into_bytes(),
        ),
    ];
    for (name, bytes) in entries {
        zip.start_file(name, opts)
            .map_err(|e| format!("zip {name}: {e}"))?;
        zip.write_all(&bytes)
            .map_err(|e| format!("zip {name}: {e}"))?;
    }
    zip.finish().map_err(|e| format!("zip: {e}"))?;
    Ok(())
}

fn cycle_means() -> Result<String, String> {
    // At constant speed J_drive has no effect, so the FMU's defaults give the library's means.
    let v = Vehicle::new(Params::default()).map_err(|e| e.to_string())?;
    let s = cycle::constant_speed_cycle(&v, cycle::DEFAULT_SAMPLES).summary;
    Ok(serde_json::json!({
        "samples": s.samples,
        "crank_speed": s.crank_speed,
        "mean_lift": s.mean_lift,
        "mean_thrust": s.mean_thrust,
        "mean_load": s.mean_load,
        "max_load": s.max_load,
        "mean_crank_power": s.mean_crank_power,
        "mean_aero_power": s.mean_aero_power,
    })
    .to_string())
}

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    match args.iter().map(String::as_str).collect::<Vec<_>>().as_slice() {
        [] => {
            let so = build_cdylib()?;
            let dir = target_dir().join("fmu");
            std::fs::create_dir_all(&dir).map_err(|e| format!("{}: {e}", dir.display()))?;
            let out = dir.join(format!("{}.fmu", VehicleFmu::MODEL_IDENTIFIER));
            write_fmu(&so, &out)?;
            println!("wrote {}", out.display());
            Ok(())
        }
        ["--write-model-description", path] => std::fs::write(path, xml::model_description::<VehicleFmu>()).map_err(|e| format!("{path}: {e}")),
        ["--write-reference", path] => std::fs::write(path, reference::default_experiment_csv::<VehicleFmu>()?).map_err(|e| format!("{path}: {e}")),
        ["--print-cycle-means"] => {
            println!("{}", cycle_means()?);
            Ok(())
        }
        ["--print-variables"] => {
            print!("{}", xml::variables_markdown::<VehicleFmu>());
            Ok(())
        }
        other => Err(format!(
            "unknown arguments {other:?}; expected none, --write-model-description PATH, --write-reference PATH, --print-cycle-means or --print-variables"
        )),
    }
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("packaging: {e}");
            ExitCode::FAILURE
        }
    }
}
