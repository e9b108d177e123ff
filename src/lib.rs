//! Flapping-wing micro air vehicle of Madangopal, Khan and Agrawal (J. Mech. Design 127, 2005):
//! a crank drives two four-bar linkages that flap the wings, with rigid-link dynamics,
//! DeLaurier's quasi-steady strip aerodynamics and thorax-like tension springs.
//!
//! - [`model`]: the physics (no FMI).
//! - [`solver`]: the adaptive Runge-Kutta integrator (the `ode-solver` crate, re-exported).
//!
//! No FMI here: the FlappingWing FMU (the variable table and the binding to `fmi-export`) is
//! the crate `flapping-wing-fmu` in `flapping-wing-fmu/`.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod model;
pub use ode_solver as solver;
