//! The FMI 3.0 functions of every interface: version, logging, instantiation, the
//! lifecycle, Configuration Mode, get/set of variables, dependencies, partial derivatives
//! and the clock functions (this FMU has no clocks).
#![allow(non_snake_case)]

use std::ffi::c_char;

use super::with_instance3;
use crate::exports::ffi::{c_str_arg, c_string, category_names, guarded, slice, slice_mut};
use crate::instance::{Call, CallResult, Failure, Instance, Logger, Standard};
use crate::model::{token, Model};
use crate::types::{Fmi2Status, Fmi2Type};
use crate::types3::*;
use crate::variables::BaseType;

// ---------------------------------------------------------------------------------------
// Logging

/// The host's `logMessage` callback with its environment pointer (either may be NULL; a
/// NULL callback logs nothing).
pub(crate) struct CLogger3 {
    pub(crate) callback: Fmi3LogMessageCallback,
    pub(crate) env: Fmi3InstanceEnvironment,
}

impl Logger for CLogger3 {
    fn log(&self, status: Fmi2Status, category: &str, message: &str) {
        let Some(f) = self.callback else { return };
        let (cat, msg) = (c_string(category), c_string(message));
        // SAFETY: the callback was given by the host at instantiation and must stay valid for
        // the instance's life (FMI 3.0, 2.3.1); both strings are NUL-terminated and outlive
        // the call; FMI 3.0 messages are plain text, not formats.
        unsafe { f(self.env, status.into(), cat.as_ptr(), msg.as_ptr()) }
    }
}

// ---------------------------------------------------------------------------------------
// Functions without an instance

/// # Safety
/// Always safe to call.
pub unsafe fn fmi3GetVersion() -> *const c_char {
    FMI3_VERSION.as_ptr().cast()
}

/// Creates an instance of `kind` after the checks every interface shares; NULL (with the
/// reason logged through `log_message`, which the standard asks for even when logging is
/// off) on a missing or blank name or a wrong instantiation token.
fn instantiate<M: Model>(
    instance_name: Fmi3String,
    token_arg: Fmi3String,
    kind: Fmi2Type,
    logging_on: Fmi3Boolean,
    env: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
    refusal: Option<String>,
) -> Fmi3Instance {
    let function = match kind {
        Fmi2Type::CoSimulation => "fmi3InstantiateCoSimulation",
        Fmi2Type::ModelExchange => "fmi3InstantiateModelExchange",
    };
    let made = guarded(|| {
        let log = CLogger3 {
            callback: log_message,
            env,
        };
        let refuse = |msg: String| {
            log.log(
                Fmi2Status::Error,
                "logStatusError",
                &format!("{function}: {msg}"),
            );
            None
        };
        if let Some(why) = refusal {
            return refuse(why);
        }
        let name = match c_str_arg(instance_name) {
            Some(n) if !n.trim().is_empty() => n,
            Some(_) => {
                return refuse(
                    "instanceName is blank; it must have a character that is not white space"
                        .into(),
                )
            }
            None => return refuse("instanceName is NULL".into()),
        };
        let ours = token::<M>();
        match c_str_arg(token_arg) {
            Some(t) if t == ours => {}
            Some(t) => return refuse(format!("instantiationToken {t} does not match this FMU's token {ours}: modelDescription.xml and binary are from different builds")),
            None => return refuse(format!("instantiationToken is NULL; expected {ours}")),
        }
        let inst = Instance::<M>::with_standard(
            &name,
            kind,
            Standard::Fmi3,
            Box::new(log),
            logging_on != FMI3_FALSE,
        );
        inst.log(
            Fmi2Status::Ok,
            &format!("{function}: instance `{name}` created, instantiation token {ours}"),
        );
        Some(Box::into_raw(Box::new(inst)) as Fmi3Instance)
    });
    made.ok().flatten().unwrap_or(std::ptr::null_mut())
}

/// Creates a model-exchange instance; NULL on a wrong token or name.
///
/// # Safety
/// String arguments NULL or NUL-terminated; `log_message` NULL or a valid callback.
pub unsafe fn fmi3InstantiateModelExchange<M: Model>(
    instance_name: Fmi3String,
    token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    env: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
) -> Fmi3Instance {
    instantiate::<M>(
        instance_name,
        token,
        Fmi2Type::ModelExchange,
        logging_on,
        env,
        log_message,
        None,
    )
}

