//! The physics of the vehicle: linkage kinematics, link dynamics, springs and DeLaurier strip
//! aerodynamics. Nothing here knows of FMI.

pub mod aero;
pub mod cycle;
pub mod dynamics;
pub mod error;
pub mod kinematics;
pub mod params;
pub mod ranges;
pub mod spring;
pub mod validate;
pub mod vehicle;

pub use error::{ModelError, ParamError};
pub use params::Params;
pub use vehicle::{HeldRates, Hints, Limit, LoadTorque, Rates, Snapshot, StallMode, Vehicle};
