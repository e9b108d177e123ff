//! Flapping-wing micro air vehicle of Madangopal, Khan and Agrawal (J. Mech. Design 127, 2005):
//! a crank drives two four-bar linkages that flap the wings, with rigid-link dynamics,
//! DeLaurier's quasi-steady strip aerodynamics and thorax-like tension springs.
//!
//! - [`model`]: the physics (no FMI).
//! - [`solver`]: the adaptive Runge-Kutta integrator.
//! - [`fmi2`]: the FMI 2.0 co-simulation layer (no aerodynamics).

pub mod fmi2;
pub mod model;
pub mod solver;
