//! The exported C functions called in-process, as a host calls them.

use std::ffi::{c_char, c_int, CStr, CString};
use std::ptr::{null, null_mut};
use std::sync::Mutex;

use exports::*;

/// The 44 C functions, emitted into this test executable as the cdylib emits them.
mod exports {
    pub use fmi2_slave::exports::EXPORTED;
    fmi2_slave::export_fmi2!(flapping_wing_fmu::VehicleFmu);
}
use flapping_wing_fmu::types::*;
use flapping_wing_fmu::variables::{self, guid};

/// What the logger received: (status, category, message).
type Log = Mutex<Vec<(Fmi2Status, String, String)>>;

/// Receives the FMU's messages. The FMU always calls the logger as `(…, "%s", message)`, so
/// a six-argument function reads exactly what was passed.
extern "C" fn logger(
    env: *mut std::ffi::c_void,
    _name: Fmi2String,
    status: Fmi2Status,
    cat: Fmi2String,
    fmt: Fmi2String,
    msg: *const c_char,
) {
    // SAFETY: env is the &Log given to fmi2Instantiate below; the strings are NUL-terminated.
    unsafe {
        assert_eq!(CStr::from_ptr(fmt).to_str().unwrap(), "%s");
        let log = &*(env as *const Log);
        log.lock().unwrap().push((
            status,
            CStr::from_ptr(cat).to_string_lossy().into(),
            CStr::from_ptr(msg).to_string_lossy().into(),
        ));
    }
}

fn callbacks(log: &Log) -> Fmi2CallbackFunctions {
    type Six = extern "C" fn(
        *mut std::ffi::c_void,
        Fmi2String,
        Fmi2Status,
        Fmi2String,
        Fmi2String,
        *const c_char,
    );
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

struct Fmu {
    c: Fmi2Component,
    _cb: Box<Fmi2CallbackFunctions>,
    log: Box<Log>,
}

fn vr(name: &str) -> u32 {
    variables::by_name(name).unwrap().vr
}

impl Fmu {
    fn try_new(
        kind: c_int,
        guid_text: &str,
    ) -> (Fmi2Component, Box<Log>, Box<Fmi2CallbackFunctions>) {
        let log = Box::new(Log::default());
        let cb = Box::new(callbacks(&log));
        let name = CString::new("test").unwrap();
        let g = CString::new(guid_text).unwrap();
        // SAFETY: valid strings and callbacks that outlive the instance.
        let c = unsafe {
            fmi2Instantiate(
                name.as_ptr(),
                kind,
                g.as_ptr(),
                null(),
                &*cb,
                FMI2_FALSE,
                FMI2_FALSE,
            )
        };
        (c, log, cb)
    }

    fn new() -> Self {
        let (c, log, cb) = Self::try_new(1, &guid());
        assert!(!c.is_null());
        Fmu { c, _cb: cb, log }
    }

    fn messages(&self) -> String {
        self.log
            .lock()
            .unwrap()
            .iter()
            .map(|(_, _, m)| m.clone())
            .collect::<Vec<_>>()
            .join("\n")
    }

    fn init(&self, reals: &[(&str, f64)], prescribed: bool) {
        // SAFETY: live instance; arrays of matching length.
        unsafe {
            assert_eq!(
                fmi2SetupExperiment(self.c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0),
                Fmi2Status::Ok
            );
            let b = [c_int::from(prescribed)];
            assert_eq!(
                fmi2SetBoolean(self.c, &vr("prescribedSpeed"), 1, b.as_ptr()),
                Fmi2Status::Ok
            );
            for (n, x) in reals {
                assert_eq!(fmi2SetReal(self.c, &vr(n), 1, x), Fmi2Status::Ok, "{n}");
            }
            assert_eq!(fmi2EnterInitializationMode(self.c), Fmi2Status::Ok);
            assert_eq!(
                fmi2ExitInitializationMode(self.c),
                Fmi2Status::Ok,
                "{}",
                self.messages()
            );
        }
    }

    fn get(&self, names: &[&str]) -> Vec<f64> {
        let vrs: Vec<u32> = names.iter().map(|n| vr(n)).collect();
        let mut v = vec![0.0; vrs.len()];
        // SAFETY: live instance; arrays of matching length.
        assert_eq!(
            unsafe { fmi2GetReal(self.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) },
            Fmi2Status::Ok,
            "{}",
            self.messages()
        );
        v
    }

    fn step(&self, t: f64, h: f64) -> Fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2DoStep(self.c, t, h, FMI2_TRUE) }
    }

    /// Runs `n` steps of `h` from `t0` with torque `u(t)` and records the outputs.
    fn run(&self, t0: f64, n: usize, h: f64, u: impl Fn(f64) -> f64) -> Vec<Vec<f64>> {
        let mut rows = Vec::new();
        for k in 0..n {
            let t = t0 + k as f64 * h;
            let x = u(t);
            // SAFETY: live instance.
            assert_eq!(
                unsafe { fmi2SetReal(self.c, &vr("crankTorque"), 1, &x) },
                Fmi2Status::Ok
            );
            assert_eq!(self.step(t, h), Fmi2Status::Ok, "{}", self.messages());
            rows.push(self.get(&["crankAngle", "crankSpeed", "lift", "thrust", "loadTorque"]));
        }
        rows
    }
}

