//! Integration over an output grid: the time series of `simulate` and `drive`.

use anyhow::{anyhow, Result};
use flapping_wing::solver::{integrate, Options};

/// Step counts of a grid integration.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct GridStats {
    /// Accepted integrator steps.
    pub accepted: usize,
    /// Rejected integrator steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
}

/// Integrates dy/dt = f(t, y) from (0, y0) over `steps` intervals of `dt` [s], the last one
/// ending at `t_end`, calling `sample(t, y)` at t = 0 and at every grid point; the
/// integrator's step size is carried from one interval to the next.
pub fn integrate_on_grid<const N: usize, E: std::fmt::Display>(
    mut f: impl FnMut(f64, &[f64; N]) -> std::result::Result<[f64; N], E>,
    y0: [f64; N],
    (dt, steps, t_end): (f64, usize, f64),
    opts: &Options,
    mut sample: impl FnMut(f64, &[f64; N]) -> Result<()>,
) -> Result<([f64; N], GridStats)> {
    let (mut y, mut h, mut stats) = (y0, 0.0, GridStats::default());
    sample(0.0, &y)?;
    for k in 0..steps {
        let (ta, tb) = (k as f64 * dt, ((k + 1) as f64 * dt).min(t_end));
        let o = integrate(&mut f, ta, y, tb, h, opts)
            .map_err(|e| anyhow!("integration failed: {e}"))?;
        (y, h) = (o.y, o.h_next);
        stats.accepted += o.accepted;
        stats.rejected += o.rejected;
        stats.evaluations += o.evaluations;
        sample(tb, &y)?;
    }
    Ok((y, stats))
}
