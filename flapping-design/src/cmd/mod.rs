//! The subcommands: each owns its command-line arguments (a clap `Args` struct whose `run`
//! reads the parameters), runs one analysis and writes its files.

pub mod ceiling;
pub mod cycle;
pub mod drive;
pub mod optimize;
pub mod simulate;
pub mod sweep;
pub mod trim;

use std::path::{Path, PathBuf};

use crate::analysis::paper;

/// Creates the output folder.
pub fn ensure_dir(out: &Path) -> anyhow::Result<()> {
    std::fs::create_dir_all(out)
        .map_err(|e| anyhow::anyhow!("creating output folder {}: {e}", out.display()))
}

/// A run's output grid: the interval `dt` [s] and the end time `t_end` [s] are positive
/// and finite.
pub fn check_time_grid(dt: f64, t_end: f64) -> anyhow::Result<()> {
    if !(dt > 0.0 && t_end > 0.0 && t_end.is_finite()) {
        anyhow::bail!("need dt > 0 and t_end > 0, got dt = {dt}, t_end = {t_end}");
    }
    Ok(())
}

/// Arguments every subcommand takes.
#[derive(clap::Args, Debug, Clone)]
pub struct Common {
    /// Parameter file (.json or .toml); the defaults when omitted.
    #[arg(long, short)]
    pub params: Option<PathBuf>,
    /// Output folder (created if missing).
    #[arg(long, short, default_value = "design-out")]
    pub out: PathBuf,
    /// Samples per crank revolution of the constant-speed cycle.
    #[arg(long, default_value_t = 360)]
    pub samples: usize,
    /// Write no PNG plots.
    #[arg(long)]
    pub no_plots: bool,
    /// No progress bar.
    #[arg(long, short)]
    pub quiet: bool,
}

/// The weight the mean lift must balance.
#[derive(clap::Args, Debug, Clone)]
pub struct Weight {
    /// Weight to balance [N]; default: the paper's 46 g times g of the parameters.
    #[arg(long, conflicts_with = "mass_kg")]
    pub weight_n: Option<f64>,
    /// Mass to carry [kg] (weight = mass times g of the parameters).
    #[arg(long)]
    pub mass_kg: Option<f64>,
}

impl Weight {
    /// The weight [N] under gravity `g` [m/s^2].
    pub fn newtons(&self, g: f64) -> f64 {
        self.weight_n
            .unwrap_or_else(|| self.mass_kg.unwrap_or(paper::MASS) * g)
    }
}
