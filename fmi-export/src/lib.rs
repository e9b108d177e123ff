#![doc = include_str!("../README.md")]
#![deny(unsafe_code)]
#![warn(missing_docs)]

// The C boundary: all the unsafe code of the FMU crates, each block with its SAFETY line.
#[allow(unsafe_code)]
pub mod exports;
// The FMI 3.0 C boundary: the same core through the FMI 3.0 signatures.
#[allow(unsafe_code)]
pub mod exports3;
pub mod instance;
pub mod model;
pub mod reference;
pub mod serialize;
pub mod standard;
pub mod toy;
pub mod types;
pub mod types3;
pub mod units;
pub mod variables;
pub mod xml;
pub mod xml3;

#[cfg(test)]
#[allow(unsafe_code)] // the C-API tests call the exports as a host
mod tests;

pub use model::{guid, token, Model, States, StepResult};
pub use ode_solver;
pub use standard::Standard;