impl Drop for Fmu {
    fn drop(&mut self) {
        // SAFETY: the instance is freed once.
        unsafe { fmi2FreeInstance(self.c) };
    }
}

fn torque(t: f64) -> f64 {
    0.06 + 0.02 * (7.0 * t).sin()
}

#[test]
fn instantiate_refuses_null_logger_wrong_guid_and_unknown_types() {
    let name = CString::new("x").unwrap();
    let g = CString::new(guid()).unwrap();
    // SAFETY: NULL callbacks / NULL logger are what is being tested.
    unsafe {
        assert!(fmi2Instantiate(name.as_ptr(), 1, g.as_ptr(), null(), null(), 0, 0).is_null());
        let cb = Fmi2CallbackFunctions {
            logger: None,
            allocate_memory: None,
            free_memory: None,
            step_finished: None,
            component_environment: null_mut(),
        };
        assert!(fmi2Instantiate(name.as_ptr(), 1, g.as_ptr(), null(), &cb, 0, 0).is_null());
    }
    let (c, log, _cb) = Fmu::try_new(1, "{00000000-0000-0000-0000-000000000000}");
    assert!(c.is_null());
    assert!(log.lock().unwrap()[0]
        .2
        .contains("does not match this FMU's GUID"));
    let (c, log, _cb) = Fmu::try_new(2, &guid());
    assert!(c.is_null());
    assert!(log.lock().unwrap()[0]
        .2
        .contains("fmuType 2 is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"));
}

#[test]
fn wrong_calls_return_error_with_a_message() {
    let f = Fmu::new();
    assert_eq!(f.step(0.0, 1e-3), Fmi2Status::Error);
    assert!(
        f.messages()
            .contains("fmi2DoStep: not allowed in state Instantiated; allowed in: StepComplete"),
        "{}",
        f.messages()
    );
    // SAFETY: live instance; the bad arguments are what is being tested.
    unsafe {
        let mut x = 0.0;
        // Every fmi2Error puts the instance in the error state (FMI 2.0.4, 2.1.3): the next
        // call must be one the state table allows there; fmi2Reset leaves it.
        assert_eq!(
            fmi2EnterInitializationMode(f.c),
            Fmi2Status::Error,
            "refused in state Error"
        );
        assert!(f.messages().contains(
            "fmi2EnterInitializationMode: not allowed in state Error; allowed in: Instantiated"
        ));
        assert_eq!(fmi2Reset(f.c), Fmi2Status::Ok);
        assert_eq!(fmi2EnterInitializationMode(f.c), Fmi2Status::Ok);
        assert_eq!(fmi2GetReal(f.c, &99, 1, &mut x), Fmi2Status::Error);
        assert!(f.messages().contains("fmi2GetReal: value reference 99 is not a Real variable; valid references are 0..=34, 40, 50..=75, 80..=83"), "{}", f.messages());
        assert_eq!(fmi2GetReal(f.c, null(), 1, &mut x), Fmi2Status::Error);
        assert!(f.messages().contains("vr[] is NULL"));
        let reenter = || {
            assert_eq!(fmi2Reset(f.c), Fmi2Status::Ok);
            assert_eq!(fmi2EnterInitializationMode(f.c), Fmi2Status::Ok);
        };
        reenter();
        assert_eq!(
            fmi2Terminate(f.c),
            Fmi2Status::Error,
            "terminate is refused, not crashing, in InitializationMode"
        );
        reenter();
        assert_eq!(fmi2EnterEventMode(f.c), Fmi2Status::Error);
        assert!(f
            .messages()
            .contains("fmi2EnterEventMode: a model-exchange function; this instance was instantiated for co-simulation"));
        reenter();
        assert_eq!(fmi2CancelStep(f.c), Fmi2Status::Error);
        reenter();
        let cat = CString::new("logBogus").unwrap();
        assert_eq!(
            fmi2SetDebugLogging(f.c, FMI2_TRUE, 1, &cat.as_ptr()),
            Fmi2Status::Error
        );
        assert!(f.messages().contains("unknown log category `logBogus`"));
        assert_eq!(fmi2DoStep(null_mut(), 0.0, 1.0, 0), Fmi2Status::Error);
        fmi2FreeInstance(null_mut());
    }
}

