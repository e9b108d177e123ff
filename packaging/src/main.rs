//! `cargo run --release -p packaging` builds both FMUs, `target/fmu/FlappingWing.fmu` and
//! `target/fmu/DcMotorDrive.fmu`. This one executable links both bindings (`flapping-wing-fmu`,
//! `dc-motor-drive-fmu`): they are rlibs without exported symbols. Each FMU is:
//!
//! 1. `cargo build --release --lib -p <cdylib crate>` (`flapping-wing-cdylib`,
//!    `dc-motor-drive-cdylib`) with the same cargo;
//! 2. modelDescription.xml from the variable table;
//! 3. the default experiment simulated in-process through the same `Instance` code, as the
//!    reference result `documentation/<ID>_ref.csv`;
//! 4. the zip: modelDescription.xml, binaries/linux64/<ID>.so, documentation/index.html,
//!    documentation/<ID>_ref.csv.
//!
//! Then it writes the SSP package `target/ssp/FlappingVehicle.ssp` from both FMUs and the
//! connection list of [`packaging::ssp`].
//!
//! Other modes, for the vehicle by default or for `--model FlappingWing|DcMotorDrive`:
//! - `--write-model-description PATH`: writes the generated modelDescription.xml only;
//! - `--write-reference PATH`: writes the reference CSV only (tests/reference/ is made so);
//! - `--print-variables`: prints the variable table as Markdown;
//! - `--print-cycle-means` (vehicle only): prints the library's constant-speed cycle means as JSON.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

use std::process::ExitCode;

use dc_motor_drive_fmu::DriveFmu;
use flapping_wing::model::{cycle, Params, Vehicle};
use flapping_wing_fmu::VehicleFmu;
use fmi2_slave::{xml, Model};
use packaging::{common_mode, html_escape, package, target_dir};

/// documentation/index.html of FlappingWing.fmu.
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
        html_escape(&xml::variables_markdown::<VehicleFmu>())
    )
}

/// documentation/index.html of DcMotorDrive.fmu.
fn drive_documentation() -> String {
    let (t0, t1, h) = DriveFmu::DEFAULT_EXPERIMENT;
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>DcMotorDrive</title></head><body>\n\
         <h1>DcMotorDrive FMU</h1>\n\
         <p>Battery-fed coreless DC motor with gearbox, the drive of the flapping-wing vehicle: FAULHABER 1524 T 003 SR, \
         45:1 gearbox at 70 % efficiency, 1S 240 mAh LiPo (sources in the workspace's motor/README.md). Average-value PWM \
         (duty = throttle clamped to [0, 1]), inductance neglected, smooth Coulomb friction, lossy gearbox. The open-circuit \
         voltage table of the cell stays at its sourced default (it is not a parameter). FMI 2.0 model exchange and \
         co-simulation, linux64, version {}.</p>\n\
         <p>Inputs <code>crankSpeed</code> and <code>throttle</code>, held over a communication step (or extrapolated \
         linearly after fmi2SetRealInputDerivatives). Continuous states: <code>stateOfCharge</code> and the energies \
         <code>batteryEnergy</code> = <code>batteryLoss</code> + <code>copperLoss</code> + <code>frictionLoss</code> + \
         <code>gearLoss</code> + <code>shaftWork</code>, integrated with an adaptive Dormand-Prince 5(4) method across \
         each communication step. Connect <code>crankTorque</code> to the vehicle's <code>crankTorque</code>, the \
         vehicle's <code>crankSpeed</code> to <code>crankSpeed</code>, and set the vehicle's <code>driveInertia</code> to \
         <code>reflectedInertia</code>.</p>\n\
         <p>Default experiment: {t0} s to {t1} s, step {h} s, inputs at their start values (crankSpeed 0: a stalled crank \
         at throttle 0.843); its result is <code>DcMotorDrive_ref.csv</code>.</p>\n\
         <h2>Variables</h2>\n<pre>\n{}</pre>\n</body></html>\n",
        env!("CARGO_PKG_VERSION"),
        html_escape(&xml::variables_markdown::<DriveFmu>())
    )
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
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    match args.as_slice() {
        [] => {
            let out = package::<VehicleFmu>(
                "flapping-wing-cdylib",
                "flapping_wing_cdylib",
                &documentation(),
            )?;
            println!("wrote {}", out.display());
            let drive = package::<DriveFmu>(
                "dc-motor-drive-cdylib",
                "dc_motor_drive_cdylib",
                &drive_documentation(),
            )?;
            println!("wrote {}", drive.display());
            let fmu_dir = out.parent().ok_or("the FMU has no directory")?;
            let ssp = packaging::ssp::write_package(fmu_dir, &target_dir().join("ssp"))?;
            println!("wrote {}", ssp.display());
            Ok(())
        }
        ["--model", "FlappingWing", rest @ ..] => vehicle_mode(rest),
        ["--model", "DcMotorDrive", rest @ ..] => common_mode::<DriveFmu>(rest).unwrap_or_else(|| {
            Err(format!(
                "unknown arguments {rest:?} for DcMotorDrive; expected --write-model-description PATH, \
                 --write-reference PATH or --print-variables"
            ))
        }),
        ["--model", other, ..] => Err(format!(
            "unknown model {other}; expected FlappingWing or DcMotorDrive"
        )),
        rest => vehicle_mode(rest),
    }
}

/// The vehicle's modes (the default model).
fn vehicle_mode(args: &[&str]) -> Result<(), String> {
    if let Some(r) = common_mode::<VehicleFmu>(args) {
        return r;
    }
    match args {
        ["--print-cycle-means"] => {
            println!("{}", cycle_means()?);
            Ok(())
        }
        other => Err(format!(
            "unknown arguments {other:?}; expected none, [--model FlappingWing|DcMotorDrive] followed by \
             --write-model-description PATH, --write-reference PATH or --print-variables, or --print-cycle-means"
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
