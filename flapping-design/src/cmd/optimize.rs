//! `optimize`: the spring design problem of docs/model.md §8 (paper section 4, Table 3).

use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use flapping_wing::model::cycle::constant_speed_cycle;
use flapping_wing::model::{Params, Vehicle};
use serde_json::{json, Value};

use crate::analysis::{self, paper};
use crate::optim::{halton_starts, minimize_box, Settings};
use crate::output::write_json;
use crate::paths;
use crate::spring::{peak_to_mean, Bounds, SpringProblem, PAPER_START};

use super::{cycle, Common};

/// Options of `optimize`.
#[derive(Debug, Clone)]
pub struct Options {
    /// Samples per revolution of the cost.
    pub samples: usize,
    /// Box of (ks, l0, r).
    pub bounds: Bounds,
    /// Number of starts (the paper's start first, then Halton points).
    pub starts: usize,
    /// Nelder-Mead settings.
    pub settings: Settings,
    /// Run the branch and bound for a proven lower bound.
    pub bound: bool,
    /// Cells per side of the initial branch-and-bound grid.
    pub bound_grid: usize,
    /// Target gap between the best design and the proven bound.
    pub bound_gap: f64,
    /// Most branch-and-bound cells.
    pub bound_cells: usize,
    /// Write the cycle files and plots at the optimum.
    pub plots: bool,
    /// Knot counts of the elastic-element ceiling (empty: skip the ceiling, torsion spring
    /// and paper readings).
    pub ceiling_knots: Vec<usize>,
    /// Rows of the ceiling programs per cost sample.
    pub ceiling_refine: usize,
}

/// Command-line arguments of `optimize`.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    #[command(flatten)]
    common: Common,
    /// Lower bounds "ks,l0,r".
    #[arg(long, value_delimiter = ',', default_values_t = [0.0, 0.01, 0.025])]
    lower: Vec<f64>,
    /// Upper bounds "ks,l0,r".
    #[arg(long, value_delimiter = ',', default_values_t = [500.0, 0.1, 0.2])]
    upper: Vec<f64>,
    /// Number of starts (the paper's (100, 0.04, 0.04) first, then Halton points).
    #[arg(long, default_value_t = 8)]
    starts: usize,
    /// Nelder-Mead iterations per run.
    #[arg(long, default_value_t = 1000)]
    max_iters: u64,
    /// Skip the branch-and-bound lower bound.
    #[arg(long)]
    no_bound: bool,
    /// Gap target of the bound (in F).
    #[arg(long, default_value_t = 1e-3)]
    bound_gap: f64,
    /// Most branch-and-bound cells.
    #[arg(long, default_value_t = 400_000)]
    bound_cells: usize,
    /// Knot counts of the ceiling for any elastic element (each >= 2; the last is reported).
    #[arg(long, value_delimiter = ',', default_values_t = [31, 61, 121])]
    ceiling_knots: Vec<usize>,
    /// Skip the elastic-element ceiling, the torsion spring and the paper readings.
    #[arg(long)]
    no_ceiling: bool,
    /// Rows of the ceiling programs per sample of the cost.
    #[arg(long, default_value_t = 10)]
    ceiling_refine: usize,
}

