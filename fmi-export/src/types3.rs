//! The C types of FMI 3.0 (`fmi3PlatformTypes.h`, `fmi3FunctionTypes.h`) that this FMU's
//! functions take, written by hand so that building the FMU needs no libclang. A test checks
//! them against the bindgen-generated ones of the `fmi-sys` crate.

use std::ffi::{c_char, c_void};

/// `fmi3Instance`: the opaque instance pointer.
pub type Fmi3Instance = *mut c_void;
/// `fmi3InstanceEnvironment`: the host's opaque pointer, passed back to the logger.
pub type Fmi3InstanceEnvironment = *mut c_void;
/// `fmi3FMUState`: an opaque saved state.
pub type Fmi3FmuState = *mut c_void;
/// `fmi3ValueReference`.
pub type Fmi3ValueReference = u32;
/// `fmi3Float32`.
pub type Fmi3Float32 = f32;
/// `fmi3Float64`.
pub type Fmi3Float64 = f64;
/// `fmi3Int8`.
pub type Fmi3Int8 = i8;
/// `fmi3UInt8`.
pub type Fmi3UInt8 = u8;
/// `fmi3Int16`.
pub type Fmi3Int16 = i16;
/// `fmi3UInt16`.
pub type Fmi3UInt16 = u16;
/// `fmi3Int32`.
pub type Fmi3Int32 = i32;
/// `fmi3UInt32`.
pub type Fmi3UInt32 = u32;
/// `fmi3Int64`.
pub type Fmi3Int64 = i64;
/// `fmi3UInt64`.
pub type Fmi3UInt64 = u64;
/// `fmi3Boolean`: a C `bool` (one byte), read as a byte so that any value a host passes is
/// defined (0 is false, anything else true).
pub type Fmi3Boolean = u8;
/// `fmi3Char`.
pub type Fmi3Char = c_char;
/// `fmi3String`: a NUL-terminated UTF-8 string.
pub type Fmi3String = *const Fmi3Char;
/// `fmi3Byte`.
pub type Fmi3Byte = u8;
/// `fmi3Binary`.
pub type Fmi3Binary = *const Fmi3Byte;
/// `fmi3Clock`: a C `bool`, read as a byte.
pub type Fmi3Clock = u8;

/// `fmi3True`.
pub const FMI3_TRUE: Fmi3Boolean = 1;
/// `fmi3False`.
pub const FMI3_FALSE: Fmi3Boolean = 0;
/// `fmi3Version`, NUL-terminated.
pub const FMI3_VERSION: &[u8] = b"3.0\0";

/// `fmi3Status`: the same values as `fmi2Status` (without Pending).
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Fmi3Status {
    /// All well.
    Ok = 0,
    /// Things are not quite right, but the computation can continue.
    Warning = 1,
    /// The call did nothing (co-simulation: the step was not completed).
    Discard = 2,
    /// The call failed; the instance is in state Terminated.
    Error = 3,
    /// The instance is unusable; only fmi3FreeInstance is allowed.
    Fatal = 4,
}

impl From<crate::types::Fmi2Status> for Fmi3Status {
    fn from(s: crate::types::Fmi2Status) -> Self {
        use crate::types::Fmi2Status as S;
        match s {
            S::Ok => Fmi3Status::Ok,
            S::Warning => Fmi3Status::Warning,
            S::Discard => Fmi3Status::Discard,
            S::Error | S::Pending => Fmi3Status::Error,
            S::Fatal => Fmi3Status::Fatal,
        }
    }
}

/// `fmi3DependencyKind`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fmi3DependencyKind {
    /// The unknown does not depend on the known.
    Independent = 0,
    /// It depends on it with a constant factor.
    Constant = 1,
    /// With a factor fixed after initialisation.
    Fixed = 2,
    /// With a factor that changes only at events.
    Tunable = 3,
    /// With a factor that may change at every step.
    Discrete = 4,
    /// Any dependency (the kind is not known).
    Dependent = 5,
}

/// `fmi3IntervalQualifier` (clocks; this FMU has none), as its C `int`.
pub type Fmi3IntervalQualifier = std::ffi::c_int;

/// `fmi3LogMessageCallback`: the message is plain text (not a format).
pub type Fmi3LogMessageCallback = Option<
    unsafe extern "C" fn(
        instance_environment: Fmi3InstanceEnvironment,
        status: Fmi3Status,
        category: Fmi3String,
        message: Fmi3String,
    ),
>;

/// `fmi3IntermediateUpdateCallback` (never called: no intermediate update).
pub type Fmi3IntermediateUpdateCallback = Option<
    unsafe extern "C" fn(
        instance_environment: Fmi3InstanceEnvironment,
        intermediate_update_time: Fmi3Float64,
        intermediate_variable_set_requested: Fmi3Boolean,
        intermediate_variable_get_allowed: Fmi3Boolean,
        intermediate_step_finished: Fmi3Boolean,
        can_return_early: Fmi3Boolean,
        early_return_requested: *mut Fmi3Boolean,
        early_return_time: *mut Fmi3Float64,
    ),
>;

/// `fmi3ClockUpdateCallback` (scheduled execution; not offered).
pub type Fmi3ClockUpdateCallback =
    Option<unsafe extern "C" fn(instance_environment: Fmi3InstanceEnvironment)>;

/// `fmi3LockPreemptionCallback` and `fmi3UnlockPreemptionCallback` (scheduled execution; not
/// offered).
pub type Fmi3PreemptionCallback = Option<unsafe extern "C" fn()>;
