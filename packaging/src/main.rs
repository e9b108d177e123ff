//! `cargo run --release -p packaging` builds both FMUs, `target/fmu/FlappingWing.fmu` and
//! `target/fmu/DcMotorDrive.fmu` (FMI 2.0), and the same models as FMI 3.0 FMUs,
//! `target/fmu/fmi3/FlappingWing.fmu` and `target/fmu/fmi3/DcMotorDrive.fmu`, from the same
//! binary (it exports both standards' functions). This one executable links both bindings (`flapping-wing-fmu`,
//! `dc-motor-drive-fmu`): they are rlibs without exported symbols. Each FMU is:
//!
//! 1. `cargo build --release --lib -p <cdylib crate>` (`flapping-wing-cdylib`,
//!    `dc-motor-drive-cdylib`) with the same cargo;
//! 2. modelDescription.xml from the variable table;
//! 3. the default experiment simulated in-process through the same `Instance` code, as the
//!    reference result `documentation/<ID>_ref.csv`;
//! 4. the zip: modelDescription.xml, binaries/<platform>/<ID>.<so|dll>, documentation/index.html,
//!    documentation/<ID>_ref.csv.
//!
//! Then it writes the SSP package `target/ssp/FlappingVehicle.ssp` from both FMUs and the
//! connection list of [`packaging::ssp`], and the same package with the FMI 3.0 FMUs,
//! `target/ssp/fmi3/FlappingVehicle.ssp`.
//!
//! `--platforms all` puts the binaries for x86_64-linux, x86_64-windows and aarch64-linux into
//! every FMU (the ones that are not the host's cross-built in one cargo run by Debian's
//! toolchain: [`packaging::platforms`]); the default is the host's only.
//! `--model FlappingWing|DcMotorDrive` alone builds that FMU only (no SSP package);
//! `--out-dir DIR` writes `DIR/fmu/` and `DIR/ssp/` instead of the target directory's. Other
//! modes, for the vehicle by default or for `--model`:
//! - `--write-model-description PATH`: writes the generated modelDescription.xml only;
//! - `--write-fmi3-model-description PATH`: the same for the FMI 3.0 one;
//! - `--write-reference PATH`: writes the reference CSV only (tests/reference/ is made so);
//! - `--print-variables`: prints the variable table as Markdown;
//! - `--print-cycle-means` (vehicle only): prints the library's constant-speed cycle means as JSON.
//!
//! The arguments are parsed by clap in [`cli`] (`--help` lists them).

#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod cli;

use std::path::Path;
use std::process::ExitCode;

use clap::Parser;
use cli::{Action, Cli, ModelId};
use dc_motor_drive_fmu::DriveFmu;
use flapping_wing::model::{cycle, Params, Vehicle};
use flapping_wing_fmu::VehicleFmu;
use fmi_export::{reference, xml, xml3, Model};
use packaging::{build_binaries, html_escape, icons, package, target_dir, Look};

