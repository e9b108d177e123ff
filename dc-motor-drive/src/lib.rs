//! # dc-motor-drive
//!
//! A battery-fed brushed coreless DC motor with a gearbox, driving the crank of the
//! flapping-wing vehicle. Pure physics, no FMI: the model is algebraic in (state of charge,
//! throttle, crank speed) plus one state, the state of charge, whose rate is [`soc_rate`].
//!
//! Defaults: FAULHABER 1524 T 003 SR motor, 45:1 gearbox at 70 % efficiency, 1S 240 mAh LiPo.
//! Equations, sources and assumptions: `dc-motor-drive/README.md`.
//!
//! ```
//! use dc_motor_drive::{operating_point, soc_rate, DriveParams};
//! let p = DriveParams::default();
//! p.validate().unwrap();
//! let op = operating_point(&p, 1.0, 0.85, 22.0);
//! assert!(op.crank_torque > 0.0);
//! assert!(op.power_residual().abs() <= 1e-12 * op.power_scale());
//! assert!(soc_rate(&p, &op) < 0.0);
//! ```

#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod drive;
mod params;

pub use drive::{
    crank_torque_speed_curve, operating_point, soc_rate, try_operating_point, Operating,
    THROTTLE_RANGE,
};
pub use params::{
    bounds_of, BatteryParams, DriveParams, GearboxParams, MotorParams, OcvPoint, Range, MAX_CELLS,
    RANGES, RPM,
};

/// Errors of parameter validation and of the strict entry point.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
pub enum DriveError {
    /// A parameter breaks a condition; `field` is its dotted path, e.g. `gearbox.efficiency`.
    #[error("invalid parameter {field} = {value}: must be {condition}")]
    InvalidParameter {
        /// Dotted path of the parameter.
        field: String,
        /// The condition it breaks, e.g. "finite and in (0, 1000] A h".
        condition: String,
        /// The value given, in the parameter's SI unit.
        value: f64,
    },
    /// An input of [`try_operating_point`] is NaN or infinite.
    #[error("input {input} = {value} is not finite")]
    NonFiniteInput {
        /// Name of the input.
        input: &'static str,
        /// The value given.
        value: f64,
    },
}
