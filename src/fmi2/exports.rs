//! The exported FMI 2.0 C functions. Each one null-checks its pointers, runs inside
//! `catch_unwind`, checks the state machine, maps the instance's `Result` to an
//! `fmi2Status` and logs through the host's logger callback (never stderr). A caught panic
//! becomes fmi2Fatal with the panic message logged.
#![allow(non_snake_case)]

use std::cell::Cell;
use std::ffi::{c_int, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::Once;

use super::instance::{Call, CallResult, Core, Failure, Instance, Logger};
use super::serialize;
use super::types::*;
use super::variables;

// ---------------------------------------------------------------------------------------
// Logging and panics

/// The host's logger callback with its environment pointer.
struct CLogger {
    logger: unsafe extern "C" fn(
        Fmi2ComponentEnvironment,
        Fmi2String,
        Fmi2Status,
        Fmi2String,
        Fmi2String,
        ...
    ),
    env: Fmi2ComponentEnvironment,
    name: CString,
}

fn c_string(s: &str) -> CString {
    CString::new(s.replace('\0', "\\0")).unwrap_or_default()
}

impl Logger for CLogger {
    fn log(&self, status: Fmi2Status, category: &str, message: &str) {
        let (cat, msg) = (c_string(category), c_string(message));
        // SAFETY: the logger was given non-NULL by the host at fmi2Instantiate and must stay
        // valid for the instance's life (FMI 2.0, 2.1.5); every string is NUL-terminated and
        // outlives the call; the message goes through "%s", so no `%` in it is interpreted.
        unsafe {
            (self.logger)(
                self.env,
                self.name.as_ptr(),
                status,
                cat.as_ptr(),
                c"%s".as_ptr(),
                msg.as_ptr(),
            )
        }
    }
}

thread_local! {
    /// Depth of FMI calls on this thread: panics inside them are reported through the
    /// host's logger only.
    static IN_FMI_CALL: Cell<u32> = const { Cell::new(0) };
}

/// Installs, once, a panic hook that stays silent for panics inside FMI calls (they are
/// logged through the host's logger) and defers to the previous hook otherwise.
fn install_panic_hook() {
    static HOOK: Once = Once::new();
    HOOK.call_once(|| {
        let previous = std::panic::take_hook();
        std::panic::set_hook(Box::new(move |info| {
            if IN_FMI_CALL.with(Cell::get) == 0 {
                previous(info);
            }
        }));
    });
}

fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic payload".into())
}

/// Runs `f` with panics caught and reported as a message.
fn guarded<T>(f: impl FnOnce() -> T) -> Result<T, String> {
    install_panic_hook();
    IN_FMI_CALL.with(|d| d.set(d.get() + 1));
    let r = catch_unwind(AssertUnwindSafe(f)).map_err(|p| panic_message(&*p));
    IN_FMI_CALL.with(|d| d.set(d.get() - 1));
    r
}

/// The instance behind a component pointer, checked for state, then `f`; logs failures.
fn with_instance(
    c: Fmi2Component,
    name: &str,
    call: Call,
    f: impl FnOnce(&mut Instance) -> CallResult,
) -> Fmi2Status {
    if c.is_null() {
        return Fmi2Status::Error;
    }
    let ptr = c as *mut Instance;
    let result = guarded(|| {
        // SAFETY: a non-NULL component is a pointer returned by fmi2Instantiate
        // (Box::into_raw) and not yet freed; the standard forbids concurrent calls on one
        // instance, so this is the only reference for the duration of the call.
        let inst = unsafe { &mut *ptr };
        let r = inst.check(call).and_then(|()| f(inst));
        (r, inst.phase())
    });
    // SAFETY: as above; the closure's borrow has ended.
    let inst = unsafe { &mut *ptr };
    match result {
        Ok((Ok(()), _)) => Fmi2Status::Ok,
        Ok((Err(Failure { status, message }), _)) => {
            inst.log(
                status,
                &format!("{name}: {message} (instance `{}`)", inst.name()),
            );
            status
        }
        Err(panic) => {
            inst.set_fatal();
            inst.log(
                Fmi2Status::Fatal,
                &format!(
                    "{name}: internal error (panic): {panic}; the instance is unusable, free it"
                ),
            );
            Fmi2Status::Fatal
        }
    }
}

