//! The FMI 2.0 C functions, generic over the [`Model`](crate::Model). Each one null-checks
//! its pointers, runs inside `catch_unwind`, checks the state machine, maps the instance's
//! `Result` to an `fmi2Status` and logs through the host's logger callback (never stderr).
//! A caught panic becomes fmi2Fatal with the panic message logged.
//!
//! Extern "C" functions cannot be generic: an FMU crate invokes
//! [`export_fmi2!`](crate::export_fmi2) once with its model type, which emits the 44
//! `#[no_mangle]` functions, each forwarding to the generic function of the same name here.
//! This crate never invokes the macro, so it exports nothing by itself. The 44 signatures
//! are written once, in the hidden `__export_fmi2_functions!`; the macro and [`EXPORTED`]
//! are both generated from that list.
//!
//! The helpers `__export_fmi2_functions!`, `__export_fmi_shims!` and `__export_fmi_names!`
//! are `#[macro_export]` because the expansion of `export_fmi2!` in the FMU's crate reaches
//! them through `$crate::`; they are not an interface of their own, hence `#[doc(hidden)]`
//! and the `__export_` prefix (the usual mark of a macro's private helpers). The FMI 3.0
//! functions (`crate::exports3`) use the same shims and names from their own list.
//!
//! - `ffi`: the host's logger, panic guarding, pointers to slices.
//! - [`common`]: instantiation, lifecycle, get/set (both interfaces).
//! - [`fmu_state`]: saved, serialized and restored FMU states.
//! - [`co_simulation`] and [`model_exchange`]: the functions of each interface.

pub mod co_simulation;
pub mod common;
pub(crate) mod ffi;
pub mod fmu_state;
pub mod model_exchange;
#[cfg(test)]
mod tests;

pub use co_simulation::*;
pub use common::*;
pub use fmu_state::*;
pub use model_exchange::*;

