//! The command line: clap's arguments and the one [`Action`] they resolve to.

use std::path::PathBuf;

use clap::{Args, Parser, ValueEnum};
use packaging::platforms::{self, Platform};

/// Builds the FMUs FlappingWing.fmu and DcMotorDrive.fmu and the SSP package
/// FlappingVehicle.ssp.
///
/// With no arguments: builds both cdylibs with the same cargo, zips each FMU
/// (modelDescription.xml from the variable table, the binary, documentation/index.html and the
/// default experiment's reference result) into <target>/fmu/, then writes
/// <target>/ssp/FlappingVehicle.ssp from both. <target> is CARGO_TARGET_DIR or the
/// workspace's target/.
///
/// With one of the modes below it writes or prints one thing of one model instead (the
/// vehicle unless --model says otherwise); the checked-in modelDescription/ files and
/// tests/reference/ CSVs are made so.
#[derive(Parser, Debug)]
#[command(
    name = "packaging",
    version,
    about,
    long_about,
    after_help = "Examples:\n  \
        cargo run --release -p packaging\n  \
        cargo run --release -p packaging -- --platforms all\n  \
        cargo run --release -p packaging -- --model DcMotorDrive --out-dir /tmp/fmus\n  \
        cargo run --release -p packaging -- --write-model-description modelDescription/modelDescription.xml\n  \
        cargo run --release -p packaging -- --write-fmi3-model-description modelDescription/fmi3/FlappingWing.xml\n  \
        cargo run --release -p packaging -- --model DcMotorDrive --write-reference tests/reference/DcMotorDrive_ref.csv\n  \
        cargo run -q --release -p packaging -- --print-variables"
)]
pub struct Cli {
    /// The model of a mode, or the only FMU to build (then no SSP package is written).
    #[arg(long, value_enum)]
    pub model: Option<ModelId>,
    /// Writes <DIR>/fmu/<ID>.fmu and <DIR>/ssp/FlappingVehicle.ssp [default: <target>].
    #[arg(long, value_name = "DIR")]
    pub out_dir: Option<PathBuf>,
    /// The platforms whose binaries the FMUs carry: `host` (this machine's, the default),
    /// `all` (x86_64-linux, x86_64-windows and aarch64-linux; the others cross-built with
    /// Debian's toolchain, see scripts/setup-cross.sh), or FMI 3.0 platform tuples separated
    /// by commas.
    #[arg(long, value_name = "host|all|TUPLE,...", default_value = "host", value_parser = parse_platforms)]
    pub platforms: Platforms,
    /// At most one mode; without one the FMUs are built.
    #[command(flatten)]
    pub mode: Mode,
}

/// The platforms of `--platforms`, in the order given (each once).
#[derive(Debug, Clone, PartialEq, Eq)]
pub struct Platforms(pub Vec<Platform>);

fn parse_platforms(s: &str) -> Result<Platforms, String> {
    let list = match s {
        "host" => vec![Platform::host()?],
        "all" => platforms::ALL.to_vec(),
        _ => s
            .split(',')
            .map(|t| t.trim().parse::<Platform>())
            .collect::<Result<_, _>>()?,
    };
    let mut unique: Vec<Platform> = Vec::new();
    for p in list {
        if !unique.contains(&p) {
            unique.push(p);
        }
    }
    Ok(Platforms(unique))
}

/// The modes besides building (mutually exclusive, and not with --out-dir).
#[derive(Args, Debug)]
#[group(multiple = false, conflicts_with_all = ["out_dir", "platforms"])]
pub struct Mode {
    /// Writes the model's generated modelDescription.xml to PATH.
    #[arg(long, value_name = "PATH")]
    pub write_model_description: Option<PathBuf>,
    /// Writes the model's generated FMI 3.0 modelDescription.xml to PATH.
    #[arg(long, value_name = "PATH")]
    pub write_fmi3_model_description: Option<PathBuf>,
    /// Writes the model's default-experiment result (the FMU's documentation/<ID>_ref.csv)
    /// to PATH.
    #[arg(long, value_name = "PATH")]
    pub write_reference: Option<PathBuf>,
    /// Prints the model's variable table as Markdown (the copy in docs/fmi.md).
    #[arg(long)]
    pub print_variables: bool,
    /// Prints the library's constant-speed cycle means as JSON (FlappingWing only).
    #[arg(long)]
    pub print_cycle_means: bool,
}

/// An FMU, by its model identifier.
#[derive(ValueEnum, Debug, Clone, Copy, PartialEq, Eq)]
pub enum ModelId {
    /// The vehicle (crate flapping-wing-fmu).
    #[value(name = "FlappingWing")]
    FlappingWing,
    /// The battery, DC motor and gearbox (crate dc-motor-drive-fmu).
    #[value(name = "DcMotorDrive")]
    DcMotorDrive,
}

