//! The FMI 3.0 C functions, generic over the [`Model`](crate::Model): the same instance
//! core as the FMI 2.0 ones (state machine, variables, logging, FMU state, work budget,
//! stepping), reached through the FMI 3.0 signatures. Each one null-checks its pointers,
//! runs inside `catch_unwind`, checks the FMI 3.0 state machine, maps the instance's
//! `Result` to an `fmi3Status` (an fmi3Error leads to state Terminated) and logs through the
//! host's `logMessage` callback when logging is on.
//!
//! An FMU crate invokes [`export_fmi3!`](crate::export_fmi3) once with its model type, which
//! emits every function of `fmi3Functions.h` as `#[no_mangle]`, each forwarding to the
//! generic function of the same name here; the signatures are written once, in the hidden
//! `__export_fmi3_functions!`, and [`EXPORTED`] is generated from the same list.
//!
//! What FMI 3.0 offers and the model has not (scheduled execution, clocks, Binary and
//! String variables, event mode in co-simulation, directional and adjoint derivatives,
//! per-element dependencies, output derivatives) is refused with a logged reason.
//!
//! - [`common`]: instantiation, the lifecycle, Configuration Mode, get/set.
//! - [`fmu_state`]: saved, serialized and restored FMU states.
//! - [`co_simulation`] and [`model_exchange`]: the functions of each interface.

pub mod co_simulation;
pub mod common;
pub mod fmu_state;
pub mod model_exchange;

pub use co_simulation::*;
pub use common::*;
pub use fmu_state::*;
pub use model_exchange::*;

use crate::exports::ffi::with_instance;
use crate::instance::{Call, CallResult, Instance};
use crate::model::Model;
use crate::types3::{Fmi3Instance, Fmi3Status};

/// [`with_instance`](crate::exports::ffi::with_instance) for an FMI 3.0 function.
pub(crate) fn with_instance3<M: Model>(
    c: Fmi3Instance,
    name: &str,
    call: Call,
    f: impl FnOnce(&mut Instance<M>) -> CallResult,
) -> Fmi3Status {
    with_instance::<M>(c, name, call, f).into()
}

