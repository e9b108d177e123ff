//! A model-independent FMI layer: FMI 2.0 and FMI 3.0, model exchange and co-simulation, in
//! one binary, from one model core.
//!
//! A model crate implements [`Model`] (its settings, its variable table, its continuous
//! states with their derivatives and its outputs) and invokes [`export_fmi2!`] and
//! [`export_fmi3!`] once each; this crate provides everything else:
//!
//! - [`types`], [`types3`]: the C types of the standards.
//! - [`variables`]: the types of a variable table (value references, names, units, start
//!   values, dependencies, published ranges, FMI 3.0 arrays), its builders and the GUID hash.
//! - [`units`]: the SI unit catalogue the tables use.
//! - [`model`]: the [`Model`] trait and the continuous-state vector.
//! - [`instance`]: the state machines of both standards, the clock and the integrator calls
//!   (safe Rust): the one core both ABIs reach.
//! - [`serialize`]: FMU state blobs.
//! - [`xml`], [`xml3`]: modelDescription.xml of each standard from the table, in schema order.
//! - [`reference`](mod@reference): the default experiment simulated in-process (the reference result).
//! - [`exports`], [`exports3`]: the generic C functions of each standard and the export macros
//!   (the only `unsafe` code with the types).
//! - `hostile` (feature `hostile`) and `harness` (feature `testing`, for the FMU crates' tests
//!   only): the hostile host and the checks every FMU must pass; the FMUs do not carry them.
//!
//! The co-simulation layer owns the integrator: each fmi2DoStep / fmi3DoStep integrates the
//! model's continuous states with the adaptive Dormand-Prince integrator of [`ode_solver`].

#![deny(unsafe_code)]
#![warn(missing_docs)]

// The C boundary: all the unsafe code of the FMU crates, each block with its SAFETY line.
#[allow(unsafe_code)]
pub mod exports;
// The FMI 3.0 C boundary: the same core through the FMI 3.0 signatures.
#[allow(unsafe_code)]
pub mod exports3;
// The hostile host drives the exported C functions in-process, as a host would: it is the
// other side of the FFI boundary, with a SAFETY line at each block. Behind the feature
// `hostile` (part of `testing`), so the FMUs' binaries do not carry it.
#[cfg(any(test, feature = "hostile"))]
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
