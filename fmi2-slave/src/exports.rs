//! The FMI 2.0 C functions, generic over the [`Model`]. Each one null-checks its pointers,
//! runs inside `catch_unwind`, checks the state machine, maps the instance's `Result` to an
//! `fmi2Status` and logs through the host's logger callback (never stderr). A caught panic
//! becomes fmi2Fatal with the panic message logged.
//!
//! Extern "C" functions cannot be generic: an FMU crate invokes [`export_fmi2!`] once with
//! its model type, which emits the 44 `#[no_mangle]` functions, each forwarding to the
//! generic function of the same name here. This crate never invokes the macro, so it
//! exports nothing by itself.
#![allow(non_snake_case)]

use std::cell::Cell;
use std::ffi::{c_int, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::{Once, OnceLock};

use crate::instance::{Call, CallResult, Core, Failure, Instance, Logger};
use crate::model::{guid, Model};
use crate::serialize;
use crate::types::*;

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
    type Hook = Box<dyn Fn(&std::panic::PanicHookInfo<'_>) + Sync + Send>;
    static HOOK: Once = Once::new();
    // The previous hook lives in a static and the new one captures nothing, so installing
    // allocates nothing that a host's dlclose would leave unreachable (valgrind: "definitely
    // lost"); the default hook is a zero-sized Box.
    static PREVIOUS: OnceLock<Hook> = OnceLock::new();
    HOOK.call_once(|| {
        let _ = PREVIOUS.set(std::panic::take_hook());
        std::panic::set_hook(Box::new(|info| {
            if IN_FMI_CALL.with(Cell::get) == 0 {
                if let Some(previous) = PREVIOUS.get() {
                    previous(info);
                }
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
pub(crate) fn with_instance<M: Model>(
    c: Fmi2Component,
    name: &str,
    call: Call,
    f: impl FnOnce(&mut Instance<M>) -> CallResult,
) -> Fmi2Status {
    if c.is_null() {
        return Fmi2Status::Error;
    }
    let ptr = c as *mut Instance<M>;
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
            inst.after_status(status);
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
struct SavedState<M: Model> {
    magic: u64,
    core: Core<M>,
}

const SAVED_MAGIC: u64 = 0x464c_4150_5354_4154;

fn saved<'a, M: Model>(state: Fmi2FmuState) -> CallResult<&'a SavedState<M>> {
    if state.is_null() {
        return Err(Failure::error("FMUstate is NULL"));
    }
    // SAFETY: a non-NULL FMUstate was created by fmi2GetFMUstate or fmi2DeSerializeFMUstate
    // (Box::into_raw of a SavedState) and not yet freed (standard).
    let s = unsafe { &*(state as *const SavedState<M>) };
    if s.magic != SAVED_MAGIC {
        return Err(Failure::error("FMUstate was not made by this FMU"));
    }
    Ok(s)
}

fn new_state<M: Model>(core: Core<M>) -> Fmi2FmuState {
    Box::into_raw(Box::new(SavedState {
        magic: SAVED_MAGIC,
        core,
    })) as Fmi2FmuState
}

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

fn c_str_arg(p: Fmi2String) -> Option<String> {
    if p.is_null() {
        return None;
    }
    // SAFETY: non-NULL fmi2String arguments are NUL-terminated (standard).
    Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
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

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi2EnterInitializationMode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2EnterInitializationMode",
        Call::EnterInitializationMode,
        Instance::<M>::enter_initialization_mode,
    )
}

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi2ExitInitializationMode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2ExitInitializationMode",
        Call::ExitInitializationMode,
        Instance::<M>::exit_initialization_mode,
    )
}

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi2Terminate<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2Terminate",
        Call::Terminate,
        Instance::<M>::terminate,
    )
}

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi2Reset<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2Reset", Call::Reset, Instance::<M>::reset)
}

/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must hold `nvr` elements.
pub unsafe fn fmi2GetReal<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetReal", Call::GetReal, |inst| {
        inst.get_real(slice(vr, nvr, "vr[]")?, slice_mut(value, nvr, "value[]")?)
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must hold `nvr` elements.
pub unsafe fn fmi2GetInteger<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Integer,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetInteger", Call::GetInteger, |inst| {
        inst.get_integer(slice(vr, nvr, "vr[]")?, slice_mut(value, nvr, "value[]")?)
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must hold `nvr` elements.
pub unsafe fn fmi2GetBoolean<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetBoolean", Call::GetBoolean, |inst| {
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
pub unsafe fn fmi2GetString<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetString", Call::GetString, |inst| {
        inst.no_strings(slice(vr, nvr, "vr[]")?)
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must hold `nvr` elements.
pub unsafe fn fmi2SetReal<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Real,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetReal", Call::SetReal, |inst| {
        inst.set_real(slice(vr, nvr, "vr[]")?, slice(value, nvr, "value[]")?)
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must hold `nvr` elements.
pub unsafe fn fmi2SetInteger<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Integer,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetInteger", Call::SetInteger, |inst| {
        inst.set_integer(slice(vr, nvr, "vr[]")?, slice(value, nvr, "value[]")?)
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must hold `nvr` elements.
pub unsafe fn fmi2SetBoolean<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    value: *const Fmi2Boolean,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetBoolean", Call::SetBoolean, |inst| {
        let b: Vec<bool> = slice(value, nvr, "value[]")?
            .iter()
            .map(|&x| x != FMI2_FALSE)
            .collect();
        inst.set_boolean(slice(vr, nvr, "vr[]")?, &b)
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `vr` and `value` must hold `nvr` elements.
pub unsafe fn fmi2SetString<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    _value: *const Fmi2String,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetString", Call::SetString, |inst| {
        inst.no_strings(slice(vr, nvr, "vr[]")?)
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `state` must be writable.
pub unsafe fn fmi2GetFMUstate<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetFMUstate", Call::GetFmuState, |inst| {
        let out = out_ptr(state, "FMUstate")?;
        if out.is_null() {
            *out = new_state(inst.core().clone());
        } else {
            // The host passes an earlier state to be overwritten (FMI 2.0, 2.1.8).
            saved::<M>(*out)?;
            // SAFETY: checked above that it is one of ours, and the host gives it to us.
            unsafe { (*(*out as *mut SavedState<M>)).core = inst.core().clone() };
        }
        Ok(())
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `state` from fmi2GetFMUstate or
/// fmi2DeSerializeFMUstate.
pub unsafe fn fmi2SetFMUstate<M: Model>(c: Fmi2Component, state: Fmi2FmuState) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetFMUstate", Call::SetFmuState, |inst| {
        let s = saved::<M>(state)?;
        inst.restore(&s.core)
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `state` must point to NULL or a saved state.
pub unsafe fn fmi2FreeFMUstate<M: Model>(c: Fmi2Component, state: *mut Fmi2FmuState) -> Fmi2Status {
    with_instance::<M>(c, "fmi2FreeFMUstate", Call::FreeFmuState, |_| {
        let p = out_ptr(state, "FMUstate")?;
        if p.is_null() {
            return Ok(());
        }
        saved::<M>(*p)?;
        // SAFETY: checked to be one of ours (Box::into_raw in new_state); freed once, then NULLed.
        drop(unsafe { Box::from_raw(*p as *mut SavedState<M>) });
        *p = std::ptr::null_mut();
        Ok(())
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `size` must be writable.
pub unsafe fn fmi2SerializedFMUstateSize<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    size: *mut usize,
) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2SerializedFMUstateSize",
        Call::SerializedFmuStateSize,
        |_| {
            *out_ptr(size, "size")? = serialize::encode::<M>(&saved::<M>(state)?.core).len();
            Ok(())
        },
    )
}

/// # Safety
/// `c` must be NULL or a live instance; `bytes` must hold `size` bytes.
pub unsafe fn fmi2SerializeFMUstate<M: Model>(
    c: Fmi2Component,
    state: Fmi2FmuState,
    bytes: *mut Fmi2Byte,
    size: usize,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SerializeFMUstate", Call::SerializeFmuState, |_| {
        let blob = serialize::encode::<M>(&saved::<M>(state)?.core);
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
pub unsafe fn fmi2DeSerializeFMUstate<M: Model>(
    c: Fmi2Component,
    bytes: *const Fmi2Byte,
    size: usize,
    state: *mut Fmi2FmuState,
) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2DeSerializeFMUstate",
        Call::DeSerializeFmuState,
        |_| {
            let out = out_ptr(state, "FMUstate")?;
            let core =
                serialize::decode::<M>(slice(bytes.cast::<u8>(), size, "serializedState[]")?)
                    .map_err(Failure::error)?;
            if out.is_null() {
                *out = new_state(core);
            } else {
                saved::<M>(*out)?;
                // SAFETY: checked to be one of ours; the host hands it over to be overwritten.
                unsafe { (*(*out as *mut SavedState<M>)).core = core };
            }
            Ok(())
        },
    )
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

// ---------------------------------------------------------------------------------------
// Co-simulation functions

/// # Safety
/// `c` must be NULL or a live instance; the arrays must hold `nvr` elements.
pub unsafe fn fmi2SetRealInputDerivatives<M: Model>(
    c: Fmi2Component,
    vr: *const Fmi2ValueReference,
    nvr: usize,
    order: *const Fmi2Integer,
    value: *const Fmi2Real,
) -> Fmi2Status {
    with_instance::<M>(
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
pub unsafe fn fmi2GetRealOutputDerivatives<M: Model>(
    c: Fmi2Component,
    _vr: *const Fmi2ValueReference,
    _nvr: usize,
    _order: *const Fmi2Integer,
    _value: *mut Fmi2Real,
) -> Fmi2Status {
    with_instance::<M>(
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
pub unsafe fn fmi2DoStep<M: Model>(
    c: Fmi2Component,
    current: Fmi2Real,
    step: Fmi2Real,
    _no_set_prior: Fmi2Boolean,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2DoStep", Call::DoStep, |inst| {
        inst.do_step(current, step)
    })
}

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi2CancelStep<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(c, "fmi2CancelStep", Call::CancelStep, |_| Ok(()))
}

/// # Safety
/// `c` must be NULL or a live instance; `value` writable.
pub unsafe fn fmi2GetStatus<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Status,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetStatus", Call::GetStatus, |inst| {
        *out_ptr(value, "value")? = inst.status(status_kind(kind)?)?;
        Ok(())
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `value` writable.
pub unsafe fn fmi2GetRealStatus<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Real,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetRealStatus", Call::GetStatus, |inst| {
        *out_ptr(value, "value")? = inst.real_status(status_kind(kind)?)?;
        Ok(())
    })
}

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi2GetIntegerStatus<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    _value: *mut Fmi2Integer,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetIntegerStatus", Call::GetStatus, |_| {
        status_kind(kind)?;
        Err(Failure::discard(format!(
            "no Integer status is defined in FMI 2.0, asked for kind {kind}"
        )))
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `value` writable.
pub unsafe fn fmi2GetBooleanStatus<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    value: *mut Fmi2Boolean,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetBooleanStatus", Call::GetStatus, |inst| {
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
pub unsafe fn fmi2GetStringStatus<M: Model>(
    c: Fmi2Component,
    kind: c_int,
    _value: *mut Fmi2String,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetStringStatus", Call::GetStatus, |_| {
        status_kind(kind)?;
        Err(Failure::discard(format!("fmi2GetStringStatus: no step is ever pending (steps are synchronous), asked for kind {kind}")))
    })
}

