//! Adaptive embedded Runge-Kutta integration for co-simulation steps.
//!
//! The model is a pure right-hand side `f(t, y) -> dy/dt`; the solver owns the step size and
//! the error control, and lands exactly on the requested end time.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

use thiserror::Error;

mod bracket;
mod control;
mod dopri5;
mod hybrid;
mod periodic;
#[cfg(test)]
mod tests;

use control::Control;
use dopri5::{StepFailure, Tol};
pub use hybrid::{integrate_hybrid, Held, Hybrid, HybridOutcome, Purpose};
pub use periodic::{ModalIntegrand, PeriodicTable, TableWork, MAX_PIECES};

/// Tolerances and limits of one integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Options {
    /// Relative tolerance of the local error.
    pub rtol: f64,
    /// Absolute tolerance of the local error.
    pub atol: f64,
    /// Smallest step allowed before the integration is declared failed [s].
    pub h_min: f64,
    /// Largest step [s]; `f64::INFINITY` for none.
    pub h_max: f64,
    /// Most steps (accepted plus rejected) one call may take.
    pub max_steps: usize,
}

impl Default for Options {
    fn default() -> Self {
        Self {
            rtol: 1e-8,
            atol: 1e-10,
            h_min: 1e-14,
            h_max: f64::INFINITY,
            max_steps: 100_000,
        }
    }
}

/// Why an integration stopped before its end time. Each variant carries the last time and
/// state the solver accepted.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum SolverError {
    /// The step size fell below `Options::h_min`.
    #[error("step size {h:e} s fell below the minimum at t = {t} s")]
    StepSizeTooSmall {
        /// Last accepted time [s].
        t: f64,
        /// The rejected step size [s].
        h: f64,
        /// Last accepted state.
        y: Vec<f64>,
    },
    /// The right-hand side or the state became NaN or infinite.
    #[error("non-finite state or derivative at t = {t} s")]
    NonFinite {
        /// Last accepted time [s].
        t: f64,
        /// Last accepted state.
        y: Vec<f64>,
    },
    /// `Options::max_steps` were taken without reaching the end time.
    #[error("{steps} steps taken without reaching the end time; stopped at t = {t} s")]
    TooManySteps {
        /// Last accepted time [s].
        t: f64,
        /// Steps taken (accepted and rejected).
        steps: usize,
        /// Last accepted state.
        y: Vec<f64>,
    },
    /// The right-hand side reported an error.
    #[error("model error at t = {t} s: {message}")]
    Rhs {
        /// Last accepted time [s].
        t: f64,
        /// The model's message.
        message: String,
        /// Last accepted state.
        y: Vec<f64>,
    },
    /// The arguments cannot be integrated (end before start, non-finite inputs, bad options).
    #[error("invalid integration request: {0}")]
    InvalidRequest(String),
}

impl SolverError {
    /// The last time the solver accepted, if it started at all.
    pub fn last_time(&self) -> Option<f64> {
        match self {
            SolverError::StepSizeTooSmall { t, .. }
            | SolverError::NonFinite { t, .. }
            | SolverError::TooManySteps { t, .. }
            | SolverError::Rhs { t, .. } => Some(*t),
            SolverError::InvalidRequest(_) => None,
        }
    }
}

/// Result of a successful integration.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Outcome<const N: usize> {
    /// State at the end time.
    pub y: [f64; N],
    /// Accepted steps.
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Right-hand-side evaluations.
    pub evaluations: usize,
    /// The step size the controller proposes next; pass it as `h_start` of the next call.
    pub h_next: f64,
    /// f(t_end, y): the last stage (FSAL), the first stage of a following integration that
    /// starts from (t_end, y) with the same right-hand side ([`integrate_from`]). `None` when
    /// nothing was integrated.
    pub f_end: Option<[f64; N]>,
}

