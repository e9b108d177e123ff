//! Bounded derivative-free minimisation: argmin's Nelder-Mead on the unit box, with several
//! starts and a restart from each result (Nelder-Mead can stall on non-smooth costs).
//!
//! Bounds: the cost sees the point projected onto the box, plus a quadratic penalty on the
//! distance outside it, so the simplex can lean on a bound without leaving it in effect.

use std::sync::atomic::{AtomicUsize, Ordering};

use anyhow::Result;
use argmin::core::{CostFunction, Error, Executor, State};
use argmin::solver::neldermead::NelderMead;
use rayon::prelude::*;
use serde::Serialize;

/// One local search.
#[derive(Debug, Clone, Serialize)]
pub struct LocalResult {
    /// Starting point.
    pub start: Vec<f64>,
    /// Best point found (inside the box).
    pub x: Vec<f64>,
    /// Cost there.
    pub cost: f64,
    /// Nelder-Mead iterations over all restarts.
    pub iterations: u64,
    /// Cost evaluations.
    pub evaluations: usize,
}

/// Outcome of a multi-start minimisation.
#[derive(Debug, Clone, Serialize)]
pub struct MultiStart {
    /// Best over all starts.
    pub best: LocalResult,
    /// Every start's result, in the order of the starts.
    pub runs: Vec<LocalResult>,
    /// Cost evaluations over all starts.
    pub evaluations: usize,
}

/// Settings of the local searches.
#[derive(Debug, Clone, Copy)]
pub struct Settings {
    /// Iterations per Nelder-Mead run.
    pub max_iters: u64,
    /// Restarts from the best point (fresh simplex of shrinking size).
    pub restarts: usize,
    /// Initial simplex edge as a fraction of the box.
    pub step: f64,
    /// Stop when the standard deviation of the simplex costs is below this.
    pub sd_tolerance: f64,
}

impl Default for Settings {
    fn default() -> Self {
        Self {
            max_iters: 1000,
            restarts: 3,
            step: 0.1,
            sd_tolerance: 1e-12,
        }
    }
}

struct Scaled<'a, F> {
    f: &'a F,
    lower: &'a [f64],
    upper: &'a [f64],
    count: &'a AtomicUsize,
}

impl<F: Fn(&[f64]) -> f64> Scaled<'_, F> {
    fn to_box(&self, z: &[f64]) -> Vec<f64> {
        z.iter()
            .zip(self.lower.iter().zip(self.upper))
            .map(|(z, (lo, hi))| lo + z.clamp(0.0, 1.0) * (hi - lo))
            .collect()
    }
}

impl<F: Fn(&[f64]) -> f64> CostFunction for Scaled<'_, F> {
    type Param = Vec<f64>;
    type Output = f64;
    fn cost(&self, z: &Self::Param) -> Result<f64, Error> {
        self.count.fetch_add(1, Ordering::Relaxed);
        let outside: f64 = z
            .iter()
            .map(|z| {
                let e = (z - z.clamp(0.0, 1.0)).abs();
                e * e
            })
            .sum();
        let v = (self.f)(&self.to_box(z));
        Ok(if v.is_finite() { v } else { f64::MAX / 4.0 } + 1e3 * outside)
    }
}

fn simplex(z0: &[f64], step: f64) -> Vec<Vec<f64>> {
    let mut s = vec![z0.to_vec()];
    for i in 0..z0.len() {
        let mut z = z0.to_vec();
        // Step into the box.
        z[i] = if z0[i] + step <= 1.0 {
            z0[i] + step
        } else {
            z0[i] - step
        };
        s.push(z);
    }
    s
}

/// Minimises `f` over the box [lower, upper] from each start (in parallel), each a
/// Nelder-Mead run followed by `restarts` runs from its result.
pub fn minimize_box<F>(
    f: &F,
    lower: &[f64],
    upper: &[f64],
    starts: &[Vec<f64>],
    settings: Settings,
) -> Result<MultiStart>
where
    F: Fn(&[f64]) -> f64 + Sync,
{
    assert_eq!(lower.len(), upper.len());
    let total = AtomicUsize::new(0);
    let runs: Result<Vec<LocalResult>> = starts
        .par_iter()
        .map(|x0| {
            let count = AtomicUsize::new(0);
            let scaled = Scaled {
                f,
                lower,
                upper,
                count: &count,
            };
            let mut z: Vec<f64> = x0
                .iter()
                .zip(lower.iter().zip(upper))
                .map(|(x, (lo, hi))| {
                    if hi > lo {
                        ((x - lo) / (hi - lo)).clamp(0.0, 1.0)
                    } else {
                        0.0
                    }
                })
                .collect();
            let mut best = scaled.cost(&z).map_err(|e| anyhow::anyhow!("{e}"))?;
            let mut iterations = 0;
            let mut step = settings.step;
            for _ in 0..=settings.restarts {
                let problem = Scaled {
                    f,
                    lower,
                    upper,
                    count: &count,
                };
                let solver = NelderMead::new(simplex(&z, step))
                    .with_sd_tolerance(settings.sd_tolerance)
                    .map_err(|e| anyhow::anyhow!("{e}"))?;
                let res = Executor::new(problem, solver)
                    .configure(|s| s.max_iters(settings.max_iters))
                    .run()
                    .map_err(|e| anyhow::anyhow!("{e}"))?;
                iterations += res.state().get_iter();
                if let Some(p) = res.state().get_best_param() {
                    let c = res.state().get_best_cost();
                    if c <= best {
                        best = c;
                        z = p.iter().map(|v| v.clamp(0.0, 1.0)).collect();
                    }
                }
                step *= 0.5;
            }
            let x = scaled.to_box(&z);
            let cost = f(&x);
            let evaluations = count.load(Ordering::Relaxed) + 1;
            total.fetch_add(evaluations, Ordering::Relaxed);
            Ok(LocalResult {
                start: x0.clone(),
                x,
                cost,
                iterations,
                evaluations,
            })
        })
        .collect();
    let runs = runs?;
    let best = runs
        .iter()
        .min_by(|a, b| a.cost.total_cmp(&b.cost))
        .cloned()
        .ok_or_else(|| anyhow::anyhow!("no starting point given"))?;
    Ok(MultiStart {
        best,
        runs,
        evaluations: total.load(Ordering::Relaxed),
    })
}

/// `count` points of the Halton sequence (bases 2, 3, 5, ...) scaled into the box.
pub fn halton_starts(lower: &[f64], upper: &[f64], count: usize) -> Vec<Vec<f64>> {
    const PRIMES: [u32; 8] = [2, 3, 5, 7, 11, 13, 17, 19];
    let radical = |mut i: u32, b: u32| {
        let (mut f, mut r) = (1.0, 0.0);
        while i > 0 {
            f /= b as f64;
            r += f * (i % b) as f64;
            i /= b;
        }
        r
    };
    (1..=count as u32)
        .map(|i| {
            lower
                .iter()
                .zip(upper)
                .enumerate()
                .map(|(d, (lo, hi))| lo + radical(i, PRIMES[d % 8]) * (hi - lo))
                .collect()
        })
        .collect()
}