/// A slice from a C array; NULL is allowed only for length 0.
fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> CallResult<&'a [T]> {
    if n == 0 {
        return Ok(&[]);
    }
    if ptr.is_null() {
        return Err(Failure::error(format!(
            "{what} is NULL but its length is {n}"
        )));
    }
    // SAFETY: the standard requires `ptr` to point to `n` valid elements for the call.
    Ok(unsafe { std::slice::from_raw_parts(ptr, n) })
}

/// A mutable slice from a C array; NULL is allowed only for length 0.
fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> CallResult<&'a mut [T]> {
    if n == 0 {
        return Ok(&mut []);
    }
    if ptr.is_null() {
        return Err(Failure::error(format!(
            "{what} is NULL but its length is {n}"
        )));
    }
    // SAFETY: the standard requires `ptr` to point to `n` writable elements for the call.
    Ok(unsafe { std::slice::from_raw_parts_mut(ptr, n) })
}

fn out_ptr<'a, T>(ptr: *mut T, what: &str) -> CallResult<&'a mut T> {
    if ptr.is_null() {
        return Err(Failure::error(format!("{what} is NULL")));
    }
    // SAFETY: non-NULL out-pointers point to writable storage of the right type (standard).
    Ok(unsafe { &mut *ptr })
}

fn status_kind(kind: c_int) -> CallResult<Fmi2StatusKind> {
    match kind {
        0 => Ok(Fmi2StatusKind::DoStepStatus),
        1 => Ok(Fmi2StatusKind::PendingStatus),
        2 => Ok(Fmi2StatusKind::LastSuccessfulTime),
        3 => Ok(Fmi2StatusKind::Terminated),
        k => Err(Failure::error(format!(
            "status kind {k} is not an fmi2StatusKind (0..=3)"
        ))),
    }
}

// ---------------------------------------------------------------------------------------
// Saved FMU states

/// What an `fmi2FMUstate` points to.
struct SavedState {
    magic: u64,
    core: Core,
}

const SAVED_MAGIC: u64 = 0x464c_4150_5354_4154;

fn saved<'a>(state: Fmi2FmuState) -> CallResult<&'a SavedState> {
    if state.is_null() {
        return Err(Failure::error("FMUstate is NULL"));
    }
    // SAFETY: a non-NULL FMUstate was created by fmi2GetFMUstate or fmi2DeSerializeFMUstate
    // (Box::into_raw of a SavedState) and not yet freed (standard).
    let s = unsafe { &*(state as *const SavedState) };
    if s.magic != SAVED_MAGIC {
        return Err(Failure::error("FMUstate was not made by this FMU"));
    }
    Ok(s)
}

fn new_state(core: Core) -> Fmi2FmuState {
    Box::into_raw(Box::new(SavedState {
        magic: SAVED_MAGIC,
        core,
    })) as Fmi2FmuState
}

// ---------------------------------------------------------------------------------------
// Functions without an instance

/// # Safety
/// Always safe to call.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const Fmi2Char {
    FMI2_TYPES_PLATFORM.as_ptr().cast()
}

/// # Safety
/// Always safe to call.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetVersion() -> *const Fmi2Char {
    FMI2_VERSION.as_ptr().cast()
}

fn c_str_arg(p: Fmi2String) -> Option<String> {
    if p.is_null() {
        return None;
    }
    // SAFETY: non-NULL fmi2String arguments are NUL-terminated (standard).
    Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

/// Creates an instance; NULL on a NULL logger, a wrong GUID or a model-exchange request.
///
/// # Safety
/// `functions` must be NULL or point to valid callbacks; string arguments NULL or
/// NUL-terminated.
#[no_mangle]
pub unsafe extern "C" fn fmi2Instantiate(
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
        let ours = variables::guid();
        match c_str_arg(fmu_guid) {
            Some(g) if g == ours => {}
            Some(g) => return refuse(format!("GUID {g} does not match this FMU's GUID {ours}: modelDescription.xml and binary are from different builds")),
            None => return refuse(format!("fmuGUID is NULL; expected {ours}")),
        }
        match fmu_type {
            1 => {}
            0 => return refuse("model exchange is not supported by this FMU (co-simulation only); instantiate it with fmi2CoSimulation".into()),
            t => return refuse(format!("fmuType {t} is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)")),
        }
        let inst = Instance::new(&name, Box::new(log), logging_on != FMI2_FALSE);
        inst.log(
            Fmi2Status::Ok,
            &format!("fmi2Instantiate: instance `{name}` created, GUID {ours}"),
        );
        Some(Box::into_raw(Box::new(inst)) as Fmi2Component)
    });
    made.ok().flatten().unwrap_or(std::ptr::null_mut())
}

