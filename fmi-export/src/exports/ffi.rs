//! The helpers every exported function uses: the host's logger, panics caught and kept
//! silent, the instance behind a component pointer, C arrays and out-pointers as slices.

use std::cell::Cell;
use std::ffi::{c_char, c_int, CStr, CString};
use std::panic::{catch_unwind, AssertUnwindSafe};
use std::sync::{Once, OnceLock};

use crate::instance::{Call, CallResult, Failure, Instance, Logger};
use crate::model::Model;
use crate::types::*;

// ---------------------------------------------------------------------------------------
// Logging and panics

/// The host's logger callback with its environment pointer.
pub(crate) struct CLogger {
    pub(crate) logger: unsafe extern "C" fn(
        Fmi2ComponentEnvironment,
        Fmi2String,
        Fmi2Status,
        Fmi2String,
        Fmi2String,
        ...
    ),
    pub(crate) env: Fmi2ComponentEnvironment,
    pub(crate) name: CString,
}

pub(crate) fn c_string(s: &str) -> CString {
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
pub(crate) fn install_panic_hook() {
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

pub(crate) fn panic_message(payload: &(dyn std::any::Any + Send)) -> String {
    payload
        .downcast_ref::<&str>()
        .map(|s| (*s).to_owned())
        .or_else(|| payload.downcast_ref::<String>().cloned())
        .unwrap_or_else(|| "unknown panic payload".into())
}

/// Runs `f` with panics caught and reported as a message.
pub(crate) fn guarded<T>(f: impl FnOnce() -> T) -> Result<T, String> {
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
pub(crate) fn slice<'a, T>(ptr: *const T, n: usize, what: &str) -> CallResult<&'a [T]> {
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
pub(crate) fn slice_mut<'a, T>(ptr: *mut T, n: usize, what: &str) -> CallResult<&'a mut [T]> {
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

pub(crate) fn out_ptr<'a, T>(ptr: *mut T, what: &str) -> CallResult<&'a mut T> {
    if ptr.is_null() {
        return Err(Failure::error(format!("{what} is NULL")));
    }
    // SAFETY: non-NULL out-pointers point to writable storage of the right type (standard).
    Ok(unsafe { &mut *ptr })
}

pub(crate) fn status_kind(kind: c_int) -> CallResult<Fmi2StatusKind> {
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

pub(crate) fn c_str_arg(p: Fmi2String) -> Option<String> {
    if p.is_null() {
        return None;
    }
    // SAFETY: non-NULL fmi2String arguments are NUL-terminated (standard).
    Some(unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned())
}

/// The `categories` of fmi2SetDebugLogging / fmi3SetDebugLogging: `n` C strings, none NULL.
pub(crate) fn category_names(
    categories: *const *const c_char,
    n: usize,
) -> CallResult<Vec<String>> {
    slice(categories, n, "categories[]")?
        .iter()
        .map(|&p| c_str_arg(p).ok_or_else(|| Failure::error("a category is NULL")))
        .collect()
}