// ---------------------------------------------------------------------------------------
// Model-exchange functions

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi2EnterEventMode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2EnterEventMode",
        Call::EnterEventMode,
        Instance::<M>::enter_event_mode,
    )
}

/// # Safety
/// `c` must be NULL or a live instance; `event_info` writable.
pub unsafe fn fmi2NewDiscreteStates<M: Model>(
    c: Fmi2Component,
    event_info: *mut Fmi2EventInfo,
) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2NewDiscreteStates",
        Call::NewDiscreteStates,
        |inst| inst.new_discrete_states(out_ptr(event_info, "fmi2EventInfo")?),
    )
}

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi2EnterContinuousTimeMode<M: Model>(c: Fmi2Component) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2EnterContinuousTimeMode",
        Call::EnterContinuousTimeMode,
        Instance::<M>::enter_continuous_time_mode,
    )
}

/// # Safety
/// `c` must be NULL or a live instance; the out-pointers writable.
pub unsafe fn fmi2CompletedIntegratorStep<M: Model>(
    c: Fmi2Component,
    _no_set_prior: Fmi2Boolean,
    enter_event_mode: *mut Fmi2Boolean,
    terminate: *mut Fmi2Boolean,
) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2CompletedIntegratorStep",
        Call::CompletedIntegratorStep,
        |inst| {
            let event = out_ptr(enter_event_mode, "enterEventMode")?;
            let stop = out_ptr(terminate, "terminateSimulation")?;
            let (e, t) = inst.completed_integrator_step()?;
            *event = if e { FMI2_TRUE } else { FMI2_FALSE };
            *stop = if t { FMI2_TRUE } else { FMI2_FALSE };
            Ok(())
        },
    )
}