/// Frees an instance; safe in every state and for NULL.
///
/// # Safety
/// `c` must be NULL or an instance from fmi2Instantiate not yet freed.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeInstance(c: Fmi2Component) {
    if c.is_null() {
        return;
    }
    let _ = guarded(|| {
        // SAFETY: `c` came from Box::into_raw in fmi2Instantiate and is freed only here.
        drop(unsafe { Box::from_raw(c as *mut Instance) });
    });
}

// ---------------------------------------------------------------------------------------
// Common functions

/// # Safety
/// `c` must be NULL or a live instance; `categories` must hold `n` strings.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetDebugLogging(
    c: Fmi2Component,
    logging_on: Fmi2Boolean,
    n: usize,
    categories: *const Fmi2String,
) -> Fmi2Status {
    with_instance(c, "fmi2SetDebugLogging", Call::SetDebugLogging, |inst| {
        let ptrs = slice(categories, n, "categories[]")?;
        let names: Vec<String> = ptrs
            .iter()
            .map(|&p| c_str_arg(p).ok_or_else(|| Failure::error("a category is NULL")))
            .collect::<CallResult<_>>()?;
        let refs: Vec<&str> = names.iter().map(String::as_str).collect();
        inst.set_debug_logging(logging_on != FMI2_FALSE, &refs)
    })
}

/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetupExperiment(
    c: Fmi2Component,
    tolerance_defined: Fmi2Boolean,
    tolerance: Fmi2Real,
    start_time: Fmi2Real,
    stop_time_defined: Fmi2Boolean,
    stop_time: Fmi2Real,
) -> Fmi2Status {
    with_instance(c, "fmi2SetupExperiment", Call::SetupExperiment, |inst| {
        inst.setup_experiment(
            (tolerance_defined != FMI2_FALSE).then_some(tolerance),
            start_time,
            (stop_time_defined != FMI2_FALSE).then_some(stop_time),
        )
    })
}

/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2EnterInitializationMode(c: Fmi2Component) -> Fmi2Status {
    with_instance(
        c,
        "fmi2EnterInitializationMode",
        Call::EnterInitializationMode,
        Instance::enter_initialization_mode,
    )
}

/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2ExitInitializationMode(c: Fmi2Component) -> Fmi2Status {
    with_instance(
        c,
        "fmi2ExitInitializationMode",
        Call::ExitInitializationMode,
        Instance::exit_initialization_mode,
    )
}

/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Terminate(c: Fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2Terminate", Call::Terminate, Instance::terminate)
}

/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2Reset(c: Fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2Reset", Call::Reset, Instance::reset)
}

