//! The functions of both interfaces: instantiation, the lifecycle, get/set of variables
//! and directional derivatives.
#![allow(non_snake_case)]

use std::ffi::c_int;

use super::ffi::*;
use crate::instance::{Call, Failure, Instance, Logger};
use crate::model::{guid, Model};
use crate::types::*;

// ---------------------------------------------------------------------------------------
// Functions without an instance

/// # Safety
/// Always safe to call.
pub unsafe fn fmi2GetTypesPlatform() -> *const Fmi2Char {
    FMI2_TYPES_PLATFORM.as_ptr().cast()
}

/// # Safety
/// Always safe to call.
pub unsafe fn fmi2GetVersion() -> *const Fmi2Char {
    FMI2_VERSION.as_ptr().cast()
}

/// Creates an instance for model exchange or co-simulation; NULL on a NULL logger or a
/// wrong GUID.
///
/// # Safety
/// `functions` must be NULL or point to valid callbacks; string arguments NULL or
/// NUL-terminated.
pub unsafe fn fmi2Instantiate<M: Model>(
    instance_name: Fmi2String,
    fmu_type: c_int,
    fmu_guid: Fmi2String,
    _fmu_resource_location: Fmi2String,
    functions: *const Fmi2CallbackFunctions,
    _visible: Fmi2Boolean,
    logging_on: Fmi2Boolean,
) -> Fmi2Component {
    let made = guarded(|| {
        if functions.is_null() {
            return None;
        }
        // SAFETY: non-NULL, points to the host's callback struct (standard).
        let functions = unsafe { &*functions };
        let logger = functions.logger?;
        let name = c_str_arg(instance_name);
        let log = CLogger {
            logger,
            env: functions.component_environment,
            name: c_string(name.as_deref().unwrap_or("")),
        };
        let refuse = |msg: String| {
            log.log(
                Fmi2Status::Error,
                "logStatusError",
                &format!("fmi2Instantiate: {msg}"),
            );
            None
        };
        let Some(name) = name else {
            return refuse("instanceName is NULL".into());
        };
        let ours = guid::<M>();
        match c_str_arg(fmu_guid) {
            Some(g) if g == ours => {}
            Some(g) => return refuse(format!("GUID {g} does not match this FMU's GUID {ours}: modelDescription.xml and binary are from different builds")),
            None => return refuse(format!("fmuGUID is NULL; expected {ours}")),
        }
        let kind = match fmu_type {
            0 => Fmi2Type::ModelExchange,
            1 => Fmi2Type::CoSimulation,
            t => {
                return refuse(format!(
                    "fmuType {t} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"
                ))
            }
        };
        let inst = Instance::<M>::with_type(&name, kind, Box::new(log), logging_on != FMI2_FALSE);
        inst.log(
            Fmi2Status::Ok,
            &format!("fmi2Instantiate: {kind:?} instance `{name}` created, GUID {ours}"),
        );
        Some(Box::into_raw(Box::new(inst)) as Fmi2Component)
    });
    made.ok().flatten().unwrap_or(std::ptr::null_mut())
}

/// Frees an instance; safe in every state and for NULL.
///
/// # Safety
/// `c` must be NULL or an instance from fmi2Instantiate not yet freed.
pub unsafe fn fmi2FreeInstance<M: Model>(c: Fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = guarded(|| {
        // SAFETY: `c` came from Box::into_raw in fmi2Instantiate and is freed only here.
        drop(unsafe { Box::from_raw(c as *mut Instance<M>) });
    });
}

// ---------------------------------------------------------------------------------------
// Common functions

