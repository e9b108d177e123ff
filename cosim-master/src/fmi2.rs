//! The FMI 2.0 co-simulation C API as a host sees it: an FMU's shared library opened with
//! dlopen ([`Library`]), and one instance of it ([`Instance`]) whose logger messages are kept,
//! formatted as the FMU wrote them by src/logger.c (vsnprintf).
//! Every `unsafe` block of the crate is here, at the FFI boundary.

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::sync::Mutex;

use libloading::Library as DynLib;

/// `fmi2Status`: 0 ok, 1 warning, 2 discard, 3 error, 4 fatal, 5 pending.
type Status = c_int;
type Component = *mut c_void;
type ValueReference = u32;

/// The fmi2 logger `(env, instance, status, category, format, ...)`: src/logger.c, which formats
/// the FMU's variadic arguments with vsnprintf (as the FMU wrote them: "%s" for the project's
/// FMUs, "%g", "%d" ... for others) and hands the text to the sink of the environment.
type Logger =
    unsafe extern "C" fn(*mut c_void, *const c_char, Status, *const c_char, *const c_char, ...);

extern "C" {
    /// src/logger.c.
    fn cosim_master_logger(
        env: *mut c_void,
        instance: *const c_char,
        status: Status,
        category: *const c_char,
        format: *const c_char,
        ...
    );
}

/// `fmi2CallbackFunctions`.
#[repr(C)]
struct Callbacks {
    logger: Logger,
    allocate_memory: unsafe extern "C" fn(usize, usize) -> *mut c_void,
    free_memory: unsafe extern "C" fn(*mut c_void),
    step_finished: Option<unsafe extern "C" fn(*mut c_void, Status)>,
    component_environment: *mut c_void,
}

extern "C" {
    fn calloc(n: usize, size: usize) -> *mut c_void;
    fn free(p: *mut c_void);
}

/// One message of an instance's log: (status, category, text).
pub type Message = (i32, String, String);

/// The sink src/logger.c calls with one formatted message.
type Sink = unsafe extern "C" fn(*mut Log, Status, *const c_char, *const c_char);

/// Where the logger of one instance puts its messages (the component environment): the sink
/// first, as src/logger.c's `cosim_log_env` reads it.
#[repr(C)]
struct Log {
    sink: Sink,
    messages: Mutex<Vec<Message>>,
}

impl Default for Log {
    fn default() -> Self {
        Self {
            sink: log_message,
            messages: Mutex::default(),
        }
    }
}

/// Turns a C string into text; NULL is empty.
///
/// # Safety
/// `p` is NULL or a NUL-terminated string valid for the call.
unsafe fn text(p: *const c_char) -> String {
    if p.is_null() {
        String::new()
    } else {
        // SAFETY: non-NULL and NUL-terminated by the caller's contract.
        unsafe { CStr::from_ptr(p) }.to_string_lossy().into_owned()
    }
}

/// Keeps one message that src/logger.c formatted.
unsafe extern "C" fn log_message(
    env: *mut Log,
    status: Status,
    category: *const c_char,
    message: *const c_char,
) {
    // No panic may cross this C boundary: everything below is caught.
    let _ = std::panic::catch_unwind(|| {
        if env.is_null() {
            return;
        }
        // SAFETY: src/logger.c passes the category of the FMU's call and the formatted text,
        // NUL-terminated and valid during the call.
        let (category, body) = unsafe { (text(category), text(message)) };
        // SAFETY: `env` is the `Log` boxed by `Instance::new`, alive until freeInstance.
        let log = unsafe { &*env };
        if let Ok(mut m) = log.messages.lock() {
            m.push((status, category, body));
        }
    });
}

/// What an FMI call failed with: fmpy's wording ("fmi2DoStep failed with status 3 (error).").
pub fn status_error(function: &str, status: Status) -> String {
    let label = match status {
        0 => "ok",
        1 => "warning",
        2 => "discard",
        3 => "error",
        4 => "fatal",
        5 => "pending",
        _ => "illegal return code",
    };
    format!("{function} failed with status {status} ({label}).")
}

/// As fmpy: a status above warning is a failure.
fn check(function: &str, status: Status) -> Result<(), String> {
    if status > 1 {
        Err(status_error(function, status))
    } else {
        Ok(())
    }
}

/// The fmi2 functions a fixed-step master calls, resolved once per library.
struct Api {
    instantiate: unsafe extern "C" fn(
        *const c_char,
        c_int,
        *const c_char,
        *const c_char,
        *const Callbacks,
        c_int,
        c_int,
    ) -> Component,
    free_instance: unsafe extern "C" fn(Component),
    setup_experiment: unsafe extern "C" fn(Component, c_int, f64, f64, c_int, f64) -> Status,
    enter_initialization_mode: unsafe extern "C" fn(Component) -> Status,
    exit_initialization_mode: unsafe extern "C" fn(Component) -> Status,
    terminate: unsafe extern "C" fn(Component) -> Status,
    get_real: unsafe extern "C" fn(Component, *const ValueReference, usize, *mut f64) -> Status,
    set_real: unsafe extern "C" fn(Component, *const ValueReference, usize, *const f64) -> Status,
    get_boolean:
        unsafe extern "C" fn(Component, *const ValueReference, usize, *mut c_int) -> Status,
    do_step: unsafe extern "C" fn(Component, f64, f64, c_int) -> Status,
}