#[test]
fn invalid_parameter_is_refused_at_exit_initialization_mode() {
    let f = Fmu::new();
    // SAFETY: live instance.
    unsafe {
        assert_eq!(
            fmi2SetReal(f.c, &vr("crankLength"), 1, &0.05),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2EnterInitializationMode(f.c), Fmi2Status::Ok);
        assert_eq!(fmi2ExitInitializationMode(f.c), Fmi2Status::Error);
    }
    assert!(
        f.messages()
            .contains("fmi2ExitInitializationMode: invalid linkage (crankLength, couplerLength, rockerLength, pivotX, pivotY): the loop cannot close"),
        "{}",
        f.messages()
    );
}

#[test]
fn prescribed_speed_turns_the_crank_at_two_pi_f() {
    let f = Fmu::new();
    f.init(&[("crankAngleStart", 0.3)], true);
    for k in 0..100 {
        assert_eq!(f.step(k as f64 * 1e-3, 1e-3), Fmi2Status::Ok);
    }
    let w = std::f64::consts::TAU * 3.5;
    let v = f.get(&["crankAngle", "crankSpeed", "crankAcceleration"]);
    assert!((v[0] - (0.3 + w * 0.1)).abs() < 1e-12);
    assert_eq!(v[1], w);
    assert_eq!(v[2], 0.0);
}

#[test]
fn torque_driven_load_torque_equals_the_input() {
    let f = Fmu::new();
    f.init(&[], false);
    let rows = f.run(0.0, 200, 1e-3, torque);
    // The outputs use the input set at the step's start. Where a stall jump leaves no
    // consistent crank acceleration the model returns the jump point, so allow a few misses.
    let exact = rows
        .iter()
        .enumerate()
        .filter(|(k, r)| (r[4] - torque(*k as f64 * 1e-3)).abs() < 1e-9)
        .count();
    assert!(exact * 10 > rows.len() * 9, "{exact} of {}", rows.len());
    assert!(rows.last().unwrap()[0] > 0.5, "the crank turns");
}

#[test]
fn saved_and_serialized_states_replay_bit_identically() {
    let f = Fmu::new();
    f.init(&[], false);
    f.run(0.0, 50, 1e-3, torque);
    let mut state: Fmi2FmuState = null_mut();
    // SAFETY: live instance and states owned by it.
    unsafe {
        assert_eq!(fmi2GetFMUstate(f.c, &mut state), Fmi2Status::Ok);
        let first = f.run(0.05, 50, 1e-3, torque);
        assert_eq!(fmi2SetFMUstate(f.c, state), Fmi2Status::Ok);
        let again = f.run(0.05, 50, 1e-3, torque);
        assert_eq!(first, again);

        let mut size = 0;
        assert_eq!(
            fmi2SerializedFMUstateSize(f.c, state, &mut size),
            Fmi2Status::Ok
        );
        let mut blob = vec![0 as c_char; size];
        assert_eq!(
            fmi2SerializeFMUstate(f.c, state, blob.as_mut_ptr(), size),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2FreeFMUstate(f.c, &mut state), Fmi2Status::Ok);
        assert!(state.is_null());

        let mut restored: Fmi2FmuState = null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(f.c, blob.as_ptr(), size, &mut restored),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2SetFMUstate(f.c, restored), Fmi2Status::Ok);
        assert_eq!(first, f.run(0.05, 50, 1e-3, torque));

        blob[size / 2] ^= 1;
        let mut bad: Fmi2FmuState = null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate(f.c, blob.as_ptr(), size, &mut bad),
            Fmi2Status::Error
        );
        assert!(f.messages().contains("corrupted"), "{}", f.messages());
        assert_eq!(fmi2FreeFMUstate(f.c, &mut restored), Fmi2Status::Ok);
    }
}

