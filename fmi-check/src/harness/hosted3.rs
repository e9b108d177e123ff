//! [`Hosted3`]: one instance made by an FMI 3.0 instantiate function with a capturing
//! `logMessage` callback, driven through the exported FMI 3.0 functions as a host drives it.

use std::ffi::{c_char, c_void, CStr, CString};
use std::marker::PhantomData;
use std::ptr::null_mut;

use super::host::Log;
use super::hosted::vr;
use fmi_export::exports3::*;
use fmi_export::instance::{table, Logger};
use fmi_export::model::Model;
use fmi_export::types::Fmi2Status;
use fmi_export::types3::*;

/// The host's `logMessage`: keeps every message in the [`Log`] behind `env`.
extern "C" fn log_message(
    env: *mut c_void,
    status: Fmi3Status,
    category: *const c_char,
    message: *const c_char,
) {
    // SAFETY: env is the boxed Log of the Hosted3, alive while the instance is; the FMU passes
    // NUL-terminated strings (category may be NULL by the standard).
    let (category, message) = unsafe {
        (
            if category.is_null() {
                String::new()
            } else {
                CStr::from_ptr(category).to_string_lossy().into_owned()
            },
            CStr::from_ptr(message).to_string_lossy().into_owned(),
        )
    };
    let status = match status {
        Fmi3Status::Ok => Fmi2Status::Ok,
        Fmi3Status::Warning => Fmi2Status::Warning,
        Fmi3Status::Discard => Fmi2Status::Discard,
        Fmi3Status::Error => Fmi2Status::Error,
        Fmi3Status::Fatal => Fmi2Status::Fatal,
    };
    // SAFETY: as above.
    unsafe { &*(env as *const Log) }.log(status, &category, &message);
}

/// The interface of an FMI 3.0 instance.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface3 {
    /// fmi3InstantiateModelExchange.
    ModelExchange,
    /// fmi3InstantiateCoSimulation.
    CoSimulation,
}

/// One live FMI 3.0 instance of `M` with its host (freed on drop).
pub struct Hosted3<M: Model> {
    /// The instance, for the calls the wrapper does not cover.
    pub c: Fmi3Instance,
    log: Box<Log>,
    _m: PhantomData<M>,
}

impl<M: Model> Hosted3<M> {
    /// Instantiates with `token`, logging on; a refusal returns what the logger received.
    pub fn instantiate(interface: Interface3, token: &str) -> Result<Self, Box<Log>> {
        let log = Box::new(Log::default());
        let name = CString::new("test3").unwrap();
        let t = CString::new(token).unwrap();
        let env = &*log as *const Log as *mut c_void;
        // SAFETY: valid strings; the log is boxed and outlives the instance.
        let c = unsafe {
            match interface {
                Interface3::ModelExchange => fmi3InstantiateModelExchange::<M>(
                    name.as_ptr(),
                    t.as_ptr(),
                    std::ptr::null(),
                    FMI3_FALSE,
                    FMI3_TRUE,
                    env,
                    Some(log_message),
                ),
                Interface3::CoSimulation => fmi3InstantiateCoSimulation::<M>(
                    name.as_ptr(),
                    t.as_ptr(),
                    std::ptr::null(),
                    FMI3_FALSE,
                    FMI3_TRUE,
                    FMI3_FALSE,
                    FMI3_FALSE,
                    std::ptr::null(),
                    0,
                    env,
                    Some(log_message),
                    None,
                ),
            }
        };
        if c.is_null() {
            return Err(log);
        }
        Ok(Self {
            c,
            log,
            _m: PhantomData,
        })
    }

    /// A co-simulation instance with the FMU's token.
    pub fn co_simulation() -> Self {
        Self::instantiate(Interface3::CoSimulation, &fmi_export::token::<M>())
            .unwrap_or_else(|log| panic!("refused: {}", log.messages()))
    }

    /// A model-exchange instance with the FMU's token.
    pub fn model_exchange() -> Self {
        Self::instantiate(Interface3::ModelExchange, &fmi_export::token::<M>())
            .unwrap_or_else(|log| panic!("refused: {}", log.messages()))
    }

    /// The logged messages, one a line.
    pub fn messages(&self) -> String {
        self.log.messages()
    }

    /// The last logged message.
    pub fn last_message(&self) -> String {
        self.log
            .entries()
            .last()
            .map(|e| e.message.clone())
            .unwrap_or_default()
    }

    /// fmi3EnterInitializationMode without tolerance and stop time, from t = 0.
    pub fn enter_initialization_mode(&self) -> Fmi3Status {
        // SAFETY: live instance.
        unsafe { fmi3EnterInitializationMode::<M>(self.c, FMI3_FALSE, 0.0, 0.0, FMI3_FALSE, 0.0) }
    }

    /// fmi3ExitInitializationMode.
    pub fn exit_initialization_mode(&self) -> Fmi3Status {
        // SAFETY: live instance.
        unsafe { fmi3ExitInitializationMode::<M>(self.c) }
    }

    /// fmi3SetFloat64 of one variable by name.
    pub fn set_real(&self, name: &str, x: f64) -> Fmi3Status {
        // SAFETY: live instance; one value reference and one value.
        unsafe { fmi3SetFloat64::<M>(self.c, &vr::<M>(name), 1, &x, 1) }
    }