/// An FMU's shared library (`binaries/<platform>/<modelIdentifier>.so`), opened for the
/// process's lifetime (instances of it are made and freed per run).
pub struct Library {
    api: Api,
    _lib: DynLib,
}

impl Library {
    /// Opens the library and resolves the fmi2 functions; the error names what is missing.
    pub fn open(path: &str) -> Result<Self, String> {
        // SAFETY: loading an FMU runs its initialisers, as any host's dlopen does; the path is
        // an FMU binary the campaign names.
        let lib = unsafe {
            libloading::os::unix::Library::open(
                Some(path),
                libloading::os::unix::RTLD_NOW | libloading::os::unix::RTLD_LOCAL,
            )
        }
        .map(DynLib::from)
        .map_err(|e| format!("cannot load {path}: {e}"))?;
        macro_rules! sym {
            ($name:literal) => {
                // SAFETY: the symbol is the FMI 2.0 function of that name, whose C signature
                // is the field's type (fmi2Functions.h); the pointer is used only while `lib`
                // is alive (it is kept beside them).
                *unsafe { lib.get(concat!($name, "\0").as_bytes()) }
                    .map_err(|e| format!("{path}: no {}: {e}", $name))?
            };
        }
        let api = Api {
            instantiate: sym!("fmi2Instantiate"),
            free_instance: sym!("fmi2FreeInstance"),
            setup_experiment: sym!("fmi2SetupExperiment"),
            enter_initialization_mode: sym!("fmi2EnterInitializationMode"),
            exit_initialization_mode: sym!("fmi2ExitInitializationMode"),
            terminate: sym!("fmi2Terminate"),
            get_real: sym!("fmi2GetReal"),
            set_real: sym!("fmi2SetReal"),
            get_boolean: sym!("fmi2GetBoolean"),
            do_step: sym!("fmi2DoStep"),
        };
        Ok(Self { api, _lib: lib })
    }
}

/// One co-simulation instance. Freed (without fmi2Terminate) when dropped unless
/// [`Instance::close`] terminated it first.
pub struct Instance<'a> {
    lib: &'a Library,
    c: Component,
    /// The component environment the logger writes to; boxed so its address is stable.
    log: Box<Log>,
    /// Kept alive as long as the instance: an FMU may keep the pointer.
    _callbacks: Box<Callbacks>,
    /// The name given to fmi2Instantiate (the component's name in the system).
    pub name: String,
}

impl<'a> Instance<'a> {
    /// fmi2Instantiate as co-simulation, not visible, logging off (as cosim/slave.py does).
    pub fn new(lib: &'a Library, name: &str, guid: &str, resources: &str) -> Result<Self, String> {
        let cstr = |s: &str| CString::new(s).map_err(|_| format!("{s:?} holds a NUL byte"));
        let (n, g, r) = (cstr(name)?, cstr(guid)?, cstr(resources)?);
        let log = Box::<Log>::default();
        let callbacks = Box::new(Callbacks {
            logger: cosim_master_logger,
            allocate_memory: calloc,
            free_memory: free,
            step_finished: None,
            component_environment: &*log as *const Log as *mut c_void,
        });
        // SAFETY: the strings and the callbacks outlive the instance (owned by it); fmuType 1
        // is fmi2CoSimulation; the function is the library's fmi2Instantiate.
        let c = unsafe {
            (lib.api.instantiate)(n.as_ptr(), 1, g.as_ptr(), r.as_ptr(), &*callbacks, 0, 0)
        };
        if c.is_null() {
            let mut messages = log.messages.lock().map(|m| m.clone()).unwrap_or_default();
            let why = messages
                .drain(..)
                .map(|m| m.2)
                .collect::<Vec<_>>()
                .join("\n");
            return Err(if why.is_empty() {
                "Failed to instantiate model".into()
            } else {
                format!("Failed to instantiate model (FMU log: {name}: {why})")
            });
        }
        Ok(Self {
            lib,
            c,
            log,
            _callbacks: callbacks,
            name: name.to_owned(),
        })
    }

    /// The messages logged so far, joined by newlines (cosim/slave.py's `text`).
    pub fn log_text(&self) -> Option<String> {
        let m = self.log.messages.lock().ok()?;
        if m.is_empty() {
            None
        } else {
            Some(
                m.iter()
                    .map(|x| x.2.as_str())
                    .collect::<Vec<_>>()
                    .join("\n"),
            )
        }
    }

    /// fmi2SetupExperiment without tolerance, with a stop time (fmpy's setupExperiment).
    pub fn setup_experiment(&mut self, start: f64, stop: f64) -> Result<(), String> {
        // SAFETY: a live instance of this library.
        let s = unsafe { (self.lib.api.setup_experiment)(self.c, 0, 0.0, start, 1, stop) };
        check("fmi2SetupExperiment", s)
    }