#[test]
fn reset_reruns_bit_identically() {
    let f = Fmu::new();
    f.init(&[("springStiffness", 100.0)], false);
    let first = f.run(0.0, 100, 1e-3, torque);
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2Terminate(f.c), Fmi2Status::Ok);
        assert_eq!(fmi2Reset(f.c), Fmi2Status::Ok);
    }
    f.init(&[("springStiffness", 100.0)], false);
    assert_eq!(first, f.run(0.0, 100, 1e-3, torque));
}

#[test]
fn instances_in_parallel_threads_are_independent() {
    let solo = |chord: f64| {
        let f = Fmu::new();
        f.init(&[("wingChord", chord)], false);
        f.run(0.0, 100, 1e-3, torque)
    };
    let expected: Vec<_> = [0.12, 0.16, 0.2].iter().map(|&c| solo(c)).collect();
    let handles: Vec<_> = [0.12, 0.16, 0.2]
        .iter()
        .map(|&c| std::thread::spawn(move || solo(c)))
        .collect();
    let got: Vec<_> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    assert_eq!(expected, got);
    assert_ne!(expected[0], expected[2]);
}

#[test]
fn last_successful_time_after_a_failed_step() {
    let f = Fmu::new();
    f.init(&[], false);
    // A huge torque on a light crank: the step size controller gives up (max steps).
    let x = 1e12;
    // SAFETY: live instance.
    unsafe {
        assert_eq!(fmi2SetReal(f.c, &vr("crankTorque"), 1, &x), Fmi2Status::Ok);
        let s = fmi2DoStep(f.c, 0.0, 10.0, FMI2_TRUE);
        assert_eq!(s, Fmi2Status::Discard, "{}", f.messages());
        let mut t = -1.0;
        assert_eq!(fmi2GetRealStatus(f.c, 2, &mut t), Fmi2Status::Ok);
        assert!(t > 0.0 && t < 10.0, "{t}");
        assert!(
            f.messages()
                .contains("fmi2DoStep: integration from t = 0 s to 10 s failed"),
            "{}",
            f.messages()
        );
        assert_eq!(
            fmi2Terminate(f.c),
            Fmi2Status::Ok,
            "StepFailed allows fmi2Terminate"
        );
        assert_eq!(fmi2Reset(f.c), Fmi2Status::Ok);
        f.init(&[], false);
        assert_eq!(fmi2SetReal(f.c, &vr("crankTorque"), 1, &x), Fmi2Status::Ok);
        assert_eq!(fmi2DoStep(f.c, 0.0, 10.0, FMI2_TRUE), Fmi2Status::Discard);
        assert_eq!(
            fmi2DoStep(f.c, t, 1e-3, FMI2_TRUE),
            Fmi2Status::Error,
            "no step after a discard"
        );
        assert_eq!(
            fmi2Terminate(f.c),
            Fmi2Status::Error,
            "the refused step put the instance in the error state"
        );
        assert_eq!(fmi2Reset(f.c), Fmi2Status::Ok);
    }
}

#[test]
fn exported_symbols_are_exactly_the_fmi2_functions() {
    let dir = std::env::var_os("CARGO_TARGET_DIR")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target"));
    let candidates = [
        dir.join("release/libflapping_wing_cdylib.so"),
        dir.join("debug/libflapping_wing_cdylib.so"),
    ];
    let Some(so) = candidates.iter().find(|p| p.is_file()) else {
        eprintln!("no cdylib found under target/; skipped");
        return;
    };
    let out = std::process::Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(so)
        .output()
        .expect("nm runs");
    let mut syms: Vec<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().nth(2).map(str::to_owned))
        .collect();
    syms.sort();
    let mut expected: Vec<String> = EXPORTED.iter().map(|s| s.to_string()).collect();
    expected.sort();
    assert_eq!(syms, expected, "{}", so.display());
    assert_eq!(expected.len(), 44);
}