    /// Sets every Real input, in table order.
    pub fn set_inputs(&self, values: &[f64]) -> Fmi3Status {
        let vrs: Vec<u32> = table::<M>().inputs().iter().map(|v| v.vr).collect();
        assert_eq!(vrs.len(), values.len(), "one value per input");
        // SAFETY: live instance; arrays of the lengths passed.
        unsafe {
            fmi3SetFloat64::<M>(
                self.c,
                vrs.as_ptr(),
                vrs.len(),
                values.as_ptr(),
                values.len(),
            )
        }
    }

    /// Sets these Real parameters or inputs and initialises (asserts every call succeeds).
    pub fn init(&self, reals: &[(&str, f64)]) {
        for (n, x) in reals {
            assert_eq!(
                self.set_real(n, *x),
                Fmi3Status::Ok,
                "{n}: {}",
                self.messages()
            );
        }
        assert_eq!(
            self.enter_initialization_mode(),
            Fmi3Status::Ok,
            "{}",
            self.messages()
        );
        assert_eq!(
            self.exit_initialization_mode(),
            Fmi3Status::Ok,
            "{}",
            self.messages()
        );
    }

    /// fmi3GetFloat64 of these value references.
    pub fn get_vrs(&self, vrs: &[u32]) -> (Fmi3Status, Vec<f64>) {
        let mut v = vec![0.0; vrs.len()];
        // SAFETY: live instance; arrays of matching length.
        let s = unsafe {
            fmi3GetFloat64::<M>(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), v.len())
        };
        (s, v)
    }

    /// fmi3GetFloat64 of these variables by name (asserts it succeeds).
    pub fn get(&self, names: &[&str]) -> Vec<f64> {
        let vrs: Vec<u32> = names.iter().map(|n| vr::<M>(n)).collect();
        let (s, v) = self.get_vrs(&vrs);
        assert_eq!(s, Fmi3Status::Ok, "{}", self.messages());
        v
    }

    /// fmi3DoStep from `t` by `h`; the status and lastSuccessfulTime.
    pub fn step(&self, t: f64, h: f64) -> (Fmi3Status, f64) {
        let (mut event, mut stop, mut early, mut last) = (9, 9, 9, f64::NAN);
        // SAFETY: live instance; the out-pointers are locals.
        let s = unsafe {
            fmi3DoStep::<M>(
                self.c, t, h, FMI3_TRUE, &mut event, &mut stop, &mut early, &mut last,
            )
        };
        if matches!(s, Fmi3Status::Ok | Fmi3Status::Discard) {
            assert_eq!(
                (event, stop, early),
                (0, 0, 0),
                "no event, no termination, no early return"
            );
        }
        (s, last)
    }

    /// fmi3Terminate.
    pub fn terminate(&self) -> Fmi3Status {
        // SAFETY: live instance.
        unsafe { fmi3Terminate::<M>(self.c) }
    }

    /// fmi3Reset.
    pub fn reset(&self) -> Fmi3Status {
        // SAFETY: live instance.
        unsafe { fmi3Reset::<M>(self.c) }
    }

    /// fmi3GetFMUState of a new state (asserts it succeeds).
    pub fn save(&self) -> Saved3 {
        let mut s: Fmi3FmuState = null_mut();
        // SAFETY: live instance; `s` receives a state owned by it.
        assert_eq!(
            unsafe { fmi3GetFMUState::<M>(self.c, &mut s) },
            Fmi3Status::Ok
        );
        Saved3(s)
    }

    /// The serialized bytes of a saved state (asserts it succeeds).
    pub fn serialize(&self, s: &Saved3) -> Vec<u8> {
        let mut size = 0;
        // SAFETY: live instance; `s` holds a live saved state; the buffer has `size` bytes.
        unsafe {
            assert_eq!(
                fmi3SerializedFMUStateSize::<M>(self.c, s.0, &mut size),
                Fmi3Status::Ok
            );
            let mut bytes = vec![0u8; size];
            assert_eq!(
                fmi3SerializeFMUState::<M>(self.c, s.0, bytes.as_mut_ptr(), size),
                Fmi3Status::Ok
            );
            bytes
        }
    }

    /// fmi3DeserializeFMUState into a new state; the status and the state (`None` on
    /// failure).
    pub fn deserialize(&self, bytes: &[u8]) -> (Fmi3Status, Option<Saved3>) {
        let mut s: Fmi3FmuState = null_mut();
        // SAFETY: live instance; the buffer has the length passed.
        let st =
            unsafe { fmi3DeserializeFMUState::<M>(self.c, bytes.as_ptr(), bytes.len(), &mut s) };
        (st, (!s.is_null()).then_some(Saved3(s)))
    }

    /// fmi3SetFMUState.
    pub fn restore(&self, s: &Saved3) -> Fmi3Status {
        // SAFETY: live instance; `s` holds a live state of this FMU.
        unsafe { fmi3SetFMUState::<M>(self.c, s.0) }
    }

    /// fmi3FreeFMUState (asserts it succeeds).
    pub fn free_state(&self, s: Saved3) {
        let mut p = s.0;
        // SAFETY: live instance; the state is freed once (`s` moved in).
        assert_eq!(
            unsafe { fmi3FreeFMUState::<M>(self.c, &mut p) },
            Fmi3Status::Ok
        );
    }
}

/// A state saved by [`Hosted3::save`] or [`Hosted3::deserialize`], alive until
/// [`Hosted3::free_state`].
pub struct Saved3(Fmi3FmuState);

impl<M: Model> Drop for Hosted3<M> {
    fn drop(&mut self) {
        // SAFETY: the instance is freed once, before its log.
        unsafe { fmi3FreeInstance::<M>(self.c) };
    }
}
