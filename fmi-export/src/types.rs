//! The C types of FMI 2.0 (`fmi2TypesPlatform.h`, `fmi2FunctionTypes.h`), written by hand so
//! that building the FMU needs no libclang. `flapping-wing-fmu/tests/fmi2_types.rs` checks them against the
//! bindgen-generated ones of the `fmi-sys` crate.

use std::ffi::{c_char, c_int, c_uint, c_void};

/// `fmi2Component`: the opaque instance pointer.
pub type Fmi2Component = *mut c_void;
/// `fmi2ComponentEnvironment`: the host's opaque pointer, passed back to the logger.
pub type Fmi2ComponentEnvironment = *mut c_void;
/// `fmi2FMUstate`: an opaque saved state.
pub type Fmi2FmuState = *mut c_void;
/// `fmi2ValueReference`.
pub type Fmi2ValueReference = c_uint;
/// `fmi2Real`.
pub type Fmi2Real = f64;
/// `fmi2Integer`.
pub type Fmi2Integer = c_int;
/// `fmi2Boolean`: a C `int`, not a Rust `bool`.
pub type Fmi2Boolean = c_int;
/// `fmi2Char`.
pub type Fmi2Char = c_char;
/// `fmi2String`: a NUL-terminated UTF-8 string.
pub type Fmi2String = *const Fmi2Char;
/// `fmi2Byte`.
pub type Fmi2Byte = c_char;

/// `fmi2True`.
pub const FMI2_TRUE: Fmi2Boolean = 1;
/// `fmi2False`.
pub const FMI2_FALSE: Fmi2Boolean = 0;
/// `fmi2TypesPlatform`, NUL-terminated.
pub const FMI2_TYPES_PLATFORM: &[u8] = b"default\0";
/// `fmi2Version`, NUL-terminated.
pub const FMI2_VERSION: &[u8] = b"2.0\0";

/// `fmi2Status`.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq, PartialOrd, Ord)]
pub enum Fmi2Status {
    /// All well.
    Ok = 0,
    /// Things are not quite right, but the computation can continue.
    Warning = 1,
    /// The step was not done (co-simulation: the slave cannot reach the communication point).
    Discard = 2,
    /// The call failed; the instance may be reset or restored.
    Error = 3,
    /// The instance is unusable; only fmi2FreeInstance is allowed.
    Fatal = 4,
    /// An asynchronous step is running (never returned by this FMU).
    Pending = 5,
}

/// `fmi2Type`: the interface an instance is created for.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fmi2Type {
    /// Model exchange.
    ModelExchange = 0,
    /// Co-simulation.
    CoSimulation = 1,
}

/// `fmi2StatusKind`: what fmi2Get*Status asks for.
#[repr(C)]
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Fmi2StatusKind {
    /// Status of the last fmi2DoStep.
    DoStepStatus = 0,
    /// Description of a pending step.
    PendingStatus = 1,
    /// Time of the last successful step.
    LastSuccessfulTime = 2,
    /// Whether the slave wants to end the simulation.
    Terminated = 3,
}

/// `fmi2CallbackLogger`. The message is a printf format in the standard; this FMU always
/// passes a finished message with every `%` doubled.
pub type Fmi2CallbackLogger = Option<
    unsafe extern "C" fn(
        component_environment: Fmi2ComponentEnvironment,
        instance_name: Fmi2String,
        status: Fmi2Status,
        category: Fmi2String,
        message: Fmi2String,
        ...
    ),
>;
/// `fmi2CallbackAllocateMemory`.
pub type Fmi2CallbackAllocateMemory =
    Option<unsafe extern "C" fn(nobj: usize, size: usize) -> *mut c_void>;
/// `fmi2CallbackFreeMemory`.
pub type Fmi2CallbackFreeMemory = Option<unsafe extern "C" fn(obj: *mut c_void)>;
/// `fmi2StepFinished`.
pub type Fmi2StepFinished = Option<
    unsafe extern "C" fn(component_environment: Fmi2ComponentEnvironment, status: Fmi2Status),
>;

/// `fmi2CallbackFunctions`.
#[repr(C)]
#[derive(Debug, Clone, Copy)]
pub struct Fmi2CallbackFunctions {
    /// Logger; NULL makes fmi2Instantiate fail.
    pub logger: Fmi2CallbackLogger,
    /// Allocator (unused: Rust owns its memory).
    pub allocate_memory: Fmi2CallbackAllocateMemory,
    /// Deallocator (unused).
    pub free_memory: Fmi2CallbackFreeMemory,
    /// Asynchronous step callback (unused: steps are synchronous).
    pub step_finished: Fmi2StepFinished,
    /// The host's pointer, passed back to the logger.
    pub component_environment: Fmi2ComponentEnvironment,
}

/// `fmi2EventInfo` (model exchange).
#[repr(C)]
#[derive(Debug, Clone, Copy, Default)]
pub struct Fmi2EventInfo {
    /// Another event iteration is needed.
    pub new_discrete_states_needed: Fmi2Boolean,
    /// The model wants to stop.
    pub terminate_simulation: Fmi2Boolean,
    /// Nominals of the continuous states changed.
    pub nominals_of_continuous_states_changed: Fmi2Boolean,
    /// Values of the continuous states changed.
    pub values_of_continuous_states_changed: Fmi2Boolean,
    /// `next_event_time` is defined.
    pub next_event_time_defined: Fmi2Boolean,
    /// Time of the next time event [s].
    pub next_event_time: Fmi2Real,
}