/// Integrates dy/dt = f(t, y) from (t0, y0) to exactly t_end with Dormand-Prince 5(4)
/// (FSAL, PI step-size control). `h_start` is the first trial step (0 picks one).
///
/// Times and step sizes are in seconds.
///
/// - **Step control.** A step is accepted when the RMS over components of
///   `err_i / (atol + rtol * max(|y_i|, |y_new_i|))` is at most 1, where `err` is the
///   difference of the embedded fifth- and fourth-order solutions; the solution advances with
///   the fifth-order result (local extrapolation). The next step is chosen by Hairer's PI
///   controller (`DOPRI5`: exponents 0.17 and 0.04, safety factor 0.9), limited to a factor
///   in `[0.2, 10]` and to `opts.h_max`, and it does not grow right after a rejection.
/// - **First step.** A finite positive `h_start` is used as is (limited to `[h_min, h_max]`
///   and to the interval); otherwise Hairer's automatic initial step heuristic picks one
///   (one extra evaluation of `f`).
/// - **End time.** The last step ends on `t_end` bit-exactly, and `f` is evaluated there
///   (FSAL). A remainder of at most 1.01 trial steps is taken in one (slightly stretched) step;
///   a remainder below two trial steps is split into two equal halves, so no sliver step is
///   left. `f` is never called at a time outside `[t0, t_end]`.
/// - **`h_next`.** The controller's proposal after the last accepted step, not the shortened
///   final step: when a step was shortened to fit the interval, the proposal may grow back up
///   to the step the controller had intended. For `t_end == t0` nothing is integrated, `y0`
///   is returned with zero steps and evaluations, and `h_next` is `h_start` limited to
///   `[h_min, h_max]` if that is finite and positive, else 0 ("pick one").
///
/// # Errors
///
/// Every error except [`SolverError::InvalidRequest`] carries the last accepted time and
/// state.
///
/// - [`SolverError::InvalidRequest`]: non-finite `t0`, `t_end` or `y0`, `t_end < t0`, an
///   interval that overflows, negative or non-finite tolerances, both tolerances zero,
///   `h_min` not finite and positive, `h_max` NaN, non-positive or below `h_min`,
///   `max_steps == 0`.
/// - [`SolverError::Rhs`]: `f(t0, y0)` returned an error; or an evaluation inside a trial
///   step returned an error and kept doing so after the step was halved
///   [`RHS_RETRIES`] times in a row (or the halved step fell below `h_min`). Each halving
///   counts as a rejected step. The message is the error's `Display` text.
/// - [`SolverError::NonFinite`]: `f(t0, y0)` is not finite; or trial steps kept producing a
///   non-finite derivative or state while the step was cut by 4 each time, until it fell
///   below `h_min`.
/// - [`SolverError::StepSizeTooSmall`]: the error control asked for a step below `h_min`, or
///   the step no longer advances `t` in floating point.
/// - [`SolverError::TooManySteps`]: `accepted + rejected` reached `opts.max_steps` before
///   `t_end`.
pub fn integrate<const N: usize, E: std::fmt::Display>(
    f: impl FnMut(f64, &[f64; N]) -> Result<[f64; N], E>,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    h_start: f64,
    opts: &Options,
) -> Result<Outcome<N>, SolverError> {
    integrate_from(f, t0, y0, None, t_end, h_start, opts)
}

