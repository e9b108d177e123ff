//! A model-independent FMI 2.0 layer: model exchange and co-simulation in one binary.
//!
//! A model crate implements [`Model`] (its settings, its variable table, its continuous
//! states with their derivatives and its outputs) and invokes [`export_fmi2!`] once; this
//! crate provides everything else:
//!
//! - [`types`]: the C types of the standard.
//! - [`variables`]: the types of a variable table (value references, names, units, start
//!   values, dependencies), its builders and the GUID hash.
//! - [`units`]: the SI unit catalogue the tables use.
//! - [`model`]: the [`Model`] trait and the continuous-state vector.
//! - [`instance`]: the state machines, the clock and the integrator calls (safe Rust).
//! - [`serialize`]: FMU state blobs.
//! - [`xml`]: modelDescription.xml from the table, in schema order.
//! - [`reference`](mod@reference): the default experiment simulated in-process (the reference result).
//! - [`exports`]: the generic C functions and the [`export_fmi2!`] macro (the only `unsafe`
//!   code with `types`).
//! - `harness` (feature `testing`, for the FMU crates' tests only): an in-process host and
//!   the checks every FMU must pass.
//!
//! The co-simulation layer owns the integrator: each fmi2DoStep integrates the model's
//! continuous states with the adaptive Dormand-Prince integrator of [`ode_solver`].

#![deny(unsafe_code)]
#![warn(missing_docs)]

// The C boundary: all the unsafe code of the FMU crates, each block with its SAFETY line.
#[allow(unsafe_code)]
pub mod exports;
// The FMI 3.0 C boundary: the same core through the FMI 3.0 signatures.
#[allow(unsafe_code)]
pub mod exports3;
// The hostile host drives the exported C functions in-process, as a host would: it is the
// other side of the FFI boundary, with a SAFETY line at each block.
#[allow(unsafe_code)]
pub mod hostile;
// The shared test harness is a host too: it calls the exported functions with raw pointers.
#[cfg(feature = "testing")]
#[allow(unsafe_code)]
pub mod harness;
pub mod instance;
pub mod model;
pub mod reference;
pub mod serialize;
pub mod types;
pub mod types3;
pub mod units;
pub mod variables;
pub mod xml;
pub mod xml3;

#[cfg(test)]
#[allow(unsafe_code)] // the C-API tests call the exports as a host
mod tests;
#[cfg(test)]
mod toy;

pub use model::{guid, token, Model, States, StepResult};
pub use ode_solver;