/// # Safety
/// `c` must be NULL or a live instance.
pub unsafe fn fmi2SetTime<M: Model>(c: Fmi2Component, time: Fmi2Real) -> Fmi2Status {
    with_instance::<M>(c, "fmi2SetTime", Call::SetTime, |inst| inst.set_time(time))
}

/// # Safety
/// `c` must be NULL or a live instance; `x` must hold `nx` elements.
pub unsafe fn fmi2SetContinuousStates<M: Model>(
    c: Fmi2Component,
    x: *const Fmi2Real,
    nx: usize,
) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2SetContinuousStates",
        Call::SetContinuousStates,
        |inst| inst.set_continuous_states(slice(x, nx, "x[]")?),
    )
}

/// # Safety
/// `c` must be NULL or a live instance; `dx` must hold `nx` elements.
pub unsafe fn fmi2GetDerivatives<M: Model>(
    c: Fmi2Component,
    dx: *mut Fmi2Real,
    nx: usize,
) -> Fmi2Status {
    with_instance::<M>(c, "fmi2GetDerivatives", Call::GetDerivatives, |inst| {
        inst.get_derivatives(slice_mut(dx, nx, "derivatives[]")?)
    })
}

/// # Safety
/// `c` must be NULL or a live instance; `z` must hold `ni` elements.
pub unsafe fn fmi2GetEventIndicators<M: Model>(
    c: Fmi2Component,
    z: *mut Fmi2Real,
    ni: usize,
) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2GetEventIndicators",
        Call::GetEventIndicators,
        |inst| inst.get_event_indicators(slice_mut(z, ni, "eventIndicators[]")?),
    )
}