/// # Safety
/// `c` must be NULL or a live instance; `categories` must hold `n` strings.
pub unsafe fn fmi2SetDebugLogging<M: Model>(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetDebugLogging", Call::SetDebugLogging, |inst| {
        let names = category_names(categories, n)?;
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        inst.set_debug_logging(logging_on != FMI2_FALSE, &refs)
    })
}

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi2SetupExperiment<M: Model>(
    c: Fmi2Component,
    tolerance_defined: Fmi2Boolean,
    tolerance: Fmi2Real,
    start_time: Fmi2Real,
    stop_time_defined: Fmi2Boolean,
    stop_time: Fmi2Real,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetupExperiment", Call::SetupExperiment, |inst| {
        inst.setup_experiment(
            (tolerance_defined != FMI2_FALSE).then_some(tolerance),
            start_time,
            (stop_time_defined != FMI2_FALSE).then_some(stop_time),
        )
    })
}

/// The functions that only move the instance along its state machine: the instance's
/// method of the same name, after the state check.
macro_rules! transitions {
    ($($name:ident $call:ident => $method:ident;)*) => {$(
        /// # Safety
        /// `c` must be NULL or a live instance.
        pub unsafe fn $name<M: Model>(c: Fmi2Component) -> Fmi2Status {
            with_instance::<M>(c, stringify!($name), Call::$call, Instance::<M>::$method)
        }
    )*};
}

transitions! {
    fmi2EnterInitializationMode EnterInitializationMode => enter_initialization_mode;
    fmi2ExitInitializationMode ExitInitializationMode => exit_initialization_mode;
    fmi2Terminate Terminate => terminate;
    fmi2Reset Reset => reset;
}

/// The get and set functions of the FMI 2.0 types, one per type and direction: the host's
/// arrays as slices, passed to the instance's method as they are (no buffer, no allocation).
macro_rules! get_set {
    ($($name:ident($value:ident: $ty:ty) $call:ident => $method:ident;)*) => {$(
        /// # Safety
        /// `c` must be NULL or a live instance; `vr` and `value` must hold `nvr` elements.
        pub unsafe fn $name<M: Model>(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            value: $ty,
        ) -> Fmi2Status {
            with_instance::<M>(c, stringify!($name), Call::$call, |inst| {
                inst.$method(slice(vr, nvr, "vr[]")?, $value(value, nvr, "value[]")?)
            })
        }
    )*};
}

get_set! {
    fmi2GetReal(slice_mut: *mut Fmi2Real) GetReal => get_real;
    fmi2GetInteger(slice_mut: *mut Fmi2Integer) GetInteger => get_integer;
    fmi2GetBoolean(slice_mut: *mut Fmi2Boolean) GetBoolean => get_boolean;
    fmi2SetReal(slice: *const Fmi2Real) SetReal => set_real;
    fmi2SetInteger(slice: *const Fmi2Integer) SetInteger => set_integer;
    fmi2SetBoolean(slice: *const Fmi2Boolean) SetBoolean => set_boolean;
}

/// The functions of the String type: this FMU has no String variables.
macro_rules! no_strings {
    ($($name:ident($ty:ty) $call:ident;)*) => {$(
        /// # Safety
        /// `c` must be NULL or a live instance; `vr` must hold `nvr` elements.
        pub unsafe fn $name<M: Model>(
            c: Fmi2Component,
            vr: *const Fmi2ValueReference,
            nvr: usize,
            _value: $ty,
        ) -> Fmi2Status {
            with_instance::<M>(c, stringify!($name), Call::$call, |inst| {
                inst.no_strings(slice(vr, nvr, "vr[]")?)
            })
        }
    )*};
}

no_strings! {
    fmi2GetString(*mut Fmi2String) GetString;
    fmi2SetString(*const Fmi2String) SetString;
}

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi2GetDirectionalDerivative<M: Model>(
    c: Fmi2Component,
    _unknown: *const Fmi2ValueReference,
    _n_unknown: usize,
    _known: *const Fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const Fmi2Real,
    _dv_unknown: *mut Fmi2Real,
) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2GetDirectionalDerivative",
        Call::GetDirectionalDerivative,
        |_| {
            Err(Failure::error("directional derivatives are not provided (providesDirectionalDerivative=\"false\")"))
        },
    )
}
