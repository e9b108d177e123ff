//! The step-size control both drivers share ([`crate::integrate_from`] and
//! [`crate::integrate_hybrid`]): the next trial step, what a failed or rejected trial does
//! to the step, and Hairer's PI controller after an accepted one.

use crate::dopri5::StepFailure;
use crate::{Options, SolverError};

/// Safety factor of the step-size controller.
const SAFETY: f64 = 0.9;
/// Smallest factor a step may shrink by (after a rejection due to the error test).
const MIN_FACTOR: f64 = 0.2;
/// Largest factor a step may grow by.
const MAX_FACTOR: f64 = 10.0;
/// Exponent of the current error in the PI controller (Hairer: 0.2 - 0.75 * BETA).
const ALPHA: f64 = 0.2 - 0.75 * BETA;
/// Exponent of the previous error in the PI controller (Hairer's `BETA`).
const BETA: f64 = 0.04;
/// Step cut after a non-finite trial step.
const NON_FINITE_SHRINK: f64 = 0.25;
/// A remainder up to this many trial steps is taken in one step.
const STRETCH: f64 = 1.01;

/// The next trial step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Trial {
    /// Its size [s].
    pub h: f64,
    /// Where it ends (`t_end` bit for bit for the last one).
    pub t_new: f64,
    /// Whether it ends on `t_end`.
    pub last: bool,
}

/// Why the control stops an integration (the caller adds the time and state).
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum Stop {
    TooManySteps(usize),
    StepSizeTooSmall(f64),
    NonFinite,
    Rhs(String),
}

impl Stop {
    /// The error at the last accepted (t, y).
    pub(crate) fn at<const N: usize>(self, t: f64, y: &[f64; N]) -> SolverError {
        let y = y.to_vec();
        match self {
            Stop::TooManySteps(steps) => SolverError::TooManySteps { t, steps, y },
            Stop::StepSizeTooSmall(h) => SolverError::StepSizeTooSmall { t, h, y },
            Stop::NonFinite => SolverError::NonFinite { t, y },
            Stop::Rhs(message) => SolverError::Rhs { t, message, y },
        }
    }
}

/// The controller's state.
#[derive(Debug, Clone)]
pub(crate) struct Control {
    /// The step the controller proposes [s].
    pub h: f64,
    pub accepted: usize,
    pub rejected: usize,
    /// Previous accepted error norm, for the PI term (Hairer's initial value 1e-4).
    err_old: f64,
    after_rejection: bool,
    rhs_failures: usize,
    h_min: f64,
    h_max: f64,
    max_steps: usize,
}

impl Control {
    pub(crate) fn new(h: f64, opts: &Options) -> Self {
        Self {
            h,
            accepted: 0,
            rejected: 0,
            err_old: 1e-4,
            after_rejection: false,
            rhs_failures: 0,
            h_min: opts.h_min,
            h_max: opts.h_max,
            max_steps: opts.max_steps,
        }
    }

    /// The next trial from `t` towards `t_end`: a remainder of at most 1.01 trial steps in
    /// one (slightly stretched) step, one below two trial steps in two equal halves.
    pub(crate) fn next(&self, t: f64, t_end: f64) -> Result<Trial, Stop> {
        let steps = self.accepted + self.rejected;
        if steps >= self.max_steps {
            return Err(Stop::TooManySteps(steps));
        }
        let (h, remaining) = (self.h, t_end - t);
        let (h_step, last) = if remaining <= (STRETCH * h).min(self.h_max) {
            (remaining, true)
        } else if remaining < 2.0 * h {
            (0.5 * remaining, false)
        } else {
            (h, false)
        };
        let t_new = if last { t_end } else { t + h_step };
        if t_new <= t {
            return Err(Stop::StepSizeTooSmall(h_step));
        }
        Ok(Trial {
            h: h_step,
            t_new,
            last,
        })
    }

    /// A trial of size `h_step` failed: a non-finite stage cuts the step by 4, a model error
    /// halves it (at most [`crate::RHS_RETRIES`] times in a row).
    pub(crate) fn failed(&mut self, failure: StepFailure, h_step: f64) -> Result<(), Stop> {
        self.rejected += 1;
        self.after_rejection = true;
        match failure {
            StepFailure::NonFinite => {
                self.h = NON_FINITE_SHRINK * h_step;
                if self.h < self.h_min {
                    return Err(Stop::NonFinite);
                }
            }
            StepFailure::Rhs(message) => {
                self.rhs_failures += 1;
                self.h = 0.5 * h_step;
                if self.rhs_failures > crate::RHS_RETRIES || self.h < self.h_min {
                    return Err(Stop::Rhs(message));
                }
            }
        }
        Ok(())
    }

    /// A trial of size `h_step` was evaluated; `err` is its error norm. Returns whether it
    /// is accepted (err <= 1), with the step updated: on rejection only the I part, at
    /// least the minimum factor; on acceptance the PI controller's step, not above 1x right
    /// after a rejection and, for a step cut to fit the interval, not capped below the
    /// step the controller had intended (its small error says nothing against it).
    pub(crate) fn judge(&mut self, err: f64, h_step: f64) -> Result<bool, Stop> {
        self.rhs_failures = 0;
        if err > 1.0 {
            self.rejected += 1;
            self.after_rejection = true;
            self.h = h_step * (SAFETY / libm::pow(err, ALPHA)).max(MIN_FACTOR);
            if self.h.is_nan() || self.h < self.h_min {
                return Err(Stop::StepSizeTooSmall(self.h));
            }
            return Ok(false);
        }
        // Unlimited PI growth factor; err = 0 gives +inf, limited below.
        let growth = SAFETY * libm::pow(self.err_old, BETA) / libm::pow(err, ALPHA);
        let mut factor = growth.clamp(MIN_FACTOR, MAX_FACTOR);
        if self.after_rejection {
            factor = factor.min(1.0);
        }
        let mut h_new = h_step * factor;
        if h_step < self.h {
            h_new = h_new.max(self.h.min(h_step * growth));
        }
        self.h = h_new.min(self.h_max);
        self.err_old = err.max(1e-4);
        self.after_rejection = false;
        self.accepted += 1;
        Ok(true)
    }
}
