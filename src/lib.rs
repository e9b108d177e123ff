//! Flapping-wing micro air vehicle of Madangopal, Khan and Agrawal (J. Mech. Design 127, 2005):
//! a crank drives two four-bar linkages that flap the wings, with rigid-link dynamics,
//! DeLaurier's quasi-steady strip aerodynamics and thorax-like tension springs.
//!
//! - [`model`]: the physics (no FMI).
//! - [`solver`]: the adaptive Runge-Kutta integrator (the `ode-solver` crate, re-exported).
//! - [`fmi2`]: the FlappingWing FMU: the vehicle's variable table and its binding to the
//!   generic FMI 2.0 layer of `fmi2-slave` (no aerodynamics).

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod fmi2;
pub mod model;
pub use ode_solver as solver;
