//! The host's side of the callbacks: a C logger that keeps every message in a [`Captured`],
//! the logger the safe [`Instance`](fmi_export::instance::Instance) uses in-process.

use std::ffi::{c_char, c_void, CStr};

use fmi_export::instance::Logger;
pub use fmi_export::instance::{Captured, Entry};
use fmi_export::types::*;

/// What the host's C logger received (the instance's [`Captured`], behind the
/// environment pointer).
pub type Log = Captured;

/// Receives the FMU's messages. The FMU always calls the logger as `(…, "%s", message)`, so
/// a six-argument function reads exactly what was passed.
extern "C" fn logger(
    env: *mut c_void,
    _name: Fmi2String,
    status: Fmi2Status,
    category: Fmi2String,
    fmt: Fmi2String,
    msg: *const c_char,
) {
    // SAFETY: env is the &Log given to `callbacks`, alive while the instance is; the FMU
    // passes NUL-terminated strings.
    let (fmt, category, message) = unsafe {
        (
            CStr::from_ptr(fmt).to_string_lossy().into_owned(),
            CStr::from_ptr(category).to_string_lossy().into_owned(),
            CStr::from_ptr(msg).to_string_lossy().into_owned(),
        )
    };
    // SAFETY: as above.
    let log = unsafe { &*(env as *const Log) };
    // A wrong format aborts the test process (a panic cannot unwind out of this function).
    assert_eq!(fmt, "%s", "the FMU logs every message as (\"%s\", message)");
    log.log(status, &category, &message);
}

/// The callbacks of a host whose logger writes into `log` (which must outlive the instance).
pub fn callbacks(log: &Log) -> Fmi2CallbackFunctions {
    type Six =
        extern "C" fn(*mut c_void, Fmi2String, Fmi2Status, Fmi2String, Fmi2String, *const c_char);
    // SAFETY: on x86-64 and aarch64 System V a variadic call with these integer/pointer
    // arguments passes them exactly as a call to the six-argument function (Rust cannot
    // define C-variadic functions on stable).
    let variadic = unsafe {
        std::mem::transmute::<
            Six,
            unsafe extern "C" fn(
                Fmi2ComponentEnvironment,
                Fmi2String,
                Fmi2Status,
                Fmi2String,
                Fmi2String,
                ...
            ),
        >(logger as Six)
    };
    Fmi2CallbackFunctions {
        logger: Some(variadic),
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: log as *const Log as *mut _,
    }
}
