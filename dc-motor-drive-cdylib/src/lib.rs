//! The DcMotorDrive FMU's shared object: its 44 FMI 2.0 and 75 FMI 3.0 C functions, emitted once
//! each by the generic layer's macros for [`dc_motor_drive_fmu::DriveFmu`]. This cdylib-only crate is the only
//! place they are emitted; packaging zips the one binary into both FMUs
//! (`binaries/linux64/DcMotorDrive.so` of the FMI 2.0 FMU, `binaries/x86_64-linux/DcMotorDrive.so` of the
//! FMI 3.0 FMU), so both standards run the same model code.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

fmi_export::export_fmi2!(dc_motor_drive_fmu::DriveFmu);
fmi_export::export_fmi3!(dc_motor_drive_fmu::DriveFmu);