    pub fn enter_initialization_mode(&mut self) -> Result<(), String> {
        // SAFETY: a live instance of this library.
        let s = unsafe { (self.lib.api.enter_initialization_mode)(self.c) };
        check("fmi2EnterInitializationMode", s)
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), String> {
        // SAFETY: a live instance of this library.
        let s = unsafe { (self.lib.api.exit_initialization_mode)(self.c) };
        check("fmi2ExitInitializationMode", s)
    }

    /// fmi2GetReal of `vr` into `out` (the same length).
    pub fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<(), String> {
        assert_eq!(vr.len(), out.len());
        // SAFETY: `vr` and `out` hold vr.len() elements each; a live instance.
        let s = unsafe { (self.lib.api.get_real)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        check("fmi2GetReal", s)
    }

    /// fmi2SetReal of `values` (as long as `vr`).
    pub fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), String> {
        assert_eq!(vr.len(), values.len());
        // SAFETY: `vr` and `values` hold vr.len() elements each; a live instance.
        let s = unsafe { (self.lib.api.set_real)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) };
        check("fmi2SetReal", s)
    }

    /// fmi2GetBoolean of `vr` into `out` (fmi2Boolean: int, non-zero is true).
    pub fn get_boolean(&mut self, vr: &[u32], out: &mut [i32]) -> Result<(), String> {
        assert_eq!(vr.len(), out.len());
        // SAFETY: `vr` and `out` hold vr.len() elements each; a live instance.
        let s =
            unsafe { (self.lib.api.get_boolean)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
        check("fmi2GetBoolean", s)
    }

    /// fmi2DoStep over [t, t + h] with noSetFMUStatePriorToCurrentPoint true (fmpy's default).
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        // SAFETY: a live instance of this library.
        let s = unsafe { (self.lib.api.do_step)(self.c, t, h, 1) };
        check("fmi2DoStep", s)
    }

    /// fmi2Terminate then fmi2FreeInstance (a run that ended well).
    pub fn close(mut self) -> Result<(), String> {
        // SAFETY: a live instance of this library.
        let s = unsafe { (self.lib.api.terminate)(self.c) };
        self.free();
        check("fmi2Terminate", s)
    }

    fn free(&mut self) {
        if !self.c.is_null() {
            // SAFETY: a live instance, freed once (the pointer is cleared after).
            unsafe { (self.lib.api.free_instance)(self.c) };
            self.c = std::ptr::null_mut();
        }
    }
}

impl Drop for Instance<'_> {
    fn drop(&mut self) {
        self.free();
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// The messages src/logger.c keeps for the calls `call` makes on a fresh environment.
    fn logged(call: impl FnOnce(*mut c_void)) -> Vec<Message> {
        let log = Box::<Log>::default();
        call(&*log as *const Log as *mut c_void);
        let m = log.messages.lock().expect("not poisoned").clone();
        m
    }

    #[test]
    fn the_logger_formats_the_variadic_arguments_as_written() {
        let m = logged(|env| {
            // SAFETY: the logger's C signature, called with arguments matching the formats.
            unsafe {
                cosim_master_logger(
                    env,
                    c"motor".as_ptr(),
                    2,
                    c"logStatusDiscard".as_ptr(),
                    c"shaftSpeed %.6g rad/s at t = %g s, %d sub-steps (%s)".as_ptr(),
                    31.41592653589793f64,
                    0.125f64,
                    10 as c_int,
                    c"late".as_ptr(),
                );
                cosim_master_logger(
                    env,
                    c"v".as_ptr(),
                    0,
                    c"c".as_ptr(),
                    c"%s".as_ptr(),
                    c"100% plain".as_ptr(),
                );
            }
        });
        assert_eq!(
            m,
            [
                (
                    2,
                    "logStatusDiscard".to_string(),
                    "shaftSpeed 31.4159 rad/s at t = 0.125 s, 10 sub-steps (late)".to_string()
                ),
                (0, "c".to_string(), "100% plain".to_string()),
            ]
        );
    }

    #[test]
    fn a_long_message_is_kept_whole() {
        let long = "x".repeat(5000);
        let arg = CString::new(long.clone()).expect("no NUL");
        let m = logged(|env| {
            // SAFETY: as above; "%s [%d]" with a C string and an int.
            unsafe {
                cosim_master_logger(
                    env,
                    c"v".as_ptr(),
                    3,
                    c"e".as_ptr(),
                    c"%s [%d]".as_ptr(),
                    arg.as_ptr(),
                    5000 as c_int,
                );
            }
        });
        assert_eq!(m, [(3, "e".to_string(), format!("{long} [5000]"))]);
    }

    #[test]
    fn a_null_environment_is_ignored() {
        // SAFETY: the logger ignores a NULL environment before reading any argument.
        unsafe {
            cosim_master_logger(
                std::ptr::null_mut(),
                c"v".as_ptr(),
                0,
                c"c".as_ptr(),
                c"%d".as_ptr(),
                1 as c_int,
            )
        };
    }
}
