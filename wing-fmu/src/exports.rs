//! The FlappingWing FMU's 44 FMI 2.0 C functions, emitted once by the generic layer's macro.
//! This is the only place they are emitted: every cdylib that links this crate exports them.

pub use fmi2_slave::exports::EXPORTED;

fmi2_slave::export_fmi2!(super::VehicleFmu);
