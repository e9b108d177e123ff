//! [`Hosted`]: one instance made by `fmi2Instantiate` with the capturing host of [`host`]
//! and driven through the exported C functions, as a host drives it.
//!
//! [`host`]: super::host

use std::ffi::{c_int, CString};
use std::marker::PhantomData;
use std::ptr::{null, null_mut};

use super::host::{callbacks, Log};
use fmi_export::exports::*;
use fmi_export::instance::table;
use fmi_export::model::Model;
use fmi_export::types::*;

/// One live instance of `M` with its host (freed on drop).
pub struct Hosted<M: Model> {
    /// The component, for the calls the wrapper does not cover.
    pub c: Fmi2Component,
    log: Box<Log>,
    _callbacks: Box<Fmi2CallbackFunctions>,
    _m: PhantomData<M>,
}

/// The value reference of the variable `name` of `M` (panics on an unknown name: for tests
/// with literal names).
pub fn vr<M: Model>(name: &str) -> u32 {
    table::<M>()
        .by_name(name)
        .unwrap_or_else(|| panic!("{} has no variable `{name}`", M::MODEL_IDENTIFIER))
        .vr
}

impl<M: Model> Hosted<M> {
    /// fmi2Instantiate of `fmu_type` (0 model exchange, 1 co-simulation, anything else to
    /// see it refused) with `guid`; a refusal returns what the logger received.
    pub fn instantiate(fmu_type: c_int, guid: &str) -> Result<Self, Box<Log>> {
        let log = Box::new(Log::default());
        let cb = Box::new(callbacks(&log));
        let name = CString::new("test").unwrap();
        let g = CString::new(guid).unwrap();
        // SAFETY: valid strings; the callbacks and the log are boxed and live as long as
        // the instance (both are dropped after fmi2FreeInstance).
        let c = unsafe {
            fmi2Instantiate::<M>(
                name.as_ptr(),
                fmu_type,
                g.as_ptr(),
                null(),
                &*cb,
                FMI2_FALSE,
                FMI2_FALSE,
            )
        };
        if c.is_null() {
            return Err(log);
        }
        Ok(Self {
            c,
            log,
            _callbacks: cb,
            _m: PhantomData,
        })
    }

    /// A co-simulation instance with the FMU's GUID.
    pub fn co_simulation() -> Self {
        Self::instantiate(1, &fmi_export::guid::<M>())
            .unwrap_or_else(|log| panic!("refused: {}", log.messages()))
    }

    /// A model-exchange instance with the FMU's GUID.
    pub fn model_exchange() -> Self {
        Self::instantiate(0, &fmi_export::guid::<M>())
            .unwrap_or_else(|log| panic!("refused: {}", log.messages()))
    }

    /// What the logger received.
    pub fn log(&self) -> &Log {
        &self.log
    }

    /// The logged messages, one a line.
    pub fn messages(&self) -> String {
        self.log.messages()
    }