impl Args {
    /// Checks the box, loads the parameter file and runs.
    pub fn run(self) -> Result<Value> {
        let (lower, upper) = (&self.lower, &self.upper);
        if lower.len() != 3 || upper.len() != 3 {
            anyhow::bail!("--lower and --upper need three values ks,l0,r each");
        }
        let c = &self.common;
        let p = paths::load(c.params.as_deref())?;
        let bounds = Bounds {
            lower: [lower[0], lower[1], lower[2]],
            upper: [upper[0], upper[1], upper[2]],
        };
        if (0..3).any(|i| {
            bounds.lower[i]
                .partial_cmp(&bounds.upper[i])
                .is_none_or(|o| o == std::cmp::Ordering::Greater)
        }) || bounds.lower[0] < 0.0
        {
            anyhow::bail!("bounds need 0 <= ks_lo and lower <= upper, got {lower:?} .. {upper:?}");
        }
        let opts = Options {
            samples: c.samples,
            bounds,
            starts: self.starts.max(1),
            settings: Settings {
                max_iters: self.max_iters,
                ..Settings::default()
            },
            bound: !self.no_bound,
            bound_grid: 8,
            bound_gap: self.bound_gap,
            bound_cells: self.bound_cells,
            plots: !c.no_plots,
            ceiling_knots: if self.no_ceiling {
                Vec::new()
            } else {
                self.ceiling_knots.clone()
            },
            ceiling_refine: self.ceiling_refine,
        };
        run(&p, &opts, &c.out)
    }
}

fn minmax(m: &[f64]) -> [f64; 3] {
    let max = m.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    let min = m.iter().copied().fold(f64::INFINITY, f64::min);
    [max, m.iter().sum::<f64>() / m.len() as f64, min]
}

