//! Adaptive embedded Runge-Kutta integration for co-simulation steps.
//!
//! The model is a pure right-hand side `f(t, y) -> dy/dt`; the solver owns the step size and
//! the error control, and lands exactly on the requested end time.

use thiserror::Error;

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
    StepSizeTooSmall { t: f64, h: f64, y: Vec<f64> },
    /// The right-hand side or the state became NaN or infinite.
    #[error("non-finite state or derivative at t = {t} s")]
    NonFinite { t: f64, y: Vec<f64> },
    /// `Options::max_steps` were taken without reaching the end time.
    #[error("{steps} steps taken without reaching the end time; stopped at t = {t} s")]
    TooManySteps { t: f64, steps: usize, y: Vec<f64> },
    /// The right-hand side reported an error.
    #[error("model error at t = {t} s: {message}")]
    Rhs {
        t: f64,
        message: String,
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
}

/// Integrates dy/dt = f(t, y) from (t0, y0) to exactly t_end with Dormand-Prince 5(4)
/// (FSAL, PI step-size control). `h_start` is the first trial step (0 picks one).
pub fn integrate<const N: usize, E: std::fmt::Display>(
    f: impl FnMut(f64, &[f64; N]) -> Result<[f64; N], E>,
    t0: f64,
    y0: [f64; N],
    t_end: f64,
    h_start: f64,
    opts: &Options,
) -> Result<Outcome<N>, SolverError> {
    let _ = (f, t0, y0, t_end, h_start, opts);
    todo!()
}
