//! Errors of the model layer.

use std::path::Path;
use thiserror::Error;

/// A parameter set that cannot be used, or a parameter file that cannot be read.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ParamError {
    /// A field, or a combination of fields, violates a condition.
    #[error("invalid parameter `{field}`: {condition}")]
    Invalid {
        /// Dotted path of the offending field, e.g. `geometry.crank_length`.
        field: String,
        /// The violated condition with the actual values.
        condition: String,
    },
    /// The text is not a parameter set of this model.
    #[error("cannot parse parameters: {0}")]
    Parse(String),
    /// A parameter file could not be read or written.
    #[error("parameter file {path}: {message}")]
    File {
        /// The file's path.
        path: String,
        /// What went wrong.
        message: String,
    },
}

impl ParamError {
    /// An `Invalid` error for `field` with the violated `condition`.
    pub fn invalid(field: impl Into<String>, condition: impl Into<String>) -> Self {
        ParamError::Invalid {
            field: field.into(),
            condition: condition.into(),
        }
    }

    pub(crate) fn file(path: &Path, message: impl Into<String>) -> Self {
        ParamError::File {
            path: path.display().to_string(),
            message: message.into(),
        }
    }
}

/// A failure while evaluating the dynamics.
#[derive(Debug, Clone, PartialEq, Error)]
pub enum ModelError {
    /// The state or the input is not finite.
    #[error("non-finite {what}: {value}")]
    NonFinite {
        /// Which quantity.
        what: &'static str,
        /// Its value.
        value: f64,
    },
    /// The crank acceleration could not be solved consistently with the aerodynamic loads.
    #[error("crank acceleration did not converge after {iterations} evaluations (last change {last_change:e} rad/s^2)")]
    AccelerationNotConverged {
        /// Residual evaluations made.
        iterations: usize,
        /// Size of the last update.
        last_change: f64,
    },
    /// A held stall state of another strip count than the vehicle's.
    #[error("stall state of {got} strip blocks held on a vehicle of {expected}")]
    StallStateMismatch {
        /// The vehicle's blocks of strips.
        expected: usize,
        /// The stall state's.
        got: usize,
    },
}
