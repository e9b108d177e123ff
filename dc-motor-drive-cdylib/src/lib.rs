//! The DcMotorDrive FMU's shared object: its 44 FMI 2.0 C functions, emitted once by the
//! generic layer's macro for [`dc_motor_drive_fmu::DriveFmu`]. This cdylib-only crate is the
//! only place they are emitted (packaging zips it as `binaries/linux64/DcMotorDrive.so`).

#![forbid(unsafe_code)]
#![warn(missing_docs)]

fmi2_slave::export_fmi2!(dc_motor_drive_fmu::DriveFmu);