/// The one list of the FMI 3.0 functions (every function of `fmi3Functions.h`): calls
/// `$crate::$then!` with `{ $pass }` followed by one `generic|plain fn name(args) -> ret;`
/// per function (in [`crate::exports3`] each has a function of the same name).
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi3_functions {
    ($then:ident { $($pass:tt)* }) => {
        $crate::$then! { { $($pass)* }
            plain fn fmi3GetVersion() -> *const ::std::ffi::c_char;
            generic fn fmi3SetDebugLogging(c: $crate::types3::Fmi3Instance, logging_on: $crate::types3::Fmi3Boolean, n: usize, categories: *const $crate::types3::Fmi3String) -> $crate::types3::Fmi3Status;
            generic fn fmi3InstantiateModelExchange(instance_name: $crate::types3::Fmi3String, token: $crate::types3::Fmi3String, _resource_path: $crate::types3::Fmi3String, _visible: $crate::types3::Fmi3Boolean, logging_on: $crate::types3::Fmi3Boolean, env: $crate::types3::Fmi3InstanceEnvironment, log_message: $crate::types3::Fmi3LogMessageCallback) -> $crate::types3::Fmi3Instance;
            generic fn fmi3InstantiateCoSimulation(instance_name: $crate::types3::Fmi3String, token: $crate::types3::Fmi3String, _resource_path: $crate::types3::Fmi3String, _visible: $crate::types3::Fmi3Boolean, logging_on: $crate::types3::Fmi3Boolean, event_mode_used: $crate::types3::Fmi3Boolean, _early_return_allowed: $crate::types3::Fmi3Boolean, _required: *const $crate::types3::Fmi3ValueReference, n_required: usize, env: $crate::types3::Fmi3InstanceEnvironment, log_message: $crate::types3::Fmi3LogMessageCallback, _intermediate_update: $crate::types3::Fmi3IntermediateUpdateCallback) -> $crate::types3::Fmi3Instance;
            generic fn fmi3InstantiateScheduledExecution(_instance_name: $crate::types3::Fmi3String, _token: $crate::types3::Fmi3String, _resource_path: $crate::types3::Fmi3String, _visible: $crate::types3::Fmi3Boolean, _logging_on: $crate::types3::Fmi3Boolean, env: $crate::types3::Fmi3InstanceEnvironment, log_message: $crate::types3::Fmi3LogMessageCallback, _clock_update: $crate::types3::Fmi3ClockUpdateCallback, _lock: $crate::types3::Fmi3PreemptionCallback, _unlock: $crate::types3::Fmi3PreemptionCallback) -> $crate::types3::Fmi3Instance;
            generic fn fmi3FreeInstance(c: $crate::types3::Fmi3Instance) -> ();
            generic fn fmi3EnterInitializationMode(c: $crate::types3::Fmi3Instance, tolerance_defined: $crate::types3::Fmi3Boolean, tolerance: f64, start_time: f64, stop_time_defined: $crate::types3::Fmi3Boolean, stop_time: f64) -> $crate::types3::Fmi3Status;
            generic fn fmi3ExitInitializationMode(c: $crate::types3::Fmi3Instance) -> $crate::types3::Fmi3Status;
            generic fn fmi3EnterEventMode(c: $crate::types3::Fmi3Instance) -> $crate::types3::Fmi3Status;
            generic fn fmi3Terminate(c: $crate::types3::Fmi3Instance) -> $crate::types3::Fmi3Status;
            generic fn fmi3Reset(c: $crate::types3::Fmi3Instance) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetFloat32(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *mut f32, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetFloat64(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *mut f64, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetInt8(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *mut i8, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetUInt8(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *mut u8, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetInt16(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *mut i16, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetUInt16(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *mut u16, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetInt32(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *mut i32, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetUInt32(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *mut u32, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetInt64(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *mut i64, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetUInt64(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *mut u64, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetBoolean(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *mut $crate::types3::Fmi3Boolean, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetString(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *mut $crate::types3::Fmi3String, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetBinary(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, sizes: *mut usize, values: *mut $crate::types3::Fmi3Binary, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetClock(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *mut $crate::types3::Fmi3Clock) -> $crate::types3::Fmi3Status;
            generic fn fmi3SetFloat32(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *const f32, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3SetFloat64(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *const f64, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3SetInt8(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *const i8, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3SetUInt8(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *const u8, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3SetInt16(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *const i16, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3SetUInt16(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *const u16, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3SetInt32(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *const i32, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3SetUInt32(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *const u32, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3SetInt64(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *const i64, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3SetUInt64(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *const u64, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3SetBoolean(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *const $crate::types3::Fmi3Boolean, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3SetString(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *const $crate::types3::Fmi3String, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3SetBinary(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, sizes: *const usize, values: *const $crate::types3::Fmi3Binary, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3SetClock(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, values: *const $crate::types3::Fmi3Clock) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetNumberOfVariableDependencies(c: $crate::types3::Fmi3Instance, vr: u32, n: *mut usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetVariableDependencies(c: $crate::types3::Fmi3Instance, dependent: u32, element_of_dependent: *mut usize, independents: *mut u32, element_of_independents: *mut usize, kinds: *mut $crate::types3::Fmi3DependencyKind, n: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetFMUState(c: $crate::types3::Fmi3Instance, state: *mut $crate::types3::Fmi3FmuState) -> $crate::types3::Fmi3Status;
            generic fn fmi3SetFMUState(c: $crate::types3::Fmi3Instance, state: $crate::types3::Fmi3FmuState) -> $crate::types3::Fmi3Status;
            generic fn fmi3FreeFMUState(c: $crate::types3::Fmi3Instance, state: *mut $crate::types3::Fmi3FmuState) -> $crate::types3::Fmi3Status;
            generic fn fmi3SerializedFMUStateSize(c: $crate::types3::Fmi3Instance, state: $crate::types3::Fmi3FmuState, size: *mut usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3SerializeFMUState(c: $crate::types3::Fmi3Instance, state: $crate::types3::Fmi3FmuState, bytes: *mut u8, size: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3DeserializeFMUState(c: $crate::types3::Fmi3Instance, bytes: *const u8, size: usize, state: *mut $crate::types3::Fmi3FmuState) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetDirectionalDerivative(c: $crate::types3::Fmi3Instance, unknowns: *const u32, n_unknowns: usize, knowns: *const u32, n_knowns: usize, seed: *const f64, n_seed: usize, sensitivity: *mut f64, n_sensitivity: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetAdjointDerivative(c: $crate::types3::Fmi3Instance, unknowns: *const u32, n_unknowns: usize, knowns: *const u32, n_knowns: usize, seed: *const f64, n_seed: usize, sensitivity: *mut f64, n_sensitivity: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3EnterConfigurationMode(c: $crate::types3::Fmi3Instance) -> $crate::types3::Fmi3Status;
            generic fn fmi3ExitConfigurationMode(c: $crate::types3::Fmi3Instance) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetIntervalDecimal(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, intervals: *mut f64, qualifiers: *mut $crate::types3::Fmi3IntervalQualifier) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetIntervalFraction(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, counters: *mut u64, resolutions: *mut u64, qualifiers: *mut $crate::types3::Fmi3IntervalQualifier) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetShiftDecimal(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, shifts: *mut f64) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetShiftFraction(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, counters: *mut u64, resolutions: *mut u64) -> $crate::types3::Fmi3Status;
            generic fn fmi3SetIntervalDecimal(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, intervals: *const f64) -> $crate::types3::Fmi3Status;
            generic fn fmi3SetIntervalFraction(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, counters: *const u64, resolutions: *const u64) -> $crate::types3::Fmi3Status;
            generic fn fmi3SetShiftDecimal(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, shifts: *const f64) -> $crate::types3::Fmi3Status;
            generic fn fmi3SetShiftFraction(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, counters: *const u64, resolutions: *const u64) -> $crate::types3::Fmi3Status;
            generic fn fmi3EvaluateDiscreteStates(c: $crate::types3::Fmi3Instance) -> $crate::types3::Fmi3Status;
            generic fn fmi3UpdateDiscreteStates(c: $crate::types3::Fmi3Instance, discrete_states_need_update: *mut $crate::types3::Fmi3Boolean, terminate_simulation: *mut $crate::types3::Fmi3Boolean, nominals_changed: *mut $crate::types3::Fmi3Boolean, values_changed: *mut $crate::types3::Fmi3Boolean, next_event_time_defined: *mut $crate::types3::Fmi3Boolean, next_event_time: *mut f64) -> $crate::types3::Fmi3Status;
            generic fn fmi3EnterContinuousTimeMode(c: $crate::types3::Fmi3Instance) -> $crate::types3::Fmi3Status;
            generic fn fmi3CompletedIntegratorStep(c: $crate::types3::Fmi3Instance, _no_set_prior: $crate::types3::Fmi3Boolean, enter_event_mode: *mut $crate::types3::Fmi3Boolean, terminate_simulation: *mut $crate::types3::Fmi3Boolean) -> $crate::types3::Fmi3Status;
            generic fn fmi3SetTime(c: $crate::types3::Fmi3Instance, time: f64) -> $crate::types3::Fmi3Status;
            generic fn fmi3SetContinuousStates(c: $crate::types3::Fmi3Instance, x: *const f64, nx: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetContinuousStateDerivatives(c: $crate::types3::Fmi3Instance, dx: *mut f64, nx: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetEventIndicators(c: $crate::types3::Fmi3Instance, z: *mut f64, nz: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetContinuousStates(c: $crate::types3::Fmi3Instance, x: *mut f64, nx: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetNominalsOfContinuousStates(c: $crate::types3::Fmi3Instance, x: *mut f64, nx: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetNumberOfEventIndicators(c: $crate::types3::Fmi3Instance, n: *mut usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetNumberOfContinuousStates(c: $crate::types3::Fmi3Instance, n: *mut usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3EnterStepMode(c: $crate::types3::Fmi3Instance) -> $crate::types3::Fmi3Status;
            generic fn fmi3GetOutputDerivatives(c: $crate::types3::Fmi3Instance, vr: *const u32, nvr: usize, orders: *const i32, values: *mut f64, n_values: usize) -> $crate::types3::Fmi3Status;
            generic fn fmi3DoStep(c: $crate::types3::Fmi3Instance, current: f64, step: f64, _no_set_prior: $crate::types3::Fmi3Boolean, event_handling_needed: *mut $crate::types3::Fmi3Boolean, terminate_simulation: *mut $crate::types3::Fmi3Boolean, early_return: *mut $crate::types3::Fmi3Boolean, last_successful_time: *mut f64) -> $crate::types3::Fmi3Status;
            generic fn fmi3ActivateModelPartition(c: $crate::types3::Fmi3Instance, clock: u32, activation_time: f64) -> $crate::types3::Fmi3Status;
        }
    };
}

crate::__export_fmi3_functions!(__export_fmi_names {});

/// Emits every FMI 3.0 function (`fmi3Functions.h`) as `#[no_mangle] extern "C"` for a model
/// type, each calling the generic function of the same name in [`crate::exports3`]. Invoke
/// it exactly once, in the crate that builds the FMU's cdylib, beside
/// [`export_fmi2!`](crate::export_fmi2): one binary serves both standards.
///
/// ```ignore
/// fmi_export::export_fmi3!(flapping_wing_fmu::VehicleFmu); // in flapping-wing-cdylib/src/lib.rs
/// ```
#[macro_export]
macro_rules! export_fmi3 {
    ($model:ty) => {
        $crate::__export_fmi3_functions!(__export_fmi_shims { $model, exports3, "3.0" });
    };
}