impl Fmu {
    fn new_me() -> Self {
        let (c, log, cb) = Self::try_new(0, &guid());
        assert!(!c.is_null());
        Fmu { c, _cb: cb, log }
    }
}

/// The FMU state now, to go back to after a refused call.
unsafe fn save(c: Fmi2Component) -> Fmi2FmuState {
    let mut s: Fmi2FmuState = null_mut();
    assert_eq!(fmi2GetFMUstate(c, &mut s), Fmi2Status::Ok);
    s
}

/// Leaves the error state to the saved state `s` (FMI 2.0.4 section 2.1.3).
unsafe fn back(c: Fmi2Component, s: Fmi2FmuState) {
    assert_eq!(fmi2SetFMUstate(c, s), Fmi2Status::Ok);
}

/// Model exchange: the host integrates the four continuous states itself (here explicit
/// Euler with a small step against the FMU's own co-simulation, which is not the point);
/// every call answers in the right state and refuses in the wrong one with a message.
#[test]
fn model_exchange_calls_and_their_state_machine() {
    let f = Fmu::new_me();
    let mut x = [0.0; 4];
    let mut dx = [0.0; 4];
    // SAFETY: live instance; arrays of the lengths passed; the bad calls are what is tested.
    unsafe {
        let mut nominal = [0.0; 4];
        assert_eq!(
            fmi2GetNominalsOfContinuousStates(f.c, nominal.as_mut_ptr(), 4),
            Fmi2Status::Ok
        );
        assert_eq!(nominal, [1.0, 10.0, 1.0, 1.0]);
        assert_eq!(fmi2SetTime(f.c, 0.0), Fmi2Status::Error);
        assert!(f.messages().contains(
            "fmi2SetTime: not allowed in state Instantiated; allowed in: EventMode, ContinuousTimeMode"
        ), "{}", f.messages());
        // The refused call left the instance in the error state; fmi2Reset leaves it.
        assert_eq!(fmi2EnterInitializationMode(f.c), Fmi2Status::Error);
        assert_eq!(fmi2Reset(f.c), Fmi2Status::Ok);
        assert_eq!(
            fmi2SetupExperiment(f.c, FMI2_FALSE, 0.0, 0.0, FMI2_FALSE, 0.0),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2EnterInitializationMode(f.c), Fmi2Status::Ok);
        assert_eq!(
            fmi2GetContinuousStates(f.c, x.as_mut_ptr(), 4),
            Fmi2Status::Ok
        );
        assert_eq!(x, [0.0, std::f64::consts::TAU * 3.5, 0.0, 0.0]);
        assert_eq!(fmi2ExitInitializationMode(f.c), Fmi2Status::Ok);

        // After each refused call, fmi2SetFMUstate goes back to the state saved before it.
        let event_mode = save(f.c);
        assert_eq!(fmi2DoStep(f.c, 0.0, 1e-3, FMI2_TRUE), Fmi2Status::Error);
        assert!(f.messages().contains(
            "fmi2DoStep: a co-simulation function; this instance was instantiated for model exchange"
        ), "{}", f.messages());
        back(f.c, event_mode);
        assert_eq!(
            fmi2SetContinuousStates(f.c, x.as_ptr(), 4),
            Fmi2Status::Error,
            "only in ContinuousTimeMode"
        );
        assert!(
            f.messages()
                .contains("fmi2SetContinuousStates: not allowed in state EventMode"),
            "{}",
            f.messages()
        );
        back(f.c, event_mode);
        let mut info = Fmi2EventInfo {
            new_discrete_states_needed: FMI2_TRUE,
            terminate_simulation: FMI2_TRUE,
            nominals_of_continuous_states_changed: FMI2_TRUE,
            values_of_continuous_states_changed: FMI2_TRUE,
            next_event_time_defined: FMI2_TRUE,
            next_event_time: 1.0,
        };
        assert_eq!(fmi2NewDiscreteStates(f.c, &mut info), Fmi2Status::Ok);
        assert_eq!(
            [
                info.new_discrete_states_needed,
                info.terminate_simulation,
                info.nominals_of_continuous_states_changed,
                info.values_of_continuous_states_changed,
                info.next_event_time_defined
            ],
            [FMI2_FALSE; 5]
        );
        assert_eq!(fmi2EnterContinuousTimeMode(f.c), Fmi2Status::Ok);
        let continuous = save(f.c);
        assert_eq!(
            fmi2NewDiscreteStates(f.c, &mut info),
            Fmi2Status::Error,
            "only in EventMode"
        );
        back(f.c, continuous);
        assert_eq!(fmi2GetEventIndicators(f.c, null_mut(), 0), Fmi2Status::Ok);
        let mut z = [0.0];
        assert_eq!(
            fmi2GetEventIndicators(f.c, z.as_mut_ptr(), 1),
            Fmi2Status::Error
        );
        back(f.c, continuous);
        assert!(
            f.messages()
                .contains("ni is 1; this FMU has 0 event indicators"),
            "{}",
            f.messages()
        );
        assert_eq!(
            fmi2GetDerivatives(f.c, dx.as_mut_ptr(), 3),
            Fmi2Status::Error
        );
        assert!(
            f.messages()
                .contains("fmi2GetDerivatives: nx is 3; this FMU has 4"),
            "{}",
            f.messages()
        );
        back(f.c, continuous);

        // Explicit Euler from the initial state; the derivative variables read the same.
        let h = 1e-5;
        let (mut enter, mut stop) = (FMI2_TRUE, FMI2_TRUE);
        for k in 0..1000 {
            assert_eq!(fmi2SetTime(f.c, k as f64 * h), Fmi2Status::Ok);
            assert_eq!(fmi2SetContinuousStates(f.c, x.as_ptr(), 4), Fmi2Status::Ok);
            assert_eq!(fmi2GetDerivatives(f.c, dx.as_mut_ptr(), 4), Fmi2Status::Ok);
            if k == 0 {
                let der = f.get(&[
                    "der(crankAngle)",
                    "der(crankSpeed)",
                    "der(crankWork)",
                    "der(aeroWork)",
                ]);
                assert_eq!(der, dx);
                let p = f.get(&[
                    "crankTorque",
                    "crankSpeed",
                    "aeroPower",
                    "crankAcceleration",
                ]);
                assert_eq!(dx, [x[1], p[3], p[0] * p[1], p[2]]);
            }
            for i in 0..4 {
                x[i] += h * dx[i];
            }
            assert_eq!(
                fmi2CompletedIntegratorStep(f.c, FMI2_TRUE, &mut enter, &mut stop),
                Fmi2Status::Ok
            );
            assert_eq!((enter, stop), (FMI2_FALSE, FMI2_FALSE));
        }
        assert_eq!(fmi2SetContinuousStates(f.c, x.as_ptr(), 4), Fmi2Status::Ok);
        let v = f.get(&["crankAngle", "crankSpeed", "crankWork", "aeroWork"]);
        assert_eq!(v, x);
        assert!(x[0] > 0.1 && x[1] > 0.0, "the crank turns: {x:?}");
        assert!(x[2] > 0.0 && x[3] > 0.0, "{x:?}");
        let before_nan = save(f.c);
        let nan = [f64::NAN, 0.0, 0.0, 0.0];
        assert_eq!(
            fmi2SetContinuousStates(f.c, nan.as_ptr(), 4),
            Fmi2Status::Error
        );
        assert!(
            f.messages()
                .contains("state 0 (`crankAngle`) must be finite"),
            "{}",
            f.messages()
        );
        back(f.c, before_nan);
        for mut state in [event_mode, continuous, before_nan] {
            assert_eq!(fmi2FreeFMUstate(f.c, &mut state), Fmi2Status::Ok);
        }

        assert_eq!(fmi2EnterEventMode(f.c), Fmi2Status::Ok);
        assert_eq!(fmi2Terminate(f.c), Fmi2Status::Ok);
        assert_eq!(
            fmi2GetContinuousStates(f.c, x.as_mut_ptr(), 4),
            Fmi2Status::Ok,
            "allowed in Terminated"
        );
        assert_eq!(fmi2EnterEventMode(f.c), Fmi2Status::Error);
    }
}