/// The one list of the 44 FMI 2.0 functions: calls `$crate::$then!` with `{ $pass }`
/// followed by one `generic|plain fn name(args) -> ret;` per function (`generic` ones take
/// the model type; in [`crate::exports`] each has a function of the same name).
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi2_functions {
    ($then:ident { $($pass:tt)* }) => {
        $crate::$then! { { $($pass)* }
            plain fn fmi2GetTypesPlatform() -> *const $crate::types::Fmi2Char;
            plain fn fmi2GetVersion() -> *const $crate::types::Fmi2Char;
            generic fn fmi2SetDebugLogging(c: $crate::types::Fmi2Component, logging_on: $crate::types::Fmi2Boolean, n: usize, categories: *const $crate::types::Fmi2String) -> $crate::types::Fmi2Status;
            generic fn fmi2Instantiate(instance_name: $crate::types::Fmi2String, fmu_type: ::std::ffi::c_int, fmu_guid: $crate::types::Fmi2String, _fmu_resource_location: $crate::types::Fmi2String, functions: *const $crate::types::Fmi2CallbackFunctions, _visible: $crate::types::Fmi2Boolean, logging_on: $crate::types::Fmi2Boolean) -> $crate::types::Fmi2Component;
            generic fn fmi2FreeInstance(c: $crate::types::Fmi2Component) -> ();
            generic fn fmi2SetupExperiment(c: $crate::types::Fmi2Component, tolerance_defined: $crate::types::Fmi2Boolean, tolerance: $crate::types::Fmi2Real, start_time: $crate::types::Fmi2Real, stop_time_defined: $crate::types::Fmi2Boolean, stop_time: $crate::types::Fmi2Real) -> $crate::types::Fmi2Status;
            generic fn fmi2EnterInitializationMode(c: $crate::types::Fmi2Component) -> $crate::types::Fmi2Status;
            generic fn fmi2ExitInitializationMode(c: $crate::types::Fmi2Component) -> $crate::types::Fmi2Status;
            generic fn fmi2Terminate(c: $crate::types::Fmi2Component) -> $crate::types::Fmi2Status;
            generic fn fmi2Reset(c: $crate::types::Fmi2Component) -> $crate::types::Fmi2Status;
            generic fn fmi2GetReal(c: $crate::types::Fmi2Component, vr: *const $crate::types::Fmi2ValueReference, nvr: usize, value: *mut $crate::types::Fmi2Real) -> $crate::types::Fmi2Status;
            generic fn fmi2GetInteger(c: $crate::types::Fmi2Component, vr: *const $crate::types::Fmi2ValueReference, nvr: usize, value: *mut $crate::types::Fmi2Integer) -> $crate::types::Fmi2Status;
            generic fn fmi2GetBoolean(c: $crate::types::Fmi2Component, vr: *const $crate::types::Fmi2ValueReference, nvr: usize, value: *mut $crate::types::Fmi2Boolean) -> $crate::types::Fmi2Status;
            generic fn fmi2GetString(c: $crate::types::Fmi2Component, vr: *const $crate::types::Fmi2ValueReference, nvr: usize, value: *mut $crate::types::Fmi2String) -> $crate::types::Fmi2Status;
            generic fn fmi2SetReal(c: $crate::types::Fmi2Component, vr: *const $crate::types::Fmi2ValueReference, nvr: usize, value: *const $crate::types::Fmi2Real) -> $crate::types::Fmi2Status;
            generic fn fmi2SetInteger(c: $crate::types::Fmi2Component, vr: *const $crate::types::Fmi2ValueReference, nvr: usize, value: *const $crate::types::Fmi2Integer) -> $crate::types::Fmi2Status;
            generic fn fmi2SetBoolean(c: $crate::types::Fmi2Component, vr: *const $crate::types::Fmi2ValueReference, nvr: usize, value: *const $crate::types::Fmi2Boolean) -> $crate::types::Fmi2Status;
            generic fn fmi2SetString(c: $crate::types::Fmi2Component, vr: *const $crate::types::Fmi2ValueReference, nvr: usize, value: *const $crate::types::Fmi2String) -> $crate::types::Fmi2Status;
            generic fn fmi2GetFMUstate(c: $crate::types::Fmi2Component, state: *mut $crate::types::Fmi2FmuState) -> $crate::types::Fmi2Status;
            generic fn fmi2SetFMUstate(c: $crate::types::Fmi2Component, state: $crate::types::Fmi2FmuState) -> $crate::types::Fmi2Status;
            generic fn fmi2FreeFMUstate(c: $crate::types::Fmi2Component, state: *mut $crate::types::Fmi2FmuState) -> $crate::types::Fmi2Status;
            generic fn fmi2SerializedFMUstateSize(c: $crate::types::Fmi2Component, state: $crate::types::Fmi2FmuState, size: *mut usize) -> $crate::types::Fmi2Status;
            generic fn fmi2SerializeFMUstate(c: $crate::types::Fmi2Component, state: $crate::types::Fmi2FmuState, bytes: *mut $crate::types::Fmi2Byte, size: usize) -> $crate::types::Fmi2Status;
            generic fn fmi2DeSerializeFMUstate(c: $crate::types::Fmi2Component, bytes: *const $crate::types::Fmi2Byte, size: usize, state: *mut $crate::types::Fmi2FmuState) -> $crate::types::Fmi2Status;
            generic fn fmi2GetDirectionalDerivative(c: $crate::types::Fmi2Component, unknown: *const $crate::types::Fmi2ValueReference, n_unknown: usize, known: *const $crate::types::Fmi2ValueReference, n_known: usize, dv_known: *const $crate::types::Fmi2Real, dv_unknown: *mut $crate::types::Fmi2Real) -> $crate::types::Fmi2Status;
            generic fn fmi2EnterEventMode(c: $crate::types::Fmi2Component) -> $crate::types::Fmi2Status;
            generic fn fmi2NewDiscreteStates(c: $crate::types::Fmi2Component, event_info: *mut $crate::types::Fmi2EventInfo) -> $crate::types::Fmi2Status;
            generic fn fmi2EnterContinuousTimeMode(c: $crate::types::Fmi2Component) -> $crate::types::Fmi2Status;
            generic fn fmi2CompletedIntegratorStep(c: $crate::types::Fmi2Component, no_set_prior: $crate::types::Fmi2Boolean, enter_event_mode: *mut $crate::types::Fmi2Boolean, terminate: *mut $crate::types::Fmi2Boolean) -> $crate::types::Fmi2Status;
            generic fn fmi2SetTime(c: $crate::types::Fmi2Component, time: $crate::types::Fmi2Real) -> $crate::types::Fmi2Status;
            generic fn fmi2SetContinuousStates(c: $crate::types::Fmi2Component, x: *const $crate::types::Fmi2Real, nx: usize) -> $crate::types::Fmi2Status;
            generic fn fmi2GetDerivatives(c: $crate::types::Fmi2Component, dx: *mut $crate::types::Fmi2Real, nx: usize) -> $crate::types::Fmi2Status;
            generic fn fmi2GetEventIndicators(c: $crate::types::Fmi2Component, z: *mut $crate::types::Fmi2Real, ni: usize) -> $crate::types::Fmi2Status;
            generic fn fmi2GetContinuousStates(c: $crate::types::Fmi2Component, x: *mut $crate::types::Fmi2Real, nx: usize) -> $crate::types::Fmi2Status;
            generic fn fmi2GetNominalsOfContinuousStates(c: $crate::types::Fmi2Component, x: *mut $crate::types::Fmi2Real, nx: usize) -> $crate::types::Fmi2Status;
            generic fn fmi2SetRealInputDerivatives(c: $crate::types::Fmi2Component, vr: *const $crate::types::Fmi2ValueReference, nvr: usize, order: *const $crate::types::Fmi2Integer, value: *const $crate::types::Fmi2Real) -> $crate::types::Fmi2Status;
            generic fn fmi2GetRealOutputDerivatives(c: $crate::types::Fmi2Component, vr: *const $crate::types::Fmi2ValueReference, nvr: usize, order: *const $crate::types::Fmi2Integer, value: *mut $crate::types::Fmi2Real) -> $crate::types::Fmi2Status;
            generic fn fmi2DoStep(c: $crate::types::Fmi2Component, current: $crate::types::Fmi2Real, step: $crate::types::Fmi2Real, no_set_prior: $crate::types::Fmi2Boolean) -> $crate::types::Fmi2Status;
            generic fn fmi2CancelStep(c: $crate::types::Fmi2Component) -> $crate::types::Fmi2Status;
            generic fn fmi2GetStatus(c: $crate::types::Fmi2Component, kind: ::std::ffi::c_int, value: *mut $crate::types::Fmi2Status) -> $crate::types::Fmi2Status;
            generic fn fmi2GetRealStatus(c: $crate::types::Fmi2Component, kind: ::std::ffi::c_int, value: *mut $crate::types::Fmi2Real) -> $crate::types::Fmi2Status;
            generic fn fmi2GetIntegerStatus(c: $crate::types::Fmi2Component, kind: ::std::ffi::c_int, value: *mut $crate::types::Fmi2Integer) -> $crate::types::Fmi2Status;
            generic fn fmi2GetBooleanStatus(c: $crate::types::Fmi2Component, kind: ::std::ffi::c_int, value: *mut $crate::types::Fmi2Boolean) -> $crate::types::Fmi2Status;
            generic fn fmi2GetStringStatus(c: $crate::types::Fmi2Component, kind: ::std::ffi::c_int, value: *mut $crate::types::Fmi2String) -> $crate::types::Fmi2Status;
        }
    };
}