/// # Safety
/// `c` must be NULL or a live instance; `x` must hold `nx` elements.
pub unsafe fn fmi2GetContinuousStates<M: Model>(
    c: Fmi2Component,
    x: *mut Fmi2Real,
    nx: usize,
) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2GetContinuousStates",
        Call::GetContinuousStates,
        |inst| inst.get_continuous_states(slice_mut(x, nx, "x[]")?),
    )
}

/// # Safety
/// `c` must be NULL or a live instance; `x` must hold `nx` elements.
pub unsafe fn fmi2GetNominalsOfContinuousStates<M: Model>(
    c: Fmi2Component,
    x: *mut Fmi2Real,
    nx: usize,
) -> Fmi2Status {
    with_instance::<M>(
        c,
        "fmi2GetNominalsOfContinuousStates",
        Call::GetNominalsOfContinuousStates,
        |inst| inst.get_nominals(slice_mut(x, nx, "x_nominal[]")?),
    )
}

/// Every function [`export_fmi2!`] exports: the complete FMI 2.0 list.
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

/// Emits the 44 `#[no_mangle] extern "C"` FMI 2.0 functions for a model type, each calling
/// the generic function of the same name in [`crate::exports`]. Invoke it exactly once, in
/// the crate that builds the FMU's cdylib (every cdylib linking that crate exports them).
///
/// ```ignore
/// fmi2_slave::export_fmi2!(crate::fmi2::VehicleFmu);
/// ```
#[macro_export]
macro_rules! export_fmi2 {
    ($model:ty) => {
        /// FMI 2.0 `fmi2GetTypesPlatform`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2GetTypesPlatform`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetTypesPlatform() -> *const $crate::types::Fmi2Char {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2GetTypesPlatform() }
        }

        /// FMI 2.0 `fmi2GetVersion`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2GetVersion`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetVersion() -> *const $crate::types::Fmi2Char {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2GetVersion() }
        }

        /// FMI 2.0 `fmi2Instantiate`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2Instantiate`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Instantiate(
            instance_name: $crate::types::Fmi2String,
            fmu_type: ::std::ffi::c_int,
            fmu_guid: $crate::types::Fmi2String,
            _fmu_resource_location: $crate::types::Fmi2String,
            functions: *const $crate::types::Fmi2CallbackFunctions,
            _visible: $crate::types::Fmi2Boolean,
            logging_on: $crate::types::Fmi2Boolean,
        ) -> $crate::types::Fmi2Component {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe {
                $crate::exports::fmi2Instantiate::<$model>(
                    instance_name,
                    fmu_type,
                    fmu_guid,
                    _fmu_resource_location,
                    functions,
                    _visible,
                    logging_on,
                )
            }
        }

        /// FMI 2.0 `fmi2FreeInstance`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2FreeInstance`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2FreeInstance(c: $crate::types::Fmi2Component) {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2FreeInstance::<$model>(c) }
        }

        /// FMI 2.0 `fmi2SetDebugLogging`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2SetDebugLogging`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetDebugLogging(
            c: $crate::types::Fmi2Component,
            logging_on: $crate::types::Fmi2Boolean,
            n: usize,
            categories: *const $crate::types::Fmi2String,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2SetDebugLogging::<$model>(c, logging_on, n, categories) }
        }

        /// FMI 2.0 `fmi2SetupExperiment`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2SetupExperiment`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetupExperiment(
            c: $crate::types::Fmi2Component,
            tolerance_defined: $crate::types::Fmi2Boolean,
            tolerance: $crate::types::Fmi2Real,
            start_time: $crate::types::Fmi2Real,
            stop_time_defined: $crate::types::Fmi2Boolean,
            stop_time: $crate::types::Fmi2Real,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe {
                $crate::exports::fmi2SetupExperiment::<$model>(
                    c,
                    tolerance_defined,
                    tolerance,
                    start_time,
                    stop_time_defined,
                    stop_time,
                )
            }
        }

        /// FMI 2.0 `fmi2EnterInitializationMode`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2EnterInitializationMode`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2EnterInitializationMode(
            c: $crate::types::Fmi2Component,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2EnterInitializationMode::<$model>(c) }
        }

        /// FMI 2.0 `fmi2ExitInitializationMode`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2ExitInitializationMode`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2ExitInitializationMode(
            c: $crate::types::Fmi2Component,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2ExitInitializationMode::<$model>(c) }
        }

        /// FMI 2.0 `fmi2Terminate`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2Terminate`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Terminate(
            c: $crate::types::Fmi2Component,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2Terminate::<$model>(c) }
        }

        /// FMI 2.0 `fmi2Reset`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2Reset`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2Reset(
            c: $crate::types::Fmi2Component,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2Reset::<$model>(c) }
        }

        /// FMI 2.0 `fmi2GetReal`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2GetReal`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetReal(
            c: $crate::types::Fmi2Component,
            vr: *const $crate::types::Fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::types::Fmi2Real,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2GetReal::<$model>(c, vr, nvr, value) }
        }

        /// FMI 2.0 `fmi2GetInteger`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2GetInteger`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetInteger(
            c: $crate::types::Fmi2Component,
            vr: *const $crate::types::Fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::types::Fmi2Integer,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2GetInteger::<$model>(c, vr, nvr, value) }
        }

        /// FMI 2.0 `fmi2GetBoolean`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2GetBoolean`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetBoolean(
            c: $crate::types::Fmi2Component,
            vr: *const $crate::types::Fmi2ValueReference,
            nvr: usize,
            value: *mut $crate::types::Fmi2Boolean,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2GetBoolean::<$model>(c, vr, nvr, value) }
        }

        /// FMI 2.0 `fmi2GetString`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2GetString`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetString(
            c: $crate::types::Fmi2Component,
            vr: *const $crate::types::Fmi2ValueReference,
            nvr: usize,
            _value: *mut $crate::types::Fmi2String,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2GetString::<$model>(c, vr, nvr, _value) }
        }

        /// FMI 2.0 `fmi2SetReal`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2SetReal`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetReal(
            c: $crate::types::Fmi2Component,
            vr: *const $crate::types::Fmi2ValueReference,
            nvr: usize,
            value: *const $crate::types::Fmi2Real,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2SetReal::<$model>(c, vr, nvr, value) }
        }

        /// FMI 2.0 `fmi2SetInteger`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2SetInteger`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetInteger(
            c: $crate::types::Fmi2Component,
            vr: *const $crate::types::Fmi2ValueReference,
            nvr: usize,
            value: *const $crate::types::Fmi2Integer,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2SetInteger::<$model>(c, vr, nvr, value) }
        }

        /// FMI 2.0 `fmi2SetBoolean`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2SetBoolean`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetBoolean(
            c: $crate::types::Fmi2Component,
            vr: *const $crate::types::Fmi2ValueReference,
            nvr: usize,
            value: *const $crate::types::Fmi2Boolean,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2SetBoolean::<$model>(c, vr, nvr, value) }
        }

        /// FMI 2.0 `fmi2SetString`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2SetString`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetString(
            c: $crate::types::Fmi2Component,
            vr: *const $crate::types::Fmi2ValueReference,
            nvr: usize,
            _value: *const $crate::types::Fmi2String,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2SetString::<$model>(c, vr, nvr, _value) }
        }

        /// FMI 2.0 `fmi2GetFMUstate`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2GetFMUstate`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetFMUstate(
            c: $crate::types::Fmi2Component,
            state: *mut $crate::types::Fmi2FmuState,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2GetFMUstate::<$model>(c, state) }
        }

        /// FMI 2.0 `fmi2SetFMUstate`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2SetFMUstate`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetFMUstate(
            c: $crate::types::Fmi2Component,
            state: $crate::types::Fmi2FmuState,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2SetFMUstate::<$model>(c, state) }
        }

        /// FMI 2.0 `fmi2FreeFMUstate`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2FreeFMUstate`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2FreeFMUstate(
            c: $crate::types::Fmi2Component,
            state: *mut $crate::types::Fmi2FmuState,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2FreeFMUstate::<$model>(c, state) }
        }

        /// FMI 2.0 `fmi2SerializedFMUstateSize`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2SerializedFMUstateSize`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SerializedFMUstateSize(
            c: $crate::types::Fmi2Component,
            state: $crate::types::Fmi2FmuState,
            size: *mut usize,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2SerializedFMUstateSize::<$model>(c, state, size) }
        }

        /// FMI 2.0 `fmi2SerializeFMUstate`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2SerializeFMUstate`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SerializeFMUstate(
            c: $crate::types::Fmi2Component,
            state: $crate::types::Fmi2FmuState,
            bytes: *mut $crate::types::Fmi2Byte,
            size: usize,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2SerializeFMUstate::<$model>(c, state, bytes, size) }
        }

        /// FMI 2.0 `fmi2DeSerializeFMUstate`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2DeSerializeFMUstate`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2DeSerializeFMUstate(
            c: $crate::types::Fmi2Component,
            bytes: *const $crate::types::Fmi2Byte,
            size: usize,
            state: *mut $crate::types::Fmi2FmuState,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2DeSerializeFMUstate::<$model>(c, bytes, size, state) }
        }

        /// FMI 2.0 `fmi2GetDirectionalDerivative`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2GetDirectionalDerivative`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetDirectionalDerivative(
            c: $crate::types::Fmi2Component,
            _unknown: *const $crate::types::Fmi2ValueReference,
            _n_unknown: usize,
            _known: *const $crate::types::Fmi2ValueReference,
            _n_known: usize,
            _dv_known: *const $crate::types::Fmi2Real,
            _dv_unknown: *mut $crate::types::Fmi2Real,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe {
                $crate::exports::fmi2GetDirectionalDerivative::<$model>(
                    c,
                    _unknown,
                    _n_unknown,
                    _known,
                    _n_known,
                    _dv_known,
                    _dv_unknown,
                )
            }
        }

        /// FMI 2.0 `fmi2SetRealInputDerivatives`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2SetRealInputDerivatives`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetRealInputDerivatives(
            c: $crate::types::Fmi2Component,
            vr: *const $crate::types::Fmi2ValueReference,
            nvr: usize,
            order: *const $crate::types::Fmi2Integer,
            value: *const $crate::types::Fmi2Real,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe {
                $crate::exports::fmi2SetRealInputDerivatives::<$model>(c, vr, nvr, order, value)
            }
        }

        /// FMI 2.0 `fmi2GetRealOutputDerivatives`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2GetRealOutputDerivatives`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetRealOutputDerivatives(
            c: $crate::types::Fmi2Component,
            _vr: *const $crate::types::Fmi2ValueReference,
            _nvr: usize,
            _order: *const $crate::types::Fmi2Integer,
            _value: *mut $crate::types::Fmi2Real,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe {
                $crate::exports::fmi2GetRealOutputDerivatives::<$model>(
                    c, _vr, _nvr, _order, _value,
                )
            }
        }

        /// FMI 2.0 `fmi2DoStep`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2DoStep`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2DoStep(
            c: $crate::types::Fmi2Component,
            current: $crate::types::Fmi2Real,
            step: $crate::types::Fmi2Real,
            _no_set_prior: $crate::types::Fmi2Boolean,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2DoStep::<$model>(c, current, step, _no_set_prior) }
        }

        /// FMI 2.0 `fmi2CancelStep`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2CancelStep`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2CancelStep(
            c: $crate::types::Fmi2Component,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2CancelStep::<$model>(c) }
        }

        /// FMI 2.0 `fmi2GetStatus`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2GetStatus`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetStatus(
            c: $crate::types::Fmi2Component,
            kind: ::std::ffi::c_int,
            value: *mut $crate::types::Fmi2Status,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2GetStatus::<$model>(c, kind, value) }
        }

        /// FMI 2.0 `fmi2GetRealStatus`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2GetRealStatus`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetRealStatus(
            c: $crate::types::Fmi2Component,
            kind: ::std::ffi::c_int,
            value: *mut $crate::types::Fmi2Real,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2GetRealStatus::<$model>(c, kind, value) }
        }

        /// FMI 2.0 `fmi2GetIntegerStatus`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2GetIntegerStatus`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetIntegerStatus(
            c: $crate::types::Fmi2Component,
            kind: ::std::ffi::c_int,
            _value: *mut $crate::types::Fmi2Integer,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2GetIntegerStatus::<$model>(c, kind, _value) }
        }

        /// FMI 2.0 `fmi2GetBooleanStatus`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2GetBooleanStatus`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetBooleanStatus(
            c: $crate::types::Fmi2Component,
            kind: ::std::ffi::c_int,
            value: *mut $crate::types::Fmi2Boolean,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2GetBooleanStatus::<$model>(c, kind, value) }
        }

        /// FMI 2.0 `fmi2GetStringStatus`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2GetStringStatus`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetStringStatus(
            c: $crate::types::Fmi2Component,
            kind: ::std::ffi::c_int,
            _value: *mut $crate::types::Fmi2String,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2GetStringStatus::<$model>(c, kind, _value) }
        }

        /// FMI 2.0 `fmi2EnterEventMode`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2EnterEventMode`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2EnterEventMode(
            c: $crate::types::Fmi2Component,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2EnterEventMode::<$model>(c) }
        }

        /// FMI 2.0 `fmi2NewDiscreteStates`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2NewDiscreteStates`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2NewDiscreteStates(
            c: $crate::types::Fmi2Component,
            event_info: *mut $crate::types::Fmi2EventInfo,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2NewDiscreteStates::<$model>(c, event_info) }
        }

        /// FMI 2.0 `fmi2EnterContinuousTimeMode`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2EnterContinuousTimeMode`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2EnterContinuousTimeMode(
            c: $crate::types::Fmi2Component,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2EnterContinuousTimeMode::<$model>(c) }
        }

        /// FMI 2.0 `fmi2CompletedIntegratorStep`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2CompletedIntegratorStep`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2CompletedIntegratorStep(
            c: $crate::types::Fmi2Component,
            _no_set_prior: $crate::types::Fmi2Boolean,
            enter_event_mode: *mut $crate::types::Fmi2Boolean,
            terminate: *mut $crate::types::Fmi2Boolean,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe {
                $crate::exports::fmi2CompletedIntegratorStep::<$model>(
                    c,
                    _no_set_prior,
                    enter_event_mode,
                    terminate,
                )
            }
        }

        /// FMI 2.0 `fmi2SetTime`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2SetTime`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetTime(
            c: $crate::types::Fmi2Component,
            time: $crate::types::Fmi2Real,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2SetTime::<$model>(c, time) }
        }

        /// FMI 2.0 `fmi2SetContinuousStates`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2SetContinuousStates`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2SetContinuousStates(
            c: $crate::types::Fmi2Component,
            x: *const $crate::types::Fmi2Real,
            nx: usize,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2SetContinuousStates::<$model>(c, x, nx) }
        }

        /// FMI 2.0 `fmi2GetDerivatives`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2GetDerivatives`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetDerivatives(
            c: $crate::types::Fmi2Component,
            dx: *mut $crate::types::Fmi2Real,
            nx: usize,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2GetDerivatives::<$model>(c, dx, nx) }
        }

        /// FMI 2.0 `fmi2GetEventIndicators`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2GetEventIndicators`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetEventIndicators(
            c: $crate::types::Fmi2Component,
            z: *mut $crate::types::Fmi2Real,
            ni: usize,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2GetEventIndicators::<$model>(c, z, ni) }
        }

        /// FMI 2.0 `fmi2GetContinuousStates`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2GetContinuousStates`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetContinuousStates(
            c: $crate::types::Fmi2Component,
            x: *mut $crate::types::Fmi2Real,
            nx: usize,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2GetContinuousStates::<$model>(c, x, nx) }
        }

        /// FMI 2.0 `fmi2GetNominalsOfContinuousStates`.
        ///
        /// # Safety
        /// The FMI 2.0 calling contract for `fmi2GetNominalsOfContinuousStates`.
        #[no_mangle]
        pub unsafe extern "C" fn fmi2GetNominalsOfContinuousStates(
            c: $crate::types::Fmi2Component,
            x: *mut $crate::types::Fmi2Real,
            nx: usize,
        ) -> $crate::types::Fmi2Status {
            // SAFETY: the host's arguments are passed on unchanged under the same contract.
            unsafe { $crate::exports::fmi2GetNominalsOfContinuousStates::<$model>(c, x, nx) }
        }
    };
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::testing::Decay;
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
        let inst = Instance::<Decay>::new("p", Box::new(Captured(log.clone())), false);
        let c = Box::into_raw(Box::new(inst)) as Fmi2Component;
        let s = with_instance::<Decay>(c, "fmi2Reset", Call::Reset, |_| panic!("boom {}", 42));
        assert_eq!(s, Fmi2Status::Fatal);
        assert!(
            log.borrow()[0]
                .1
                .contains("fmi2Reset: internal error (panic): boom 42"),
            "{:?}",
            log.borrow()
        );
        assert_eq!(
            with_instance::<Decay>(c, "fmi2Reset", Call::Reset, |_| Ok(())),
            Fmi2Status::Fatal
        );
        // SAFETY: `c` came from Box::into_raw above.
        unsafe { fmi2FreeInstance::<Decay>(c) };
    }
}