/// Model exchange in prescribed-speed mode: the states still integrate, with the angle's
/// derivative 2 pi f and the speed's 0; the crank-work rate is the required power.
#[test]
fn model_exchange_with_prescribed_speed() {
    let f = Fmu::new_me();
    f.init(&[("crankAngleStart", 0.3)], true);
    let w = std::f64::consts::TAU * 3.5;
    let mut x = [0.0; 4];
    let mut dx = [0.0; 4];
    // SAFETY: live instance; arrays of the lengths passed.
    unsafe {
        assert_eq!(fmi2EnterContinuousTimeMode(f.c), Fmi2Status::Ok);
        assert_eq!(
            fmi2GetContinuousStates(f.c, x.as_mut_ptr(), 4),
            Fmi2Status::Ok
        );
        assert_eq!(x, [0.3, w, 0.0, 0.0]);
        assert_eq!(fmi2GetDerivatives(f.c, dx.as_mut_ptr(), 4), Fmi2Status::Ok);
    }
    let p = f.get(&["crankPower", "aeroPower", "loadTorque"]);
    assert_eq!(dx, [w, 0.0, p[0], p[1]]);
    assert_eq!(p[0], p[2] * w);
}

#[test]
fn model_exchange_states_save_and_restore_but_not_into_co_simulation() {
    let me = Fmu::new_me();
    me.init(&[], false);
    let cs = Fmu::new();
    let mut state: Fmi2FmuState = null_mut();
    // SAFETY: live instances; the state is freed by the instance that made it.
    unsafe {
        assert_eq!(fmi2EnterContinuousTimeMode(me.c), Fmi2Status::Ok);
        assert_eq!(fmi2GetFMUstate(me.c, &mut state), Fmi2Status::Ok);
        let x = [1.0, 2.0, 3.0, 4.0];
        assert_eq!(fmi2SetContinuousStates(me.c, x.as_ptr(), 4), Fmi2Status::Ok);
        assert_eq!(fmi2SetFMUstate(me.c, state), Fmi2Status::Ok);
        let mut y = [0.0; 4];
        assert_eq!(
            fmi2GetContinuousStates(me.c, y.as_mut_ptr(), 4),
            Fmi2Status::Ok
        );
        assert_eq!(y[2..], [0.0, 0.0]);
        assert_eq!(fmi2SetFMUstate(cs.c, state), Fmi2Status::Error);
        assert!(cs.messages().contains(
            "the FMU state is in state ContinuousTimeMode, which a co-simulation instance cannot be in"
        ), "{}", cs.messages());
        assert_eq!(fmi2FreeFMUstate(me.c, &mut state), Fmi2Status::Ok);
    }
}