/// Creates a co-simulation instance; NULL on a wrong token or name, with event mode asked
/// for (hasEventMode is false) or with intermediate variables required (none has
/// intermediateUpdate).
///
/// # Safety
/// String arguments NULL or NUL-terminated; `log_message` NULL or a valid callback.
#[allow(clippy::too_many_arguments)] // the standard's signature
pub unsafe fn fmi3InstantiateCoSimulation<M: Model>(
    instance_name: Fmi3String,
    token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    logging_on: Fmi3Boolean,
    event_mode_used: Fmi3Boolean,
    _early_return_allowed: Fmi3Boolean,
    _required: *const Fmi3ValueReference,
    n_required: usize,
    env: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
    _intermediate_update: Fmi3IntermediateUpdateCallback,
) -> Fmi3Instance {
    let refusal = if event_mode_used != FMI3_FALSE {
        Some("eventModeUsed is true, but this FMU has no event mode in co-simulation (hasEventMode=\"false\")".to_owned())
    } else if n_required != 0 {
        Some(format!("{n_required} required intermediate variables given; no variable of this FMU has intermediateUpdate=\"true\""))
    } else {
        None
    };
    instantiate::<M>(
        instance_name,
        token,
        Fmi2Type::CoSimulation,
        logging_on,
        env,
        log_message,
        refusal,
    )
}

/// Scheduled execution is not offered: always NULL, with the reason logged.
///
/// # Safety
/// `log_message` NULL or a valid callback.
#[allow(clippy::too_many_arguments)] // the standard's signature
pub unsafe fn fmi3InstantiateScheduledExecution<M: Model>(
    _instance_name: Fmi3String,
    _token: Fmi3String,
    _resource_path: Fmi3String,
    _visible: Fmi3Boolean,
    _logging_on: Fmi3Boolean,
    env: Fmi3InstanceEnvironment,
    log_message: Fmi3LogMessageCallback,
    _clock_update: Fmi3ClockUpdateCallback,
    _lock: Fmi3PreemptionCallback,
    _unlock: Fmi3PreemptionCallback,
) -> Fmi3Instance {
    let _ = guarded(|| {
        CLogger3 {
            callback: log_message,
            env,
        }
        .log(
            Fmi2Status::Error,
            "logStatusError",
            &format!(
                "fmi3InstantiateScheduledExecution: {} offers model exchange and co-simulation only (modelDescription.xml has no <ScheduledExecution>)",
                M::MODEL_IDENTIFIER
            ),
        );
    });
    std::ptr::null_mut()
}

/// Frees an instance; safe in every state and for NULL.
///
/// # Safety
/// `c` must be NULL or an instance from an fmi3Instantiate function not yet freed.
pub unsafe fn fmi3FreeInstance<M: Model>(c: Fmi3Instance) {
    // SAFETY: the same instances as FMI 2.0's (a boxed `Instance<M>`).
    unsafe { crate::exports::fmi2FreeInstance::<M>(c) }
}

// ---------------------------------------------------------------------------------------
// The lifecycle

/// # Safety
/// `c` must be NULL or a live instance; `categories` must hold `n` strings.
pub unsafe fn fmi3SetDebugLogging<M: Model>(
    c: Fmi3Instance,
    logging_on: Fmi3Boolean,
    n: usize,
    categories: *const Fmi3String,
) -> Fmi3Status {
    with_instance3::<M>(c, "fmi3SetDebugLogging", Call::SetDebugLogging, |inst| {
        let names = category_names(categories, n)?;
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        inst.set_debug_logging(logging_on != FMI3_FALSE, &refs)
    })
}

/// fmi3EnterInitializationMode: the experiment (FMI 2.0's fmi2SetupExperiment) and the
/// move to Initialization Mode in one call.
///
/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi3EnterInitializationMode<M: Model>(
    c: Fmi3Instance,
    tolerance_defined: Fmi3Boolean,
    tolerance: f64,
    start_time: f64,
    stop_time_defined: Fmi3Boolean,
    stop_time: f64,
) -> Fmi3Status {
    with_instance3::<M>(
        c,
        "fmi3EnterInitializationMode",
        Call::EnterInitializationMode,
        |inst| {
            inst.setup_experiment(
                (tolerance_defined != FMI3_FALSE).then_some(tolerance),
                start_time,
                (stop_time_defined != FMI3_FALSE).then_some(stop_time),
            )?;
            inst.enter_initialization_mode()
        },
    )
}

/// The functions that only move the instance along its state machine: the instance's
/// method of the same name, after the state check.
macro_rules! transitions {
    ($($name:ident $call:ident => $method:ident;)*) => {$(
        /// # Safety
        /// `c` must be NULL or a live instance.
        pub unsafe fn $name<M: Model>(c: Fmi3Instance) -> Fmi3Status {
            with_instance3::<M>(c, stringify!($name), Call::$call, Instance::<M>::$method)
        }
    )*};
}

