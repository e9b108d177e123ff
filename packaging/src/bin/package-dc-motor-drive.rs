//! `cargo run --release -p packaging --bin package-dc-motor-drive` builds
//! `target/fmu/DcMotorDrive.fmu` (the main `packaging` binary runs it after the vehicle's).
//! It links only the drive's FMU crate, never the vehicle's.
//!
//! Other modes: `--write-model-description PATH`, `--write-reference PATH`,
//! `--print-variables` (also reachable as `cargo run --release -p packaging -- --model
//! DcMotorDrive MODE`).

#![forbid(unsafe_code)]
#![warn(missing_docs)]

use std::process::ExitCode;

use dc_motor_drive_fmu::DriveFmu;
use fmi2_slave::{xml, Model};
use packaging::{common_mode, html_escape, package};

fn documentation() -> String {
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

fn run() -> Result<(), String> {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let args: Vec<&str> = args.iter().map(String::as_str).collect();
    if args.is_empty() {
        let out =
            package::<DriveFmu>("dc-motor-drive-fmu", "dc_motor_drive_fmu", &documentation())?;
        println!("wrote {}", out.display());
        return Ok(());
    }
    common_mode::<DriveFmu>(&args).unwrap_or_else(|| {
        Err(format!(
            "unknown arguments {args:?}; expected none, --write-model-description PATH, --write-reference PATH or --print-variables"
        ))
    })
}

fn main() -> ExitCode {
    match run() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("package-dc-motor-drive: {e}");
            ExitCode::FAILURE
        }
    }
}