    /// fmi2SetupExperiment without tolerance and stop time, from t = 0.
    pub fn setup(&self) -> Fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2SetupExperiment::<M>(self.c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0) }
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&self) -> Fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2EnterInitializationMode::<M>(self.c) }
    }

    /// fmi2ExitInitializationMode.
    pub fn exit_initialization_mode(&self) -> Fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2ExitInitializationMode::<M>(self.c) }
    }

    /// fmi2SetReal of one variable by name.
    pub fn set_real(&self, name: &str, x: f64) -> Fmi2Status {
        // SAFETY: live instance; one value reference and one value.
        unsafe { fmi2SetReal::<M>(self.c, &vr::<M>(name), 1, &x) }
    }

    /// fmi2SetInteger of one variable by name.
    pub fn set_integer(&self, name: &str, n: i32) -> Fmi2Status {
        // SAFETY: live instance; one value reference and one value.
        unsafe { fmi2SetInteger::<M>(self.c, &vr::<M>(name), 1, &n) }
    }

    /// fmi2SetBoolean of one variable by name.
    pub fn set_boolean(&self, name: &str, b: bool) -> Fmi2Status {
        let v = c_int::from(b);
        // SAFETY: live instance; one value reference and one value.
        unsafe { fmi2SetBoolean::<M>(self.c, &vr::<M>(name), 1, &v) }
    }

    /// Sets every Real input, in table order.
    pub fn set_inputs(&self, values: &[f64]) -> Fmi2Status {
        let vrs: Vec<u32> = table::<M>().inputs().iter().map(|v| v.vr).collect();
        assert_eq!(vrs.len(), values.len(), "one value per input");
        // SAFETY: live instance; arrays of the length passed.
        unsafe { fmi2SetReal::<M>(self.c, vrs.as_ptr(), vrs.len(), values.as_ptr()) }
    }

    /// Sets up, sets these Real parameters or inputs and initialises (asserts every call
    /// succeeds, with the log on failure).
    pub fn init(&self, reals: &[(&str, f64)]) {
        assert_eq!(self.setup(), Fmi2Status::Ok, "{}", self.messages());
        for (n, x) in reals {
            assert_eq!(
                self.set_real(n, *x),
                Fmi2Status::Ok,
                "{n}: {}",
                self.messages()
            );
        }
        assert_eq!(self.enter_initialization_mode(), Fmi2Status::Ok);
        assert_eq!(
            self.exit_initialization_mode(),
            Fmi2Status::Ok,
            "{}",
            self.messages()
        );
    }

    /// fmi2GetReal of these variables by name (asserts it succeeds).
    pub fn get(&self, names: &[&str]) -> Vec<f64> {
        let vrs: Vec<u32> = names.iter().map(|n| vr::<M>(n)).collect();
        let mut v = vec![0.0; vrs.len()];
        // SAFETY: live instance; arrays of matching length.
        let s = unsafe { fmi2GetReal::<M>(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        assert_eq!(s, Fmi2Status::Ok, "{}", self.messages());
        v
    }

    /// fmi2DoStep from `t` by `h`.
    pub fn step(&self, t: f64, h: f64) -> Fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2DoStep::<M>(self.c, t, h, FMI2_TRUE) }
    }

    /// `n` steps of `h` from `t0`, setting the Real inputs to `inputs(t)` at each
    /// communication point; the values of `names` after each step.
    pub fn run(
        &self,
        t0: f64,
        n: usize,
        h: f64,
        inputs: impl Fn(f64) -> Vec<f64>,
        names: &[&str],
    ) -> Vec<Vec<f64>> {
        let mut rows = Vec::with_capacity(n);
        for k in 0..n {
            let t = t0 + k as f64 * h;
            assert_eq!(self.set_inputs(&inputs(t)), Fmi2Status::Ok);
            assert_eq!(self.step(t, h), Fmi2Status::Ok, "{}", self.messages());
            rows.push(self.get(names));
        }
        rows
    }

    /// fmi2Terminate.
    pub fn terminate(&self) -> Fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2Terminate::<M>(self.c) }
    }

    /// fmi2Reset.
    pub fn reset(&self) -> Fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2Reset::<M>(self.c) }
    }

    /// fmi2GetFMUstate of a new state (asserts it succeeds).
    pub fn save(&self) -> Saved {
        let mut s: Fmi2FmuState = null_mut();
        // SAFETY: live instance; `s` receives a state owned by it.
        assert_eq!(
            unsafe { fmi2GetFMUstate::<M>(self.c, &mut s) },
            Fmi2Status::Ok
        );
        Saved(s)
    }

    /// fmi2SetFMUstate of a saved state.
    pub fn restore(&self, s: &Saved) -> Fmi2Status {
        // SAFETY: live instance; `s` holds a state made by fmi2GetFMUstate and not freed.
        unsafe { fmi2SetFMUstate::<M>(self.c, s.0) }
    }

    /// fmi2FreeFMUstate (asserts it succeeds and clears the pointer).
    pub fn free_state(&self, s: Saved) {
        let mut p = s.0;
        // SAFETY: live instance; the state was saved by it and is freed once (`s` moved in).
        assert_eq!(
            unsafe { fmi2FreeFMUstate::<M>(self.c, &mut p) },
            Fmi2Status::Ok
        );
        assert!(p.is_null());
    }
}

/// A state saved by [`Hosted::save`], alive until [`Hosted::free_state`].
pub struct Saved(Fmi2FmuState);

impl Saved {
    /// The FMU-state pointer, for the calls the wrapper does not cover.
    pub fn ptr(&self) -> Fmi2FmuState {
        self.0
    }
}

impl<M: Model> Drop for Hosted<M> {
    fn drop(&mut self) {
        // SAFETY: the instance is freed once, before its callbacks and log.
        unsafe { fmi2FreeInstance::<M>(self.c) };
    }
}