transitions! {
    fmi3ExitInitializationMode ExitInitializationMode => exit_initialization_mode;
    fmi3EnterEventMode EnterEventMode => enter_event_mode;
    fmi3Terminate Terminate => terminate;
    fmi3Reset Reset => reset;
    fmi3EnterConfigurationMode EnterConfigurationMode => enter_configuration_mode;
    fmi3ExitConfigurationMode ExitConfigurationMode => exit_configuration_mode;
}

// ---------------------------------------------------------------------------------------
// Get and set

/// The get and set functions of the FMI 3.0 types this FMU has variables of, one per type
/// and direction: `nValues` checked against what the references hold (`count`: a scalar one
/// value, an array its current length; UInt64 checks its own), an array refused where it
/// cannot be set (`first`), then the host's arrays passed to the instance's method as they
/// are (no buffer, no allocation).
macro_rules! get_set {
    ($($name:ident($values:ident: $ty:ty) $call:ident $(first $first:ident)? $(count $base:ident)? => $method:ident;)*) => {$(
        /// # Safety
        /// `c` must be NULL or a live instance; `vr` must hold `nvr` and `values` `n_values`
        /// elements.
        pub unsafe fn $name<M: Model>(
            c: Fmi3Instance,
            vr: *const u32,
            nvr: usize,
            values: $ty,
            n_values: usize,
        ) -> Fmi3Status {
            with_instance3::<M>(c, stringify!($name), Call::$call, |inst| {
                let vrs = slice(vr, nvr, "valueReferences[]")?;
                $(inst.$first(vrs)?;)?
                $(inst.check_value_count(BaseType::$base, vrs, n_values)?;)?
                inst.$method(vrs, $values(values, n_values, "values[]")?)
            })
        }
    )*};
}

get_set! {
    fmi3GetFloat64(slice_mut: *mut f64) GetReal count Real => get_float64;
    fmi3GetInt32(slice_mut: *mut i32) GetInteger count Integer => get_integer;
    fmi3GetBoolean(slice_mut: *mut Fmi3Boolean) GetBoolean count Boolean => get_boolean;
    fmi3GetUInt64(slice_mut: *mut u64) GetInteger => get_uint64;
    fmi3SetFloat64(slice: *const f64) SetReal first refuse_arrays count Real => set_real;
    fmi3SetInt32(slice: *const i32) SetInteger count Integer => set_integer;
    fmi3SetBoolean(slice: *const Fmi3Boolean) SetBoolean count Boolean => set_boolean;
    fmi3SetUInt64(slice: *const u64) SetInteger => set_uint64;
}

/// The get and set functions of the types this FMU has no variable of: every value
/// reference is refused (none is refused when there are none).
macro_rules! no_variables_of {
    ($($name:ident, $call:expr, $ty:ty, $type_name:literal;)*) => {$(
        /// # Safety
        /// `c` must be NULL or a live instance; `vr` must hold `nvr` elements.
        pub unsafe fn $name<M: Model>(
            c: Fmi3Instance,
            vr: *const u32,
            nvr: usize,
            _values: $ty,
            _n_values: usize,
        ) -> Fmi3Status {
            with_instance3::<M>(c, stringify!($name), $call, |inst| {
                inst.no_variables_of(slice(vr, nvr, "valueReferences[]")?, $type_name)
            })
        }
    )*};
}

no_variables_of! {
    fmi3GetFloat32, Call::GetReal, *mut f32, "Float32";
    fmi3GetInt8, Call::GetInteger, *mut i8, "Int8";
    fmi3GetUInt8, Call::GetInteger, *mut u8, "UInt8";
    fmi3GetInt16, Call::GetInteger, *mut i16, "Int16";
    fmi3GetUInt16, Call::GetInteger, *mut u16, "UInt16";
    fmi3GetUInt32, Call::GetInteger, *mut u32, "UInt32";
    fmi3GetInt64, Call::GetInteger, *mut i64, "Int64";
    fmi3GetString, Call::GetString, *mut Fmi3String, "String";
    fmi3SetFloat32, Call::SetReal, *const f32, "Float32";
    fmi3SetInt8, Call::SetInteger, *const i8, "Int8";
    fmi3SetUInt8, Call::SetInteger, *const u8, "UInt8";
    fmi3SetInt16, Call::SetInteger, *const i16, "Int16";
    fmi3SetUInt16, Call::SetInteger, *const u16, "UInt16";
    fmi3SetUInt32, Call::SetInteger, *const u32, "UInt32";
    fmi3SetInt64, Call::SetInteger, *const i64, "Int64";
    fmi3SetString, Call::SetString, *const Fmi3String, "String";
}

