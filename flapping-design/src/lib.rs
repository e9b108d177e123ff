//! Design tools for the flapping-wing vehicle of Madangopal, Khan and Agrawal (2005): the
//! paper's analyses (constant-speed cycle, twist and flight-speed sweeps, cruise trim, spring
//! optimisation) and the torque-driven simulation, writing CSV, JSON and PNG plots.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

pub mod analysis;
pub mod cmd;
pub mod elastic;
pub mod grid;
pub mod optim;
pub mod output;
pub mod paths;
pub mod plot;
pub mod roots;
pub mod rows;
pub mod spring;