/// documentation/index.html of FlappingWing.fmu.
fn documentation(platforms: &str) -> String {
    let (t0, t1, h) = VehicleFmu::DEFAULT_EXPERIMENT;
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>FlappingWing</title></head><body>\n\
         <h1>FlappingWing FMU</h1>\n\
         <p>Flapping-wing micro air vehicle of Madangopal, Khan and Agrawal (J. Mech. Design 127, 2005): a crank \
         drives two four-bar linkages that flap the wings; rigid-link dynamics, DeLaurier's strip aerodynamics and \
         tension springs. FMI 2.0 and FMI 3.0, model exchange and co-simulation, for {platforms}, version {}.</p>\n\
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
fn drive_documentation(platforms: &str) -> String {
    let (t0, t1, h) = DriveFmu::DEFAULT_EXPERIMENT;
    format!(
        "<!DOCTYPE html>\n<html><head><meta charset=\"utf-8\"><title>DcMotorDrive</title></head><body>\n\
         <h1>DcMotorDrive FMU</h1>\n\
         <p>Battery-fed coreless DC motor with gearbox, the drive of the flapping-wing vehicle: FAULHABER 1524 T 003 SR, \
         45:1 gearbox at 70 % efficiency, 1S 240 mAh LiPo (sources in the workspace's dc-motor-drive/README.md). Average-value PWM \
         (duty = throttle clamped to [0, 1]), inductance neglected, smooth Coulomb friction, lossy gearbox. The open-circuit \
         voltage table of the cell stays at its sourced default (it is not a parameter). FMI 2.0 and FMI 3.0, model \
         exchange and co-simulation, for {platforms}, version {}.</p>\n\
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

fn run(action: Action) -> Result<(), String> {
    let write = |path: &Path, text: String| {
        std::fs::write(path, text).map_err(|e| format!("{}: {e}", path.display()))
    };
    match action {
        Action::Package {
            models,
            out_dir,
            platforms,
        } => {
            let out_dir = out_dir.unwrap_or_else(target_dir);
            let fmu_dir = out_dir.join("fmu");
            let crates: Vec<(&str, &str)> = models
                .iter()
                .map(|m| match m {
                    ModelId::FlappingWing => ("flapping-wing-cdylib", "flapping_wing_cdylib"),
                    ModelId::DcMotorDrive => ("dc-motor-drive-cdylib", "dc_motor_drive_cdylib"),
                })
                .collect();
            let binaries = build_binaries(&crates, &platforms)?;
            let names = platforms
                .iter()
                .map(|p| p.to_string())
                .collect::<Vec<_>>()
                .join(", ");
            for (model, binaries) in models.iter().zip(&binaries) {
                let outs = match model {
                    ModelId::FlappingWing => package::<VehicleFmu>(
                        binaries,
                        &documentation(&names),
                        &Look {
                            icon: icons::vehicle_png()?,
                            terminals: icons::terminals_and_icons(
                                "crank",
                                "The crank shaft: angle and speed out, the motor torque in",
                                &icons::VEHICLE_SHAFT,
                            ),
                        },
                        &fmu_dir,
                    )?,
                    ModelId::DcMotorDrive => package::<DriveFmu>(
                        binaries,
                        &drive_documentation(&names),
                        &Look {
                            icon: icons::drive_png()?,
                            terminals: icons::terminals_and_icons(
                                "crank",
                                "The gearbox output shaft at the crank: crank speed in, torque out",
                                &icons::DRIVE_SHAFT,
                            ),
                        },
                        &fmu_dir,
                    )?,
                };
                for out in outs {
                    println!("wrote {} ({names})", out.display());
                }
            }
            if models.len() == 2 {
                let ssp = packaging::ssp::write_package(&fmu_dir, &out_dir.join("ssp"))?;
                println!("wrote {}", ssp.display());
                let ssp3 = packaging::ssp::write_fmi3_package(
                    &fmu_dir,
                    &out_dir.join("ssp").join("fmi3"),
                )?;
                println!("wrote {}", ssp3.display());
            }
            Ok(())
        }
        Action::WriteModelDescription(model, path) => write(
            &path,
            match model {
                ModelId::FlappingWing => xml::model_description::<VehicleFmu>(),
                ModelId::DcMotorDrive => xml::model_description::<DriveFmu>(),
            },
        ),
        Action::WriteFmi3ModelDescription(model, path) => write(
            &path,
            match model {
                ModelId::FlappingWing => xml3::model_description::<VehicleFmu>(),
                ModelId::DcMotorDrive => xml3::model_description::<DriveFmu>(),
            },
        ),
        Action::WriteReference(model, path) => write(
            &path,
            match model {
                ModelId::FlappingWing => reference::default_experiment_csv::<VehicleFmu>()?,
                ModelId::DcMotorDrive => reference::default_experiment_csv::<DriveFmu>()?,
            },
        ),
        Action::PrintVariables(model) => {
            print!(
                "{}",
                match model {
                    ModelId::FlappingWing => xml::variables_markdown::<VehicleFmu>(),
                    ModelId::DcMotorDrive => xml::variables_markdown::<DriveFmu>(),
                }
            );
            Ok(())
        }
        Action::PrintCycleMeans => {
            println!("{}", cycle_means()?);
            Ok(())
        }
    }
}

fn main() -> ExitCode {
    match Cli::parse().action().and_then(run) {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("packaging: {e}");
            ExitCode::FAILURE
        }
    }
}