/// # Safety
/// `c` must be NULL or a live instance; `vr` must hold `nvr` elements.
pub unsafe fn fmi3GetBinary<M: Model>(
    c: Fmi3Instance,
    vr: *const u32,
    nvr: usize,
    _sizes: *mut usize,
    _values: *mut Fmi3Binary,
    _n_values: usize,
) -> Fmi3Status {
    with_instance3::<M>(c, "fmi3GetBinary", Call::GetString, |inst| {
        inst.no_variables_of(slice(vr, nvr, "valueReferences[]")?, "Binary")
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `vr` must hold `nvr` elements.
pub unsafe fn fmi3SetBinary<M: Model>(
    c: Fmi3Instance,
    vr: *const u32,
    nvr: usize,
    _sizes: *const usize,
    _values: *const Fmi3Binary,
    _n_values: usize,
) -> Fmi3Status {
    with_instance3::<M>(c, "fmi3SetBinary", Call::SetString, |inst| {
        inst.no_variables_of(slice(vr, nvr, "valueReferences[]")?, "Binary")
    })
}

/// The clock functions: this FMU has no clocks.
macro_rules! no_clocks {
    ($($name:ident($($arg:ident: $ty:ty),*);)*) => {$(
        /// # Safety
        /// `c` must be NULL or a live instance; `vr` must hold `nvr` elements.
        pub unsafe fn $name<M: Model>(c: Fmi3Instance, vr: *const u32, nvr: usize, $($arg: $ty),*) -> Fmi3Status {
            $(let _ = $arg;)*
            with_instance3::<M>(c, stringify!($name), Call::NotProvided, |inst| {
                inst.no_variables_of(slice(vr, nvr, "valueReferences[]")?, "Clock")
            })
        }
    )*};
}

no_clocks! {
    fmi3GetClock(_values: *mut Fmi3Clock);
    fmi3SetClock(_values: *const Fmi3Clock);
    fmi3GetIntervalDecimal(_intervals: *mut f64, _qualifiers: *mut Fmi3IntervalQualifier);
    fmi3GetIntervalFraction(_counters: *mut u64, _resolutions: *mut u64, _qualifiers: *mut Fmi3IntervalQualifier);
    fmi3GetShiftDecimal(_shifts: *mut f64);
    fmi3GetShiftFraction(_counters: *mut u64, _resolutions: *mut u64);
    fmi3SetIntervalDecimal(_intervals: *const f64);
    fmi3SetIntervalFraction(_counters: *const u64, _resolutions: *const u64);
    fmi3SetShiftDecimal(_shifts: *const f64);
    fmi3SetShiftFraction(_counters: *const u64, _resolutions: *const u64);
}

// ---------------------------------------------------------------------------------------
// What the FMU does not provide

fn not_provided(what: &str) -> CallResult {
    Err(Failure::error(format!("{what} not provided")))
}

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi3GetNumberOfVariableDependencies<M: Model>(
    c: Fmi3Instance,
    _vr: u32,
    _n: *mut usize,
) -> Fmi3Status {
    with_instance3::<M>(
        c,
        "fmi3GetNumberOfVariableDependencies",
        Call::NotProvided,
        |_| {
            not_provided("per-element dependencies are (providesPerElementDependencies=\"false\"; ModelStructure in modelDescription.xml has them)")
        },
    )
}

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi3GetVariableDependencies<M: Model>(
    c: Fmi3Instance,
    _dependent: u32,
    _element_of_dependent: *mut usize,
    _independents: *mut u32,
    _element_of_independents: *mut usize,
    _kinds: *mut Fmi3DependencyKind,
    _n: usize,
) -> Fmi3Status {
    with_instance3::<M>(c, "fmi3GetVariableDependencies", Call::NotProvided, |_| {
        not_provided("per-element dependencies are (providesPerElementDependencies=\"false\"; ModelStructure in modelDescription.xml has them)")
    })
}

/// fmi3GetDirectionalDerivative and fmi3GetAdjointDerivative: not provided (the
/// capability flags say so).
macro_rules! no_derivatives {
    ($($name:ident $what:literal;)*) => {$(
        /// # Safety
        /// `c` must be NULL or a live instance.
        #[allow(clippy::too_many_arguments)] // the standard's signature
        pub unsafe fn $name<M: Model>(
            c: Fmi3Instance,
            _unknowns: *const u32,
            _n_unknowns: usize,
            _knowns: *const u32,
            _n_knowns: usize,
            _seed: *const f64,
            _n_seed: usize,
            _sensitivity: *mut f64,
            _n_sensitivity: usize,
        ) -> Fmi3Status {
            with_instance3::<M>(c, stringify!($name), Call::GetDirectionalDerivative, |_| {
                not_provided($what)
            })
        }
    )*};
}

no_derivatives! {
    fmi3GetDirectionalDerivative "directional derivatives are (providesDirectionalDerivatives=\"false\")";
    fmi3GetAdjointDerivative "adjoint derivatives are (providesAdjointDerivatives=\"false\")";
}