/// [`integrate`] with the first stage f(t0, y0) given: `f0 = Some(k)` is used as is instead
/// of evaluating `f` at the start (first same as last across calls: pass the previous call's
/// [`Outcome::f_end`] when the right-hand side and the state did not change since). With
/// `f0 = None` this is [`integrate`]. A given `f0` is trusted; it must be finite (else the
/// request is invalid).
pub fn integrate_from<const N: usize, E: std::fmt::Display>(
    mut f: impl FnMut(f64, &[f64; N]) -> Result<[f64; N], E>,
    t0: f64,
    y0: [f64; N],
    f0: Option<[f64; N]>,
    t_end: f64,
    h_start: f64,
    opts: &Options,
) -> Result<Outcome<N>, SolverError> {
    validate(t0, &y0, t_end, opts)?;
    if let Some(k) = f0 {
        if k.iter().any(|v| !v.is_finite()) {
            return Err(SolverError::InvalidRequest(
                "the given first stage is not finite".to_string(),
            ));
        }
    }
    let given_h = h_start.is_finite() && h_start > 0.0;
    if t_end == t0 {
        return Ok(Outcome {
            y: y0,
            accepted: 0,
            rejected: 0,
            evaluations: 0,
            h_next: if given_h {
                h_start.max(opts.h_min).min(opts.h_max)
            } else {
                0.0
            },
            f_end: None,
        });
    }
    let span = t_end - t0;
    let Options {
        rtol,
        atol,
        h_min,
        h_max,
        ..
    } = *opts;

    let tol = Tol { rtol, atol };
    let mut evaluations = 0;
    let first = match f0 {
        Some(k) => Ok(k),
        None => dopri5::eval(&mut f, t0, &y0, &mut evaluations),
    };
    let mut k1 = match first {
        Ok(k) => k,
        Err(StepFailure::Rhs(message)) => {
            return Err(SolverError::Rhs {
                t: t0,
                message,
                y: y0.to_vec(),
            })
        }
        Err(StepFailure::NonFinite) => {
            return Err(SolverError::NonFinite {
                t: t0,
                y: y0.to_vec(),
            })
        }
    };

    let h_cap = h_max.min(span);
    let mut h = if given_h {
        h_start
    } else {
        dopri5::initial_step(&mut f, t0, &y0, &k1, tol, h_cap, &mut evaluations)
    };
    h = h.min(h_cap).max(h_min);

    let (mut t, mut y) = (t0, y0);
    let mut control = Control::new(h, opts);
    loop {
        let trial = control.next(t, t_end).map_err(|s| s.at(t, &y))?;
        let step = match dopri5::step(&mut f, t, &y, &k1, trial.h, trial.t_new, &mut evaluations) {
            Ok(step) => step,
            Err(failure) => {
                control.failed(failure, trial.h).map_err(|s| s.at(t, &y))?;
                continue;
            }
        };
        let err = dopri5::error_norm(&step.err, &y, &step.y_new, tol);
        if !control.judge(err, trial.h).map_err(|s| s.at(t, &y))? {
            continue;
        }
        t = trial.t_new;
        y = step.y_new;
        k1 = step.k7;
        if trial.last {
            return Ok(Outcome {
                y,
                accepted: control.accepted,
                rejected: control.rejected,
                evaluations,
                h_next: control.h,
                f_end: Some(k1),
            });
        }
    }
}

/// Consecutive halvings of a trial step whose right-hand side returned an error before
/// [`integrate`] gives up with [`SolverError::Rhs`].
pub const RHS_RETRIES: usize = 4;

fn invalid(msg: String) -> Result<(), SolverError> {
    Err(SolverError::InvalidRequest(msg))
}

/// Checks the request; see [`integrate`] for the rules.
fn validate<const N: usize>(
    t0: f64,
    y0: &[f64; N],
    t_end: f64,
    opts: &Options,
) -> Result<(), SolverError> {
    if !t0.is_finite() {
        return invalid(format!("start time t0 = {t0} s is not finite"));
    }
    if !t_end.is_finite() {
        return invalid(format!("end time t_end = {t_end} s is not finite"));
    }
    if t_end < t0 {
        return invalid(format!(
            "end time t_end = {t_end} s is before the start time t0 = {t0} s"
        ));
    }
    if !(t_end - t0).is_finite() {
        return invalid(format!(
            "interval [{t0}, {t_end}] s is too long to represent"
        ));
    }
    if let Some((i, v)) = y0.iter().enumerate().find(|(_, v)| !v.is_finite()) {
        return invalid(format!("initial state component {i} = {v} is not finite"));
    }
    let Options {
        rtol,
        atol,
        h_min,
        h_max,
        max_steps,
    } = *opts;
    if !(rtol.is_finite() && rtol >= 0.0) {
        return invalid(format!("rtol = {rtol} must be finite and non-negative"));
    }
    if !(atol.is_finite() && atol >= 0.0) {
        return invalid(format!("atol = {atol} must be finite and non-negative"));
    }
    if rtol == 0.0 && atol == 0.0 {
        return invalid("rtol and atol are both zero".to_string());
    }
    if !(h_min.is_finite() && h_min > 0.0) {
        return invalid(format!("h_min = {h_min} s must be finite and positive"));
    }
    if h_max.is_nan() || h_max < h_min {
        return invalid(format!(
            "h_max = {h_max} s must be at least h_min = {h_min} s"
        ));
    }
    if max_steps == 0 {
        return invalid("max_steps must be at least 1".to_string());
    }
    Ok(())
}
