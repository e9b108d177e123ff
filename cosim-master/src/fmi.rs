//! The FMI 2.0 and FMI 3.0 co-simulation C APIs as a host sees them: an FMU's shared library
//! opened with dlopen ([`Library`], either standard's functions), and one instance of it
//! ([`Instance`], the same calls for both) whose log messages are kept: FMI 2.0's formatted as
//! the FMU wrote them by src/logger.c (vsnprintf), FMI 3.0's as they come (already text).
//! Every `unsafe` block of the crate is here, at the FFI boundary.

use std::ffi::{c_char, c_int, c_void, CStr, CString};
use std::sync::Mutex;

use libloading::Library as DynLib;

/// `fmi2Status` and `fmi3Status`: 0 ok, 1 warning, 2 discard, 3 error, 4 fatal, 5 pending (2.0).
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

/// Keeps one message: src/logger.c's formatted FMI 2.0 one, or an FMI 3.0 FMU's own
/// (fmi3LogMessageCallback has this signature, the environment the `Log`).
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
        // SAFETY: src/logger.c (or an FMI 3.0 FMU) passes the category and the text of the
        // message, NUL-terminated (or NULL) and valid during the call.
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
struct Api2 {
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

/// The fmi3 functions a fixed-step master calls (fmi3FunctionTypes.h; fmi3Boolean is C's
/// bool, Rust's `bool`; fmi3Status is fmi2Status's numbering without pending).
struct Api3 {
    #[allow(clippy::type_complexity)]
    instantiate: unsafe extern "C" fn(
        *const c_char,         // instanceName
        *const c_char,         // instantiationToken
        *const c_char,         // resourcePath
        bool,                  // visible
        bool,                  // loggingOn
        bool,                  // eventModeUsed
        bool,                  // earlyReturnAllowed
        *const ValueReference, // requiredIntermediateVariables
        usize,                 // nRequiredIntermediateVariables
        *mut c_void,           // instanceEnvironment
        Option<Sink>,          // logMessage
        *const c_void,         // intermediateUpdate (none)
    ) -> Component,
    free_instance: unsafe extern "C" fn(Component),
    set_debug_logging: unsafe extern "C" fn(Component, bool, usize, *const *const c_char) -> Status,
    enter_initialization_mode: unsafe extern "C" fn(Component, bool, f64, f64, bool, f64) -> Status,
    exit_initialization_mode: unsafe extern "C" fn(Component) -> Status,
    terminate: unsafe extern "C" fn(Component) -> Status,
    get_float64:
        unsafe extern "C" fn(Component, *const ValueReference, usize, *mut f64, usize) -> Status,
    set_float64:
        unsafe extern "C" fn(Component, *const ValueReference, usize, *const f64, usize) -> Status,
    get_boolean:
        unsafe extern "C" fn(Component, *const ValueReference, usize, *mut bool, usize) -> Status,
    #[allow(clippy::type_complexity)]
    do_step: unsafe extern "C" fn(
        Component,
        f64,
        f64,
        bool,
        *mut bool,
        *mut bool,
        *mut bool,
        *mut f64,
    ) -> Status,
}

/// The standard of an FMU's C API.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Default, serde::Deserialize)]
pub enum Version {
    /// FMI 2.0 (fmi2Instantiate, fmi2GetReal ...).
    #[default]
    #[serde(rename = "2.0")]
    Fmi2,
    /// FMI 3.0 (fmi3InstantiateCoSimulation, fmi3GetFloat64 ...).
    #[serde(rename = "3.0")]
    Fmi3,
}

enum Api {
    Fmi2(Api2),
    Fmi3(Api3),
}

/// An FMU's shared library (`binaries/<platform>/<modelIdentifier>.so`), opened for the
/// process's lifetime (instances of it are made and freed per run).
pub struct Library {
    api: Api,
    _lib: DynLib,
}

impl Library {
    /// Opens the library and resolves the functions of `version`; the error names what is
    /// missing.
    pub fn open(path: &str, version: Version) -> Result<Self, String> {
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
                // SAFETY: the symbol is the FMI function of that name, whose C signature is
                // the field's type (fmi2Functions.h, fmi3FunctionTypes.h); the pointer is used
                // only while `lib` is alive (it is kept beside them).
                *unsafe { lib.get(concat!($name, "\0").as_bytes()) }
                    .map_err(|e| format!("{path}: no {}: {e}", $name))?
            };
        }
        let api = match version {
            Version::Fmi2 => Api::Fmi2(Api2 {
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
            }),
            Version::Fmi3 => Api::Fmi3(Api3 {
                instantiate: sym!("fmi3InstantiateCoSimulation"),
                free_instance: sym!("fmi3FreeInstance"),
                set_debug_logging: sym!("fmi3SetDebugLogging"),
                enter_initialization_mode: sym!("fmi3EnterInitializationMode"),
                exit_initialization_mode: sym!("fmi3ExitInitializationMode"),
                terminate: sym!("fmi3Terminate"),
                get_float64: sym!("fmi3GetFloat64"),
                set_float64: sym!("fmi3SetFloat64"),
                get_boolean: sym!("fmi3GetBoolean"),
                do_step: sym!("fmi3DoStep"),
            }),
        };
        Ok(Self { api, _lib: lib })
    }
}