/// Runs the optimisation and writes `optimize.json` (and the cycle at the optimum in
/// `out/optimum/`).
pub fn run(params: &Params, opts: &Options, out: &Path) -> Result<Value> {
    super::ensure_dir(out)?;
    let t0 = Instant::now();
    let prob = SpringProblem::new(params, opts.samples, opts.bounds)?;
    let b = opts.bounds;
    let f0 = peak_to_mean(&prob.base);
    let mut starts = vec![PAPER_START
        .iter()
        .zip(b.lower.iter().zip(&b.upper))
        .map(|(x, (lo, hi))| x.clamp(*lo, *hi))
        .collect::<Vec<f64>>()];
    starts.extend(halton_starts(
        &b.lower,
        &b.upper,
        opts.starts.saturating_sub(1),
    ));
    let cost = |x: &[f64]| prob.cost([x[0], x[1], x[2]]);
    let t_nm = Instant::now();
    let ms = minimize_box(&cost, &b.lower, &b.upper, &starts, opts.settings)?;
    let nm_time = t_nm.elapsed().as_secs_f64();
    let x = [ms.best.x[0], ms.best.x[1], ms.best.x[2]];

    // The exact ks for the optimiser's (l0, r) (polish).
    let polish = prob.best_stiffness(x[1], x[2]);

    let (bb, bb_time) = if opts.bound {
        let t = Instant::now();
        let r = prob.branch_and_bound(opts.bound_grid, opts.bound_gap, opts.bound_cells);
        (Some(r), t.elapsed().as_secs_f64())
    } else {
        (None, 0.0)
    };
    let mut best = if polish.cost < ms.best.cost {
        [polish.ks, x[1], x[2]]
    } else {
        x
    };
    let mut best_source = "Nelder-Mead (multi-start)";
    if let Some(r) = &bb {
        if r.best_cost < prob.cost(best) - 1e-12 {
            best = r.best;
            best_source = "branch and bound (cell centre, exact ks)";
        }
    }
    // Check against the full model.
    let mut p1 = params.clone();
    (
        p1.spring.stiffness,
        p1.spring.free_length,
        p1.spring.attachment,
    ) = (best[0], best[1], best[2]);
    let mut p0 = params.clone();
    p0.spring.stiffness = 0.0;
    let v0 = Vehicle::new(p0).map_err(|e| anyhow::anyhow!("{e}"))?;
    let v1 = Vehicle::new(p1.clone()).map_err(|e| anyhow::anyhow!("{e}"))?;
    let c0 = constant_speed_cycle(&v0, opts.samples).summary;
    let c1 = constant_speed_cycle(&v1, opts.samples).summary;
    let elastic = if opts.ceiling_knots.is_empty() {
        None
    } else {
        Some(super::ceiling::run(
            params,
            &super::ceiling::Options {
                samples: opts.samples,
                refine: opts.ceiling_refine,
                knots: opts.ceiling_knots.clone(),
                kt_max: 10.0,
                grid: 40,
                plots: opts.plots,
            },
            b,
            (best, c1.peak_to_mean),
            out,
        )?)
    };
    let wall = t0.elapsed().as_secs_f64();

    // The paper's reported optimum, under each reading of its lost digits.
    let mut readings = Vec::new();
    for l0 in paper::L0_READINGS {
        for r in paper::R_READINGS {
            let xp = [paper::KS, l0, r];
            let best_ks = prob.best_stiffness(l0, r);
            readings.push(json!({
                "ks_N_m": paper::KS, "l0_m": l0, "r_m": r,
                "F": prob.cost(xp),
                "reductions": analysis::reductions_from(minmax(&prob.base), minmax(&prob.load(xp))),
                "best_ks_for_this_l0_r": { "ks_N_m": best_ks.ks, "F": best_ks.cost },
            }));
        }
    }
    let result = json!({
        "samples": opts.samples,
        "bounds": { "lower_ks_l0_r": b.lower, "upper_ks_l0_r": b.upper },
        "optimum": {
            "ks_N_m": best[0], "l0_m": best[1], "r_m": best[2],
            "found_by": best_source,
            "F_fast_cost": prob.cost(best),
            "F_full_model": c1.peak_to_mean,
            "active_bounds": (0..3).filter(|&i| (best[i] - b.lower[i]).abs() < 1e-9 * (1.0 + b.lower[i].abs()) || (best[i] - b.upper[i]).abs() < 1e-9 * (1.0 + b.upper[i].abs())).map(|i| ["ks", "l0", "r"][i]).collect::<Vec<_>>(),
        },
        "F_before": f0,
        "F_after": c1.peak_to_mean,
        "reductions": analysis::reductions(&c0, &c1),
        "no_spring": analysis::summary_json(&c0),
        "with_spring": analysis::summary_json(&c1),
        "nelder_mead": {
            "starts": ms.runs,
            "cost_evaluations": ms.evaluations,
            "wall_time_s": nm_time,
        },
        "exact_ks_polish": { "ks_N_m": polish.ks, "F": polish.cost },
        "bound": bb.as_ref().map(|r| json!({
            "proven_lower_bound_F": r.lower_bound,
            "best_F_found": r.best_cost,
            "best_ks_l0_r": r.best,
            "gap": r.best_cost - r.lower_bound,
            "cells": r.cells,
            "converged": r.converged,
            "wall_time_s": bb_time,
            "best_possible_reduction_percent_F": 100.0 * (f0 - r.lower_bound) / f0,
            "statement": "No spring (ks, l0, r) in the box gives F below proven_lower_bound_F on these samples (up to floating-point rounding): every cell's bound uses the exact minimum over ks of max over samples of (load at the cell centre minus ks times an analytic bound on the change of the unit-spring load over the cell), over the mean plus its own bound.",
        })),
        "trivial_bound": "F >= 1 for any load torque with positive mean; springs are conservative, so the mean load torque (and the mean power) is unchanged by any spring and only the peak can fall.",
        "paper": {
            "ks_N_m": paper::KS, "l0_readings_m": paper::L0_READINGS, "r_readings_m": paper::R_READINGS,
            "reduction_percent": paper::REDUCTION_PERCENT,
            "start": PAPER_START,
            "evaluated_in_our_model": readings,
        },
        "total_wall_time_s": wall,
    });
    let mut result = result;
    if let (Some(Value::Object(e)), Value::Object(r)) = (elastic, &mut result) {
        r.extend(e);
    }
    write_json(&out.join("optimize.json"), &result)?;
    if opts.plots {
        cycle::run(
            params,
            &cycle::Options {
                samples: opts.samples,
                spring: Some(best),
                plots: true,
            },
            &out.join("optimum"),
        )?;
    }
    Ok(result)
}
