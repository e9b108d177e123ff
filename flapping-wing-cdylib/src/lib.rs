//! The FlappingWing FMU's shared object: its 44 FMI 2.0 C functions, emitted once by the
//! generic layer's macro for [`flapping_wing_fmu::VehicleFmu`]. This cdylib-only crate is the
//! only place they are emitted (packaging zips it as `binaries/linux64/FlappingWing.so`).

#![forbid(unsafe_code)]
#![warn(missing_docs)]

fmi2_slave::export_fmi2!(flapping_wing_fmu::VehicleFmu);