/// One co-simulation instance (FMI 2.0 or 3.0, as its library). Freed (without terminating)
/// when dropped unless [`Instance::close`] terminated it first.
pub struct Instance<'a> {
    lib: &'a Library,
    c: Component,
    /// The component environment the logger writes to; boxed so its address is stable.
    log: Box<Log>,
    /// FMI 2.0's callbacks, kept alive as long as the instance: an FMU may keep the pointer.
    _callbacks: Option<Box<Callbacks>>,
    /// fmi3GetBoolean's values before they are widened to fmi2Boolean's int.
    bools: Vec<bool>,
    /// The name given at instantiation (the component's name in the system).
    pub name: String,
}

impl<'a> Instance<'a> {
    /// Instantiated as co-simulation, not visible: fmi2Instantiate with the GUID and the
    /// resources' file URI, logging off (as cosim/slave.py does: an FMI 2.0 FMU still reports
    /// its warnings and errors); or fmi3InstantiateCoSimulation with the instantiation token
    /// and the resources' path, without event mode, early return or intermediate update,
    /// logging on (FMI 3.0 forbids any message without it) and, when `categories` are given,
    /// only those (fmi3SetDebugLogging; cosim/native.py names the FMU's logStatus* ones).
    pub fn new(
        lib: &'a Library,
        name: &str,
        guid: &str,
        resources: &str,
        categories: &[String],
    ) -> Result<Self, String> {
        let cstr = |s: &str| CString::new(s).map_err(|_| format!("{s:?} holds a NUL byte"));
        let (n, g, r) = (cstr(name)?, cstr(guid)?, cstr(resources)?);
        let log = Box::<Log>::default();
        let env = &*log as *const Log as *mut c_void;
        let mut callbacks = None;
        let c = match &lib.api {
            Api::Fmi2(api) => {
                let cb = Box::new(Callbacks {
                    logger: cosim_master_logger,
                    allocate_memory: calloc,
                    free_memory: free,
                    step_finished: None,
                    component_environment: env,
                });
                // SAFETY: the strings and the callbacks outlive the instance (owned by it);
                // fmuType 1 is fmi2CoSimulation; the function is the library's fmi2Instantiate.
                let c =
                    unsafe { (api.instantiate)(n.as_ptr(), 1, g.as_ptr(), r.as_ptr(), &*cb, 0, 0) };
                callbacks = Some(cb);
                c
            }
            // SAFETY: the strings and the environment outlive the instance (owned by it); the
            // logger is `log_message` (fmi3LogMessageCallback's signature); no intermediate
            // variables, no intermediate update.
            Api::Fmi3(api) => unsafe {
                (api.instantiate)(
                    n.as_ptr(),
                    g.as_ptr(),
                    r.as_ptr(),
                    false,
                    true,
                    false,
                    false,
                    std::ptr::null(),
                    0,
                    env,
                    Some(log_message),
                    std::ptr::null(),
                )
            },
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
        let instance = Self {
            lib,
            c,
            log,
            _callbacks: callbacks,
            bools: Vec::new(),
            name: name.to_owned(),
        };
        if let (Api::Fmi3(api), false) = (&lib.api, categories.is_empty()) {
            let owned = categories
                .iter()
                .map(|x| cstr(x))
                .collect::<Result<Vec<_>, _>>()?;
            let pointers: Vec<*const c_char> = owned.iter().map(|x| x.as_ptr()).collect();
            // SAFETY: a live instance; `pointers` holds pointers.len() NUL-terminated strings,
            // alive (in `owned`) during the call.
            let s = unsafe {
                (api.set_debug_logging)(instance.c, true, pointers.len(), pointers.as_ptr())
            };
            check("fmi3SetDebugLogging", s)?;
            // What instantiation logged before the categories applied: its events (status OK)
            // dropped as those categories would have, its warnings and errors kept.
            if let Ok(mut m) = instance.log.messages.lock() {
                m.retain(|x| x.0 != 0);
            }
        }
        Ok(instance)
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

    /// Into initialisation with a start and a stop time and, if given, a relative tolerance
    /// (fmpy's setupExperiment): fmi2SetupExperiment then fmi2EnterInitializationMode, or
    /// fmi3EnterInitializationMode.
    pub fn enter_initialization_mode(
        &mut self,
        start: f64,
        stop: f64,
        tolerance: Option<f64>,
    ) -> Result<(), String> {
        let (defined, tol) = (tolerance.is_some(), tolerance.unwrap_or(0.0));
        match &self.lib.api {
            Api::Fmi2(api) => {
                // SAFETY: a live instance of this library.
                let s = unsafe {
                    (api.setup_experiment)(self.c, c_int::from(defined), tol, start, 1, stop)
                };
                check("fmi2SetupExperiment", s)?;
                // SAFETY: a live instance of this library.
                let s = unsafe { (api.enter_initialization_mode)(self.c) };
                check("fmi2EnterInitializationMode", s)
            }
            Api::Fmi3(api) => {
                // SAFETY: a live instance of this library.
                let s = unsafe {
                    (api.enter_initialization_mode)(self.c, defined, tol, start, true, stop)
                };
                check("fmi3EnterInitializationMode", s)
            }
        }
    }

    pub fn exit_initialization_mode(&mut self) -> Result<(), String> {
        match &self.lib.api {
            // SAFETY: a live instance of this library.
            Api::Fmi2(api) => check("fmi2ExitInitializationMode", unsafe {
                (api.exit_initialization_mode)(self.c)
            }),
            // SAFETY: a live instance of this library.
            Api::Fmi3(api) => check("fmi3ExitInitializationMode", unsafe {
                (api.exit_initialization_mode)(self.c)
            }),
        }
    }

    /// fmi2GetReal or fmi3GetFloat64 of `vr` into `out` (the same length: scalars).
    #[inline]
    pub fn get_real(&mut self, vr: &[u32], out: &mut [f64]) -> Result<(), String> {
        assert_eq!(vr.len(), out.len());
        match &self.lib.api {
            Api::Fmi2(api) => {
                // SAFETY: `vr` and `out` hold vr.len() elements each; a live instance.
                let s = unsafe { (api.get_real)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
                check("fmi2GetReal", s)
            }
            Api::Fmi3(api) => {
                // SAFETY: `vr` and `out` hold vr.len() elements each (scalars: nValues is
                // nValueReferences); a live instance.
                let s = unsafe {
                    (api.get_float64)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr(), out.len())
                };
                check("fmi3GetFloat64", s)
            }
        }
    }

    /// fmi2SetReal or fmi3SetFloat64 of `values` (as long as `vr`: scalars).
    #[inline]
    pub fn set_real(&mut self, vr: &[u32], values: &[f64]) -> Result<(), String> {
        assert_eq!(vr.len(), values.len());
        match &self.lib.api {
            Api::Fmi2(api) => {
                // SAFETY: `vr` and `values` hold vr.len() elements each; a live instance.
                let s = unsafe { (api.set_real)(self.c, vr.as_ptr(), vr.len(), values.as_ptr()) };
                check("fmi2SetReal", s)
            }
            Api::Fmi3(api) => {
                // SAFETY: `vr` and `values` hold vr.len() elements each (scalars); a live
                // instance.
                let s = unsafe {
                    (api.set_float64)(self.c, vr.as_ptr(), vr.len(), values.as_ptr(), values.len())
                };
                check("fmi3SetFloat64", s)
            }
        }
    }

    /// fmi2GetBoolean or fmi3GetBoolean of `vr` into `out` (as fmi2Boolean: non-zero is true).
    pub fn get_boolean(&mut self, vr: &[u32], out: &mut [i32]) -> Result<(), String> {
        assert_eq!(vr.len(), out.len());
        match &self.lib.api {
            Api::Fmi2(api) => {
                // SAFETY: `vr` and `out` hold vr.len() elements each; a live instance.
                let s =
                    unsafe { (api.get_boolean)(self.c, vr.as_ptr(), vr.len(), out.as_mut_ptr()) };
                check("fmi2GetBoolean", s)
            }
            Api::Fmi3(api) => {
                self.bools.clear();
                self.bools.resize(vr.len(), false);
                // SAFETY: `vr` and `self.bools` hold vr.len() elements each (scalars); a live
                // instance.
                let s = unsafe {
                    (api.get_boolean)(
                        self.c,
                        vr.as_ptr(),
                        vr.len(),
                        self.bools.as_mut_ptr(),
                        vr.len(),
                    )
                };
                for (o, b) in out.iter_mut().zip(&self.bools) {
                    *o = i32::from(*b);
                }
                check("fmi3GetBoolean", s)
            }
        }
    }

    /// A doStep over [t, t + h] with noSetFMUStatePriorToCurrentPoint true (fmpy's default);
    /// an FMI 3.0 FMU that asks to terminate the simulation fails the run.
    #[inline]
    pub fn do_step(&mut self, t: f64, h: f64) -> Result<(), String> {
        match &self.lib.api {
            Api::Fmi2(api) => {
                // SAFETY: a live instance of this library.
                let s = unsafe { (api.do_step)(self.c, t, h, 1) };
                check("fmi2DoStep", s)
            }
            Api::Fmi3(api) => {
                let (mut event, mut terminate, mut early, mut last) = (false, false, false, t);
                // SAFETY: a live instance of this library; the four outputs are valid for writes.
                let s = unsafe {
                    (api.do_step)(
                        self.c,
                        t,
                        h,
                        true,
                        &mut event,
                        &mut terminate,
                        &mut early,
                        &mut last,
                    )
                };
                check("fmi3DoStep", s)?;
                if terminate {
                    return Err(format!(
                        "fmi3DoStep at t = {t} asked to terminate the simulation"
                    ));
                }
                Ok(())
            }
        }
    }

    /// Terminate then free (a run that ended well).
    pub fn close(mut self) -> Result<(), String> {
        let result = match &self.lib.api {
            // SAFETY: a live instance of this library.
            Api::Fmi2(api) => check("fmi2Terminate", unsafe { (api.terminate)(self.c) }),
            // SAFETY: a live instance of this library.
            Api::Fmi3(api) => check("fmi3Terminate", unsafe { (api.terminate)(self.c) }),
        };
        self.free();
        result
    }

    fn free(&mut self) {
        if !self.c.is_null() {
            match &self.lib.api {
                // SAFETY: a live instance, freed once (the pointer is cleared after).
                Api::Fmi2(api) => unsafe { (api.free_instance)(self.c) },
                // SAFETY: a live instance, freed once (the pointer is cleared after).
                Api::Fmi3(api) => unsafe { (api.free_instance)(self.c) },
            }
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