/// Torsion springs through the C API: crankWork - aeroWork = change of kineticEnergy +
/// potentialEnergy over 1 s torque-driven (stall off, so the right-hand side is smooth), and
/// potentialEnergy holds the torsion energy kt/2 (phi - phi0)^2 of both wings: without it
/// the balance is off by the change of that energy.
#[test]
fn torsion_spring_energy_is_in_potential_energy_and_the_work_balance() {
    let f = Fmu::new();
    let (kt, p0r, p0l) = (0.05, 0.2, -0.1);
    f.init(
        &[
            ("torsionStiffness", kt),
            ("torsionNeutralRight", p0r),
            ("torsionNeutralLeft", p0l),
            ("springStiffness", 100.0),
            ("stallAngleMin", -20.0),
            ("stallAngleMax", 20.0),
        ],
        false,
    );
    let names = [
        "crankWork",
        "aeroWork",
        "kineticEnergy",
        "potentialEnergy",
        "flapAngleRight",
        "flapAngleLeft",
    ];
    let torsion = |v: &[f64]| 0.5 * kt * ((v[4] - p0r).powi(2) + (v[5] - p0l).powi(2));
    let v0 = f.get(&names);
    f.run(0.0, 1000, 1e-3, torque);
    let v1 = f.get(&names);
    let work = (v1[0] - v0[0]) - (v1[1] - v0[1]);
    let d_energy = (v1[2] + v1[3]) - (v0[2] + v0[3]);
    assert!(v1[0] > 0.5, "crank work {}", v1[0]);
    assert!(
        (work - d_energy).abs() < 1e-6,
        "W - dE = {:e} J",
        work - d_energy
    );
    let d_torsion = torsion(&v1) - torsion(&v0);
    assert!(d_torsion.abs() > 1e-3, "torsion energy change {d_torsion}");
}
