//! The FMI 2.0 co-simulation layer. It knows the model only through [`crate::model::Params`],
//! [`crate::model::Vehicle`] and [`crate::model::Snapshot`]; no aerodynamics here.
//!
//! - [`types`]: the C types of the standard.
//! - [`variables`]: THE variable table (value references, names, units, start values).
//! - [`settings`]: what a host sets before initialisation.
//! - [`instance`]: the state machine and the step bookkeeping (safe Rust).
//! - [`serialize`]: FMU state blobs.
//! - [`xml`]: modelDescription.xml from the table.
//! - [`reference`]: the default experiment simulated in-process (the reference result).
//! - [`exports`]: the `extern "C"` functions (the only `unsafe` code with `types`).

pub mod exports;
pub mod instance;
pub mod reference;
pub mod serialize;
pub mod settings;
pub mod types;
pub mod variables;
pub mod xml;
