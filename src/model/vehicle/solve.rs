//! The crank-acceleration solve: r(a) = M_load(a) - M_crank = 0 across the stall jumps of the
//! strips (secant where r is smooth, a bracket halved over the stall breakpoints, Illinois on
//! a smooth bracket; a sign change at a jump is the Filippov solution).

use std::cell::Cell;

use crate::model::error::ModelError;

/// A solved crank acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(super) enum Acceleration {
    /// The residual vanishes here.
    Root(f64),
    /// The residual jumps across zero between `lo` and `hi` (1e-12 apart).
    Jump {
        /// Below the jump (negative residual).
        lo: f64,
        /// Above the jump (positive residual).
        hi: f64,
        /// Weight of the `hi` side that zeroes the blended residual.
        weight_hi: f64,
    },
}

impl Acceleration {
    pub(super) fn value(self) -> f64 {
        match self {
            Acceleration::Root(a) => a,
            Acceleration::Jump { lo, hi, weight_hi } => lo + weight_hi * (hi - lo),
        }
    }

    /// `f` at the solved acceleration: `f(a)` at a root; on a jump `blend(f(lo), f(hi), w)`
    /// with the weight w of the `hi` side (the Filippov blend).
    pub(super) fn at<T>(self, f: impl Fn(f64) -> T, blend: impl Fn(&T, &T, f64) -> T) -> T {
        match self {
            Acceleration::Root(a) => f(a),
            Acceleration::Jump { lo, hi, weight_hi } => blend(&f(lo), &f(hi), weight_hi),
        }
    }
}

/// Most residual evaluations when solving for the crank acceleration.
const MAX_ACCEL_EVALUATIONS: usize = 200;

/// Solves r(a) = 0 for the crank acceleration a; see [`Vehicle::crank_acceleration`].
/// `breakpoints` appends the accelerations at which a strip's stall flag flips; `breaks` is
/// the buffer they go to.
pub(super) fn solve_residual(
    residual: impl Fn(f64) -> f64,
    breakpoints: impl FnOnce(&mut Vec<f64>),
    t1d: f64,
    crank_torque: f64,
    breaks: &mut Vec<f64>,
) -> Result<Acceleration, ModelError> {
    {
        let evaluations = Cell::new(0usize);
        let residual = |a: f64| {
            evaluations.set(evaluations.get() + 1);
            residual(a)
        };
        let not_converged = |last_change: f64| ModelError::AccelerationNotConverged {
            iterations: evaluations.get(),
            last_change,
        };
        let tol = |a: f64| 1e-12 * (1.0 + a.abs());
        let (mut a0, mut r0) = (0.0, residual(0.0));
        if r0 == 0.0 {
            return Ok(Acceleration::Root(0.0));
        }
        let r_scale = 1.0 + crank_torque.abs() + (r0 + crank_torque).abs();
        let scale = 1.0 + t1d * t1d;
        let (mut a1, mut r1) = (scale, residual(scale));
        let mut change = f64::INFINITY;
        // Secant phase: where r is smooth and nearly affine this converges in a few steps.
        // Two steps in a row that do not cut |r| by 4 mean a stall jump near the root: on to
        // the bracket (which alone decides a jump).
        let mut slow = 0;
        for _ in 0..8 {
            let slope = (r1 - r0) / (a1 - a0);
            if !(slope.is_finite() && slope > 0.0) {
                break;
            }
            let a2 = a1 - r1 / slope;
            if !a2.is_finite() {
                break;
            }
            change = (a2 - a1).abs();
            (a0, r0) = (a1, r1);
            a1 = a2;
            r1 = residual(a1);
            if r1.abs() <= 1e-13 * r_scale {
                return Ok(Acceleration::Root(a1));
            }
            slow = if r1.abs() > 0.25 * r0.abs() {
                slow + 1
            } else {
                0
            };
            if slow == 2 {
                break;
            }
        }
        // Bracketing phase: expand around the last two points until r changes sign.
        let (mut lo, mut r_lo, mut hi, mut r_hi) = if r0 < r1 {
            (a0, r0, a1, r1)
        } else {
            (a1, r1, a0, r0)
        };
        let mut step = (hi - lo).abs().max(scale);
        while !(r_lo < 0.0 && r_hi > 0.0) {
            if evaluations.get() > MAX_ACCEL_EVALUATIONS || !step.is_finite() {
                return Err(not_converged(change));
            }
            if r_lo >= 0.0 {
                (hi, r_hi) = (lo, r_lo);
                lo -= step;
                r_lo = residual(lo);
            } else {
                (lo, r_lo) = (hi, r_hi);
                hi += step;
                r_hi = residual(hi);
            }
            step *= 2.0;
        }
        // r is smooth between the accelerations at which a strip's stall flag flips. Halve
        // the set of those inside the bracket until none is left, or one holds the sign
        // change as a jump.
        // Only those inside the bracket matter (it only shrinks): drop the rest before sorting.
        breaks.clear();
        breakpoints(breaks);
        breaks.retain(|&b| b > lo && b < hi);
        breaks.sort_unstable_by(f64::total_cmp);
        let breaks: &[f64] = breaks;
        let jump_at = |lo: f64, hi: f64, r_lo: f64, r_hi: f64| Acceleration::Jump {
            lo,
            hi,
            weight_hi: (r_lo / (r_lo - r_hi)).clamp(0.0, 1.0),
        };
        let jump = |lo: f64, hi: f64| jump_at(lo, hi, residual(lo), residual(hi));
        loop {
            if evaluations.get() > MAX_ACCEL_EVALUATIONS {
                return Err(not_converged(hi - lo));
            }
            let first = breaks.partition_point(|&b| b <= lo);
            let end = breaks.partition_point(|&b| b < hi);
            if first >= end {
                break;
            }
            let b = breaks[(first + end) / 2];
            let (bl, bh) = ((b - 0.5 * tol(b)).max(lo), (b + 0.5 * tol(b)).min(hi));
            let (rl, rh) = (residual(bl), residual(bh));
            if rl < 0.0 && rh > 0.0 {
                // The residuals at both sides were just evaluated.
                return Ok(jump_at(bl, bh, rl, rh));
            } else if rh <= 0.0 {
                (lo, r_lo) = (bh, rh);
            } else {
                (hi, r_hi) = (bl, rl);
            }
        }
        // Illinois (modified regula falsi) on the smooth bracket.
        let mut side = 0i8;
        while hi - lo > tol(lo.abs().max(hi.abs())) {
            if evaluations.get() > MAX_ACCEL_EVALUATIONS {
                return Err(not_converged(hi - lo));
            }
            let mut a = (lo * r_hi - hi * r_lo) / (r_hi - r_lo);
            if !(a > lo && a < hi) {
                a = 0.5 * (lo + hi);
            }
            let r = residual(a);
            if r.abs() <= 1e-13 * r_scale {
                return Ok(Acceleration::Root(a));
            }
            if r < 0.0 {
                (lo, r_lo) = (a, r);
                if side == -1 {
                    r_hi *= 0.5;
                }
                side = -1;
            } else {
                (hi, r_hi) = (a, r);
                if side == 1 {
                    r_lo *= 0.5;
                }
                side = 1;
            }
        }
        // A jump the breakpoints missed by rounding: still the Filippov solution.
        Ok(jump(lo, hi))
    }
}