/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetReal(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    with_instance(c, "fmi2GetReal", Call::GetReal, |inst| {
        inst.get_real(slice(vr, nvr, "vr[]")?, slice_mut(value, nvr, "value[]")?)
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetInteger(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Integer,
) -> Fmi2Status {
    with_instance(c, "fmi2GetInteger", Call::GetInteger, |inst| {
        inst.get_integer(slice(vr, nvr, "vr[]")?, slice_mut(value, nvr, "value[]")?)
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBoolean(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    with_instance(c, "fmi2GetBoolean", Call::GetBoolean, |inst| {
        let out = slice_mut(value, nvr, "value[]")?;
        let mut b = vec![false; nvr];
        inst.get_boolean(slice(vr, nvr, "vr[]")?, &mut b)?;
        for (o, x) in out.iter_mut().zip(b) {
            *o = if x { FMI2_TRUE } else { FMI2_FALSE };
        }
        Ok(())
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    with_instance(c, "fmi2GetString", Call::GetString, |inst| {
        inst.no_strings(slice(vr, nvr, "vr[]")?)
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetReal(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Real,
) -> Fmi2Status {
    with_instance(c, "fmi2SetReal", Call::SetReal, |inst| {
        inst.set_real(slice(vr, nvr, "vr[]")?, slice(value, nvr, "value[]")?)
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetInteger(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Integer,
) -> Fmi2Status {
    with_instance(c, "fmi2SetInteger", Call::SetInteger, |inst| {
        inst.set_integer(slice(vr, nvr, "vr[]")?, slice(value, nvr, "value[]")?)
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetBoolean(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    with_instance(c, "fmi2SetBoolean", Call::SetBoolean, |inst| {
        let b: Vec<bool> = slice(value, nvr, "value[]")?
            .iter()
            .map(|&x| x != FMI2_FALSE)
            .collect();
        inst.set_boolean(slice(vr, nvr, "vr[]")?, &b)
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetString(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    _value: *const Fmi2String,
) -> Fmi2Status {
    with_instance(c, "fmi2SetString", Call::SetString, |inst| {
        inst.no_strings(slice(vr, nvr, "vr[]")?)
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `state` must be writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetFMUstate(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    with_instance(c, "fmi2GetFMUstate", Call::GetFmuState, |inst| {
        let out = out_ptr(state, "FMUstate")?;
        if out.is_null() {
            *out = new_state(inst.core().clone());
        } else {
            // The host passes an earlier state to be overwritten (FMI 2.0, 2.1.8).
            saved(*out)?;
            // SAFETY: checked above that it is one of ours, and the host gives it to us.
            unsafe { (*(*out as *mut SavedState)).core = inst.core().clone() };
        }
        Ok(())
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `state` from fmi2GetFMUstate or
/// fmi2DeSerializeFMUstate.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetFMUstate(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    with_instance(c, "fmi2SetFMUstate", Call::SetFmuState, |inst| {
        let s = saved(state)?;
        inst.restore(&s.core)
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `state` must point to NULL or a saved state.
#[no_mangle]
pub unsafe extern "C" fn fmi2FreeFMUstate(
    c: Fmi2Component,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    with_instance(c, "fmi2FreeFMUstate", Call::FreeFmuState, |_| {
        let p = out_ptr(state, "FMUstate")?;
        if p.is_null() {
            return Ok(());
        }
        saved(*p)?;
        // SAFETY: checked to be one of ours (Box::into_raw in new_state); freed once, then NULLed.
        drop(unsafe { Box::from_raw(*p as *mut SavedState) });
        *p = std::ptr::null_mut();
        Ok(())
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `size` must be writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    with_instance(
        c,
        "fmi2SerializedFMUstateSize",
        Call::SerializedFmuStateSize,
        |_| {
            *out_ptr(size, "size")? = serialize::encode(&saved(state)?.core).len();
            Ok(())
        },
    )
}

/// # Safety
/// `c` must be NULL or a live instance; `bytes` must hold `size` bytes.
#[no_mangle]
pub unsafe extern "C" fn fmi2SerializeFMUstate(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    with_instance(c, "fmi2SerializeFMUstate", Call::SerializeFmuState, |_| {
        let blob = serialize::encode(&saved(state)?.core);
        if size != blob.len() {
            return Err(Failure::error(format!(
                "size is {size}; fmi2SerializedFMUstateSize gave {}",
                blob.len()
            )));
        }
        let out = slice_mut(bytes.cast::<u8>(), size, "serializedState[]")?;
        out.copy_from_slice(&blob);
        Ok(())
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `bytes` must hold `size` bytes; `state` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    with_instance(
        c,
        "fmi2DeSerializeFMUstate",
        Call::DeSerializeFmuState,
        |_| {
            let out = out_ptr(state, "FMUstate")?;
            let core = serialize::decode(slice(bytes.cast::<u8>(), size, "serializedState[]")?)
                .map_err(Failure::error)?;
            if out.is_null() {
                *out = new_state(core);
            } else {
                saved(*out)?;
                // SAFETY: checked to be one of ours; the host hands it over to be overwritten.
                unsafe { (*(*out as *mut SavedState)).core = core };
            }
            Ok(())
        },
    )
}

/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
    c: Fmi2Component,
    _unknown: *const Fmi2ValueReference,
    _n_unknown: usize,
    _known: *const Fmi2ValueReference,
    _n_known: usize,
    _dv_known: *const Fmi2Real,
    _dv_unknown: *mut Fmi2Real,
) -> Fmi2Status {
    with_instance(
        c,
        "fmi2GetDirectionalDerivative",
        Call::GetDirectionalDerivative,
        |_| {
            Err(Failure::error("directional derivatives are not provided (providesDirectionalDerivative=\"false\")"))
        },
    )
}

// ---------------------------------------------------------------------------------------
// Co-simulation functions

/// # Safety
/// `c` must be NULL or a live instance; the arrays must hold `nvr` elements.
#[no_mangle]
pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    order: *const Fmi2Integer,
    value: *const Fmi2Real,
) -> Fmi2Status {
    with_instance(
        c,
        "fmi2SetRealInputDerivatives",
        Call::SetRealInputDerivatives,
        |inst| {
            inst.set_real_input_derivatives(
                slice(vr, nvr, "vr[]")?,
                slice(order, nvr, "order[]")?,
                slice(value, nvr, "value[]")?,
            )
        },
    )
}

/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const Fmi2Integer,
    _value: *mut Fmi2Real,
) -> Fmi2Status {
    with_instance(
        c,
        "fmi2GetRealOutputDerivatives",
        Call::GetRealOutputDerivatives,
        |_| {
            Err(Failure::error(
                "output derivatives are not provided (maxOutputDerivativeOrder=\"0\")",
            ))
        },
    )
}

/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2DoStep(
    c: Fmi2Component,
    current: Fmi2Real,
    step: Fmi2Real,
    _no_set_prior: Fmi2Boolean,
) -> Fmi2Status {
    with_instance(c, "fmi2DoStep", Call::DoStep, |inst| {
        inst.do_step(current, step)
    })
}

/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2CancelStep(c: Fmi2Component) -> Fmi2Status {
    with_instance(c, "fmi2CancelStep", Call::CancelStep, |_| Ok(()))
}

/// # Safety
/// `c` must be NULL or a live instance; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Status,
) -> Fmi2Status {
    with_instance(c, "fmi2GetStatus", Call::GetStatus, |inst| {
        *out_ptr(value, "value")? = inst.status(status_kind(kind)?)?;
        Ok(())
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetRealStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    with_instance(c, "fmi2GetRealStatus", Call::GetStatus, |inst| {
        *out_ptr(value, "value")? = inst.real_status(status_kind(kind)?)?;
        Ok(())
    })
}

/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetIntegerStatus(
    c: Fmi2Component,
    kind: c_int,
    _value: *mut Fmi2Integer,
) -> Fmi2Status {
    with_instance(c, "fmi2GetIntegerStatus", Call::GetStatus, |_| {
        Err(Failure::error(format!(
            "no Integer status is defined in FMI 2.0, asked for kind {kind}"
        )))
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `value` writable.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetBooleanStatus(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    with_instance(c, "fmi2GetBooleanStatus", Call::GetStatus, |inst| {
        *out_ptr(value, "value")? = if inst.boolean_status(status_kind(kind)?)? {
            FMI2_TRUE
        } else {
            FMI2_FALSE
        };
        Ok(())
    })
}

/// # Safety
/// `c` must be NULL or a live instance.
#[no_mangle]
pub unsafe extern "C" fn fmi2GetStringStatus(
    c: Fmi2Component,
    kind: c_int,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    with_instance(c, "fmi2GetStringStatus", Call::GetStatus, |_| {
        Err(Failure::error(format!("fmi2GetStringStatus: no step is ever pending (steps are synchronous), asked for kind {kind}")))
    })
}

// ---------------------------------------------------------------------------------------
// Model-exchange functions: declared for hosts that resolve every symbol, never usable
// (fmi2Instantiate refuses fmi2ModelExchange).

macro_rules! model_exchange {
    ($($name:ident($($arg:ident: $ty:ty),*);)*) => {$(
        /// Model exchange is not implemented: logs and returns fmi2Error.
        ///
        /// # Safety
        /// `c` must be NULL or a live instance.
        #[no_mangle]
        pub unsafe extern "C" fn $name(c: Fmi2Component, $($arg: $ty),*) -> Fmi2Status {
            $(let _ = $arg;)*
            with_instance(c, stringify!($name), Call::ModelExchange, |_| Ok(()))
        }
    )*};
}

model_exchange! {
    fmi2EnterEventMode();
    fmi2NewDiscreteStates(event_info: *mut Fmi2EventInfo);
    fmi2EnterContinuousTimeMode();
    fmi2CompletedIntegratorStep(no_set_prior: Fmi2Boolean, enter_event_mode: *mut Fmi2Boolean, terminate: *mut Fmi2Boolean);
    fmi2SetTime(time: Fmi2Real);
    fmi2SetContinuousStates(x: *const Fmi2Real, nx: usize);
    fmi2GetDerivatives(dx: *mut Fmi2Real, nx: usize);
    fmi2GetEventIndicators(indicators: *mut Fmi2Real, ni: usize);
    fmi2GetContinuousStates(x: *mut Fmi2Real, nx: usize);
    fmi2GetNominalsOfContinuousStates(x_nominal: *mut Fmi2Real, nx: usize);
}

/// Every function this library exports: the complete FMI 2.0 list.
pub const EXPORTED: &[&str] = &[
    "fmi2GetTypesPlatform",
    "fmi2GetVersion",
    "fmi2SetDebugLogging",
    "fmi2Instantiate",
    "fmi2FreeInstance",
    "fmi2SetupExperiment",
    "fmi2EnterInitializationMode",
    "fmi2ExitInitializationMode",
    "fmi2Terminate",
    "fmi2Reset",
    "fmi2GetReal",
    "fmi2GetInteger",
    "fmi2GetBoolean",
    "fmi2GetString",
    "fmi2SetReal",
    "fmi2SetInteger",
    "fmi2SetBoolean",
    "fmi2SetString",
    "fmi2GetFMUstate",
    "fmi2SetFMUstate",
    "fmi2FreeFMUstate",
    "fmi2SerializedFMUstateSize",
    "fmi2SerializeFMUstate",
    "fmi2DeSerializeFMUstate",
    "fmi2GetDirectionalDerivative",
    "fmi2EnterEventMode",
    "fmi2NewDiscreteStates",
    "fmi2EnterContinuousTimeMode",
    "fmi2CompletedIntegratorStep",
    "fmi2SetTime",
    "fmi2SetContinuousStates",
    "fmi2GetDerivatives",
    "fmi2GetEventIndicators",
    "fmi2GetContinuousStates",
    "fmi2GetNominalsOfContinuousStates",
    "fmi2SetRealInputDerivatives",
    "fmi2GetRealOutputDerivatives",
    "fmi2DoStep",
    "fmi2CancelStep",
    "fmi2GetStatus",
    "fmi2GetRealStatus",
    "fmi2GetIntegerStatus",
    "fmi2GetBooleanStatus",
    "fmi2GetStringStatus",
];

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::RefCell;
    use std::rc::Rc;

    struct Captured(Rc<RefCell<Vec<(Fmi2Status, String)>>>);

    impl Logger for Captured {
        fn log(&self, status: Fmi2Status, _category: &str, message: &str) {
            self.0.borrow_mut().push((status, message.to_owned()));
        }
    }

    #[test]
    fn a_panic_becomes_fatal_with_its_message_and_only_free_is_left() {
        let log = Rc::new(RefCell::new(Vec::new()));
        let inst = Instance::new("p", Box::new(Captured(log.clone())), false);
        let c = Box::into_raw(Box::new(inst)) as Fmi2Component;
        let s = with_instance(c, "fmi2Reset", Call::Reset, |_| panic!("boom {}", 42));
        assert_eq!(s, Fmi2Status::Fatal);
        assert!(
            log.borrow()[0]
                .1
                .contains("fmi2Reset: internal error (panic): boom 42"),
            "{:?}",
            log.borrow()
        );
        assert_eq!(
            with_instance(c, "fmi2Reset", Call::Reset, |_| Ok(())),
            Fmi2Status::Fatal
        );
        // SAFETY: `c` came from Box::into_raw above.
        unsafe { fmi2FreeInstance(c) };
    }
}