/// The `#[no_mangle]` shims of [`export_fmi2!`](crate::export_fmi2) and
/// [`export_fmi3!`](crate::export_fmi3), generated from a function list: each calls the
/// function of the same name in `$crate::$module`.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi_shims {
    ({ $model:ty, $module:ident, $version:literal } $($kind:ident fn $name:ident($($arg:ident: $t:ty),*) -> $ret:ty;)*) => {$(
        #[doc = concat!("FMI ", $version, " `", stringify!($name), "`.")]
        ///
        /// # Safety
        #[doc = concat!("The FMI ", $version, " calling contract for `", stringify!($name), "`.")]
        #[no_mangle]
        pub unsafe extern "C" fn $name($($arg: $t),*) -> $ret {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::__export_fmi_shims!(@call $kind $module $name $model; $($arg),*) }
        }
    )*};
    (@call plain $module:ident $name:ident $model:ty; $($arg:ident),*) => {
        $crate::$module::$name($($arg),*)
    };
    (@call generic $module:ident $name:ident $model:ty; $($arg:ident),*) => {
        $crate::$module::$name::<$model>($($arg),*)
    };
}

/// The names of a function list, as `EXPORTED`.
#[doc(hidden)]
#[macro_export]
macro_rules! __export_fmi_names {
    ({} $($kind:ident fn $name:ident($($arg:ident: $t:ty),*) -> $ret:ty;)*) => {
        /// Every function the module's export macro exports: the standard's complete list.
        pub const EXPORTED: &[&str] = &[$(stringify!($name)),*];
    };
}

__export_fmi2_functions!(__export_fmi_names {});

/// Emits the 44 `#[no_mangle] extern "C"` FMI 2.0 functions for a model type, each calling
/// the generic function of the same name in [`crate::exports`]. Invoke it exactly once, in
/// the crate that builds the FMU's cdylib (every cdylib linking that crate exports them).
///
/// ```ignore
/// fmi_export::export_fmi2!(flapping_wing_fmu::VehicleFmu); // in flapping-wing-cdylib/src/lib.rs
/// ```
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        $crate::__export_fmi2_functions!(__export_fmi_shims { $model, exports, "2.0" });
    };
}