/// What one run of the program does.
#[derive(Debug, Clone, PartialEq, Eq)]
pub enum Action {
    /// Build `models` into `<out_dir>/fmu/`; with both, also `<out_dir>/ssp/FlappingVehicle.ssp`.
    Package {
        /// The FMUs to build, in this order.
        models: Vec<ModelId>,
        /// The output directory (`None`: the cargo target directory).
        out_dir: Option<PathBuf>,
        /// The platforms whose binaries each FMU carries.
        platforms: Vec<Platform>,
    },
    /// Write the generated modelDescription.xml.
    WriteModelDescription(ModelId, PathBuf),
    WriteFmi3ModelDescription(ModelId, PathBuf),
    /// Write the default experiment's reference CSV.
    WriteReference(ModelId, PathBuf),
    /// Print the variable table as Markdown.
    PrintVariables(ModelId),
    /// Print the vehicle library's constant-speed cycle means as JSON.
    PrintCycleMeans,
}

impl Cli {
    /// The action the arguments ask for.
    pub fn action(self) -> Result<Action, String> {
        let model = self.model.unwrap_or(ModelId::FlappingWing);
        let m = self.mode;
        Ok(if let Some(path) = m.write_model_description {
            Action::WriteModelDescription(model, path)
        } else if let Some(path) = m.write_fmi3_model_description {
            Action::WriteFmi3ModelDescription(model, path)
        } else if let Some(path) = m.write_reference {
            Action::WriteReference(model, path)
        } else if m.print_variables {
            Action::PrintVariables(model)
        } else if m.print_cycle_means {
            if model != ModelId::FlappingWing {
                return Err("--print-cycle-means is for FlappingWing only".into());
            }
            Action::PrintCycleMeans
        } else {
            Action::Package {
                models: match self.model {
                    Some(only) => vec![only],
                    None => vec![ModelId::FlappingWing, ModelId::DcMotorDrive],
                },
                out_dir: self.out_dir,
                platforms: self.platforms.0,
            }
        })
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use clap::CommandFactory;

    fn action(args: &[&str]) -> Result<Action, String> {
        let cli = Cli::try_parse_from(std::iter::once("packaging").chain(args.iter().copied()))
            .map_err(|e| e.to_string())?;
        cli.action()
    }

    #[test]
    fn the_command_is_well_formed() {
        Cli::command().debug_assert();
    }

    #[test]
    fn no_arguments_build_both_fmus_and_the_package() {
        assert_eq!(
            action(&[]),
            Ok(Action::Package {
                models: vec![ModelId::FlappingWing, ModelId::DcMotorDrive],
                out_dir: None,
                platforms: vec![Platform::host().unwrap()],
            })
        );
        assert_eq!(
            action(&["--model", "DcMotorDrive", "--out-dir", "/tmp/x"]),
            Ok(Action::Package {
                models: vec![ModelId::DcMotorDrive],
                out_dir: Some("/tmp/x".into()),
                platforms: vec![Platform::host().unwrap()],
            })
        );
    }

    #[test]
    fn platforms_parse_as_the_readme_writes_them() {
        let platforms = |args: &[&str]| match action(args) {
            Ok(Action::Package { platforms, .. }) => {
                Ok(platforms.iter().map(|p| p.to_string()).collect::<Vec<_>>())
            }
            other => Err(format!("{other:?}")),
        };
        assert_eq!(
            platforms(&["--platforms", "all"]),
            Ok(vec![
                "x86_64-linux".into(),
                "x86_64-windows".into(),
                "aarch64-linux".into()
            ])
        );
        assert_eq!(
            platforms(&["--platforms", "x86_64-windows,x86_64-linux,x86_64-windows"]),
            Ok(vec!["x86_64-windows".into(), "x86_64-linux".into()])
        );
        assert!(action(&["--platforms", "x86_64-beos"]).is_err());
        assert!(action(&["--platforms", "all", "--print-variables"]).is_err());
    }

    #[test]
    fn the_modes_the_scripts_and_docs_use_parse() {
        use Action::*;
        use ModelId::*;
        let cases: [(&[&str], Action); 7] = [
            (
                &["--write-model-description", "md.xml"],
                WriteModelDescription(FlappingWing, "md.xml".into()),
            ),
            (
                &[
                    "--model",
                    "DcMotorDrive",
                    "--write-model-description",
                    "d.xml",
                ],
                WriteModelDescription(DcMotorDrive, "d.xml".into()),
            ),
            (
                &["--write-reference", "r.csv"],
                WriteReference(FlappingWing, "r.csv".into()),
            ),
            (
                &["--model", "DcMotorDrive", "--write-reference", "r.csv"],
                WriteReference(DcMotorDrive, "r.csv".into()),
            ),
            (&["--print-variables"], PrintVariables(FlappingWing)),
            (
                &["--model", "FlappingWing", "--print-variables"],
                PrintVariables(FlappingWing),
            ),
            (&["--print-cycle-means"], PrintCycleMeans),
        ];
        for (args, want) in cases {
            assert_eq!(action(args), Ok(want), "{args:?}");
        }
    }

    #[test]
    fn wrong_arguments_are_errors() {
        for args in [
            &["--model", "Other"][..],
            &["--model"],
            &["--print-variables", "--print-cycle-means"],
            &["--write-reference"],
            &["--out-dir", "x", "--print-variables"],
            &["--model", "DcMotorDrive", "--print-cycle-means"],
            &["extra"],
        ] {
            assert!(action(args).is_err(), "{args:?} was accepted");
        }
    }
}
