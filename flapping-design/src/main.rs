//! `flapping-design`: the paper's analyses from the command line. Each subcommand's
//! arguments live with the command in `flapping_design::cmd`.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

use anyhow::Result;
use clap::{Parser, Subcommand};
use flapping_design::cmd::{cycle, drive, optimize, simulate, sweep, trim};

/// Design tools for the flapping-wing vehicle of Madangopal, Khan and Agrawal (2005).
///
/// Every subcommand reads a parameter file (.json or .toml, the model's parameter struct;
/// missing fields and a missing file take the defaults) and writes CSV/JSON and PNG plots
/// into the output folder. Values are SI (m, kg, s, rad) unless a flag says otherwise.
#[derive(Parser, Debug)]
#[command(name = "flapping-design", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Subcommand, Debug)]
enum Command {
    /// The constant-speed cycle (paper Figs. 13, 14, 17, 18): angles, lift and thrust per
    /// wing, every load-torque component with and without springs, and the summary.
    Cycle(cycle::Args),
    /// Cycle summaries over a parameter range (paper Figs. 15 and 16, or any parameter).
    Sweep(sweep::Args),
    /// Cruise trim: solve mean lift = weight for the flight speed (or another parameter)
    /// and report the thrust and efficiency margins.
    Trim(trim::Args),
    /// The spring design problem (docs/model.md §8): minimise F = max/mean load torque over
    /// (ks, l0, r) in the paper's box, with several Nelder-Mead starts and a proven bound.
    Optimize(optimize::Args),
    /// The torque-driven crank under a motor torque profile (constant or from a CSV).
    Simulate(simulate::Args),
    /// The vehicle driven by the battery, DC motor and gearbox of `dc-motor-drive`: the
    /// constant-speed steady state for the motor curve, the periodic orbit, and the
    /// monolithic coupled run from rest with its energy balance.
    Drive(drive::Args),
}

fn run() -> Result<()> {
    let summary = match Cli::parse().command {
        Command::Cycle(a) => a.run(),
        Command::Sweep(a) => a.run(),
        Command::Trim(a) => a.run(),
        Command::Optimize(a) => a.run(),
        Command::Simulate(a) => a.run(),
        Command::Drive(a) => a.run(),
    }?;
    println!("{}", serde_json::to_string_pretty(&summary).expect("JSON"));
    Ok(())
}

fn main() {
    if let Err(e) = run() {
        eprintln!("flapping-design: error: {e:#}");
        std::process::exit(1);
    }
}
