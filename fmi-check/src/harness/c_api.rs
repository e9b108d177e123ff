//! The C-API checks every FMU must pass, through the exported functions of [`Hosted`]: what
//! fmi2Instantiate refuses, calls in the wrong state or with bad arguments (fmi2Error with
//! the reason logged, FMI 2.0.4 sections 2.1.3, 3.2.3 and 4.2.4), the model-exchange state
//! machine, FMU states, reset, parallel instances and random call sequences.

use std::ffi::{c_char, CString};
use std::ptr::{null, null_mut};

use super::host::Captured;
use super::hosted::Hosted;
use super::Fixture;
use crate::hostile::{Op, Session};
use fmi_export::exports::*;
use fmi_export::instance::{table, Instance};
use fmi_export::model::Model;
use fmi_export::types::*;
use fmi_export::variables::Access;

/// NULL callbacks, a NULL logger, a wrong GUID and an unknown fmuType are refused (a NULL
/// component), the last two with the reason logged.
pub fn check_instantiate<M: Model>(_: &Fixture) {
    let name = CString::new("x").unwrap();
    let g = CString::new(fmi_export::guid::<M>()).unwrap();
    let cb = Fmi2CallbackFunctions {
        logger: None,
        allocate_memory: None,
        free_memory: None,
        step_finished: None,
        component_environment: null_mut(),
    };
    // SAFETY: valid strings; the NULL callbacks and the NULL logger are what is tested.
    unsafe {
        assert!(fmi2Instantiate::<M>(name.as_ptr(), 1, g.as_ptr(), null(), null(), 0, 0).is_null());
        assert!(fmi2Instantiate::<M>(name.as_ptr(), 1, g.as_ptr(), null(), &cb, 0, 0).is_null());
    }
    let Err(log) = Hosted::<M>::instantiate(1, "{00000000-0000-0000-0000-000000000000}") else {
        panic!("a wrong GUID is accepted")
    };
    let first = &log.entries()[0].message;
    assert!(first.contains("does not match this FMU's GUID"), "{first}");
    assert!(
        log.messages().contains(&fmi_export::guid::<M>()),
        "{}",
        log.messages()
    );
    let Err(log) = Hosted::<M>::instantiate(2, &fmi_export::guid::<M>()) else {
        panic!("fmuType 2 is accepted")
    };
    assert!(log.entries()[0]
        .message
        .contains("fmuType 2 is neither fmi2ModelExchange (0) nor fmi2CoSimulation (1)"));
}

/// Calls in the wrong state, bad value references, NULL arrays and unknown log categories
/// return fmi2Error and log why; every fmi2Error puts the instance in the error state,
/// which fmi2Reset leaves.
pub fn check_wrong_calls<M: Model>(f: &Fixture) {
    let s = Hosted::<M>::co_simulation();
    let has = |text: &str| {
        let m = s.messages();
        assert!(m.contains(text), "`{text}` not logged:\n{m}");
    };
    let reenter = || {
        assert_eq!(s.reset(), Fmi2Status::Ok);
        assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    };
    assert_eq!(s.step(0.0, 1e-3), Fmi2Status::Error);
    has("fmi2DoStep: not allowed in state Instantiated; allowed in: StepComplete");
    assert_eq!(
        s.enter_initialization_mode(),
        Fmi2Status::Error,
        "refused in state Error"
    );
    has("fmi2EnterInitializationMode: not allowed in state Error; allowed in: Instantiated");
    assert_eq!(
        s.terminate(),
        Fmi2Status::Error,
        "not allowed in state Error"
    );
    assert_eq!(s.reset(), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    let real = f.ranges[1];
    let mut x = 0.0;
    for bad in [99, 999] {
        // SAFETY: live instance; one value reference and one value.
        assert_eq!(
            unsafe { fmi2GetReal::<M>(s.c, &bad, 1, &mut x) },
            Fmi2Status::Error
        );
        has(&format!(
            "fmi2GetReal: value reference {bad} is not a Real variable; valid references are {real}"
        ));
        reenter();
    }
    // SAFETY: live instance; the NULL array is what is tested.
    assert_eq!(
        unsafe { fmi2GetReal::<M>(s.c, null(), 1, &mut x) },
        Fmi2Status::Error
    );
    has("vr[] is NULL");
    reenter();
    let output = table::<M>()
        .0
        .iter()
        .find(|v| matches!(v.access, Access::RealOutput { .. }))
        .expect("an output");
    assert_eq!(
        s.set_real(output.name, 1.0),
        Fmi2Status::Error,
        "an output cannot be set"
    );
    reenter();
    assert_eq!(
        s.terminate(),
        Fmi2Status::Error,
        "terminate is refused, not crashing, in InitializationMode"
    );
    reenter();
    // SAFETY: live instance; the wrong calls are what is tested.
    unsafe {
        assert_eq!(fmi2EnterEventMode::<M>(s.c), Fmi2Status::Error);
        has("fmi2EnterEventMode: a model-exchange function; this instance was instantiated for co-simulation");
        reenter();
        assert_eq!(fmi2CancelStep::<M>(s.c), Fmi2Status::Error);
        reenter();
        let cat = CString::new("logBogus").unwrap();
        let cats = [cat.as_ptr()];
        assert_eq!(
            fmi2SetDebugLogging::<M>(s.c, FMI2_TRUE, 1, cats.as_ptr()),
            Fmi2Status::Error
        );
        has("unknown log category `logBogus`");
        assert_eq!(fmi2DoStep::<M>(null_mut(), 0.0, 1.0, 0), Fmi2Status::Error);
        fmi2FreeInstance::<M>(null_mut());
    }
}

/// The model-exchange calls answer in their states and refuse elsewhere with a message;
/// after each refused call fmi2SetFMUstate goes back to the state saved before it. The state
/// and derivative variables read what fmi2GetContinuousStates and fmi2GetDerivatives give.
pub fn check_model_exchange<M: Model>(f: &Fixture) {
    let s = Hosted::<M>::model_exchange();
    let has = |text: &str| {
        let m = s.messages();
        assert!(m.contains(text), "`{text}` not logged:\n{m}");
    };
    let n = f.states.len();
    let (mut x, mut dx) = (vec![0.0; n], vec![0.0; n]);
    // SAFETY: live instance; arrays of the lengths passed; the bad calls are what is tested.
    unsafe {
        assert_eq!(fmi2SetTime::<M>(s.c, 0.0), Fmi2Status::Error);
        has("fmi2SetTime: not allowed in state Instantiated; allowed in: EventMode, ContinuousTimeMode");
        assert_eq!(s.enter_initialization_mode(), Fmi2Status::Error);
        assert_eq!(s.reset(), Fmi2Status::Ok);
        s.init(&[]);
        let event_mode = s.save();
        assert_eq!(s.step(0.0, 1e-3), Fmi2Status::Error);
        has("fmi2DoStep: a co-simulation function; this instance was instantiated for model exchange");
        assert_eq!(s.restore(&event_mode), Fmi2Status::Ok);
        assert_eq!(
            fmi2GetContinuousStates::<M>(s.c, x.as_mut_ptr(), n),
            Fmi2Status::Ok
        );
        assert_eq!(
            fmi2SetContinuousStates::<M>(s.c, x.as_ptr(), n),
            Fmi2Status::Error,
            "only in ContinuousTimeMode"
        );
        has("fmi2SetContinuousStates: not allowed in state EventMode");
        assert_eq!(s.restore(&event_mode), Fmi2Status::Ok);
        let mut info = Fmi2EventInfo {
            new_discrete_states_needed: FMI2_TRUE,
            terminate_simulation: FMI2_TRUE,
            nominals_of_continuous_states_changed: FMI2_TRUE,
            values_of_continuous_states_changed: FMI2_TRUE,
            next_event_time_defined: FMI2_TRUE,
            next_event_time: 1.0,
        };
        assert_eq!(fmi2NewDiscreteStates::<M>(s.c, &mut info), Fmi2Status::Ok);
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
        assert_eq!(fmi2EnterContinuousTimeMode::<M>(s.c), Fmi2Status::Ok);
        let continuous = s.save();
        assert_eq!(
            fmi2NewDiscreteStates::<M>(s.c, &mut info),
            Fmi2Status::Error,
            "only in EventMode"
        );
        assert_eq!(s.restore(&continuous), Fmi2Status::Ok);
        assert_eq!(
            fmi2GetEventIndicators::<M>(s.c, null_mut(), 0),
            Fmi2Status::Ok
        );
        let mut z = [0.0];
        assert_eq!(
            fmi2GetEventIndicators::<M>(s.c, z.as_mut_ptr(), 1),
            Fmi2Status::Error
        );
        has("ni is 1; this FMU has 0 event indicators");
        assert_eq!(s.restore(&continuous), Fmi2Status::Ok);
        assert_eq!(
            fmi2GetDerivatives::<M>(s.c, dx.as_mut_ptr(), n - 1),
            Fmi2Status::Error
        );
        has(&format!(
            "fmi2GetDerivatives: nx is {}; this FMU has {n}",
            n - 1
        ));
        assert_eq!(s.restore(&continuous), Fmi2Status::Ok);

        assert_eq!(fmi2SetTime::<M>(s.c, 0.0), Fmi2Status::Ok);
        assert_eq!(
            fmi2SetContinuousStates::<M>(s.c, x.as_ptr(), n),
            Fmi2Status::Ok
        );
        assert_eq!(
            fmi2GetDerivatives::<M>(s.c, dx.as_mut_ptr(), n),
            Fmi2Status::Ok
        );
        let der: Vec<String> = f.states.iter().map(|s| format!("der({s})")).collect();
        let der: Vec<&str> = der.iter().map(String::as_str).collect();
        assert_eq!(s.get(&der), dx, "the derivative variables");
        let (mut enter, mut stop) = (FMI2_TRUE, FMI2_TRUE);
        assert_eq!(
            fmi2CompletedIntegratorStep::<M>(s.c, FMI2_TRUE, &mut enter, &mut stop),
            Fmi2Status::Ok
        );
        assert_eq!((enter, stop), (FMI2_FALSE, FMI2_FALSE));
        for (i, xi) in x.iter_mut().enumerate() {
            *xi += 1e-3 * (1.0 + i as f64) * dx[i];
        }
        assert_eq!(
            fmi2SetContinuousStates::<M>(s.c, x.as_ptr(), n),
            Fmi2Status::Ok
        );
        assert_eq!(s.get(f.states), x, "the state variables");
        let before_nan = s.save();
        let mut nan = x.clone();
        nan[0] = f64::NAN;
        assert_eq!(
            fmi2SetContinuousStates::<M>(s.c, nan.as_ptr(), n),
            Fmi2Status::Error
        );
        has(&format!("state 0 (`{}`) must be finite", f.states[0]));
        assert_eq!(s.restore(&before_nan), Fmi2Status::Ok);
        for state in [event_mode, continuous, before_nan] {
            s.free_state(state);
        }
        assert_eq!(fmi2EnterEventMode::<M>(s.c), Fmi2Status::Ok);
        assert_eq!(s.terminate(), Fmi2Status::Ok);
        assert_eq!(
            fmi2GetContinuousStates::<M>(s.c, x.as_mut_ptr(), n),
            Fmi2Status::Ok,
            "allowed in Terminated"
        );
        assert_eq!(fmi2EnterEventMode::<M>(s.c), Fmi2Status::Error);
    }
}

/// Every Real output, for runs that record all of them.
fn outputs<M: Model>() -> Vec<&'static str> {
    table::<M>()
        .0
        .iter()
        .filter(|v| matches!(v.access, Access::RealOutput { .. }))
        .map(|v| v.name)
        .collect()
}

/// A saved state replays bit-identically, also after serialising and deserialising it; a
/// corrupted blob is refused; a model-exchange state restores there but not into a
/// co-simulation instance.
pub fn check_fmu_states<M: Model>(f: &Fixture) {
    let h = M::DEFAULT_EXPERIMENT.2;
    let names = outputs::<M>();
    let s = Hosted::<M>::co_simulation();
    s.init(f.parameters);
    s.run(0.0, 50, h, f.inputs, &names);
    let state = s.save();
    let t = 50.0 * h;
    let first = s.run(t, 50, h, f.inputs, &names);
    assert_eq!(s.restore(&state), Fmi2Status::Ok);
    assert_eq!(first, s.run(t, 50, h, f.inputs, &names));
    let mut size = 0;
    // SAFETY: live instance, states it saved, buffers of the sizes passed.
    unsafe {
        assert_eq!(
            fmi2SerializedFMUstateSize::<M>(s.c, state.ptr(), &mut size),
            Fmi2Status::Ok
        );
        let mut blob = vec![0 as c_char; size];
        assert_eq!(
            fmi2SerializeFMUstate::<M>(s.c, state.ptr(), blob.as_mut_ptr(), size),
            Fmi2Status::Ok
        );
        s.free_state(state);
        let mut restored: Fmi2FmuState = null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate::<M>(s.c, blob.as_ptr(), size, &mut restored),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2SetFMUstate::<M>(s.c, restored), Fmi2Status::Ok);
        assert_eq!(first, s.run(t, 50, h, f.inputs, &names));
        blob[size / 2] ^= 1;
        let mut bad: Fmi2FmuState = null_mut();
        assert_eq!(
            fmi2DeSerializeFMUstate::<M>(s.c, blob.as_ptr(), size, &mut bad),
            Fmi2Status::Error
        );
        assert!(s.messages().contains("corrupted"), "{}", s.messages());
        assert_eq!(fmi2FreeFMUstate::<M>(s.c, &mut restored), Fmi2Status::Ok);
        assert!(restored.is_null());
    }

    let me = Hosted::<M>::model_exchange();
    me.init(&[]);
    let cs = Hosted::<M>::co_simulation();
    let n = f.states.len();
    // SAFETY: live instances; arrays of the length passed; the state is freed by the
    // instance that made it.
    unsafe {
        assert_eq!(fmi2EnterContinuousTimeMode::<M>(me.c), Fmi2Status::Ok);
        let mut x0 = vec![0.0; n];
        assert_eq!(
            fmi2GetContinuousStates::<M>(me.c, x0.as_mut_ptr(), n),
            Fmi2Status::Ok
        );
        let state = me.save();
        let moved: Vec<f64> = x0.iter().map(|x| 0.5 * x + 0.25).collect();
        assert_eq!(
            fmi2SetContinuousStates::<M>(me.c, moved.as_ptr(), n),
            Fmi2Status::Ok
        );
        assert_eq!(me.restore(&state), Fmi2Status::Ok);
        let mut y = vec![0.0; n];
        assert_eq!(
            fmi2GetContinuousStates::<M>(me.c, y.as_mut_ptr(), n),
            Fmi2Status::Ok
        );
        assert_eq!(y, x0);
        assert_eq!(cs.restore(&state), Fmi2Status::Error);
        assert!(cs.messages().contains(
            "the FMU state is in state ContinuousTimeMode, which a co-simulation instance cannot be in"
        ), "{}", cs.messages());
        me.free_state(state);
    }
}

/// fmi2Terminate and fmi2Reset, then the same run again, give the same bits.
pub fn check_reset_reruns<M: Model>(f: &Fixture) {
    let h = M::DEFAULT_EXPERIMENT.2;
    let names = outputs::<M>();
    let s = Hosted::<M>::co_simulation();
    s.init(f.parameters);
    let first = s.run(0.0, 100, h, f.inputs, &names);
    assert_eq!(s.terminate(), Fmi2Status::Ok);
    assert_eq!(s.reset(), Fmi2Status::Ok);
    s.init(f.parameters);
    assert_eq!(first, s.run(0.0, 100, h, f.inputs, &names));
}

/// Instances in parallel threads give what each gives alone (and the fixture's three
/// parameter values give three different runs).
pub fn check_threads<M: Model>(f: &Fixture) {
    let (parameters, inputs, (name, values)) = (f.parameters, f.inputs, f.vary);
    let solo = move |x: f64| {
        let s = Hosted::<M>::co_simulation();
        let mut reals = parameters.to_vec();
        reals.push((name, x));
        s.init(&reals);
        s.run(0.0, 100, M::DEFAULT_EXPERIMENT.2, inputs, &outputs::<M>())
    };
    let expected: Vec<_> = values.iter().map(|&x| solo(x)).collect();
    let handles: Vec<_> = values
        .iter()
        .map(|&x| std::thread::spawn(move || solo(x)))
        .collect();
    let got: Vec<_> = handles.into_iter().map(|h| h.join().unwrap()).collect();
    assert_eq!(expected, got);
    assert_ne!(expected[0], expected[2], "{name} changes the run");
}

/// A blob carrying a NaN input with a recomputed checksum is refused by content, by
/// fmi2DeSerializeFMUstate as by fmi2SetFMUstate, naming the input.
pub fn check_bad_blobs<M: Model>(_: &Fixture) {
    use fmi_export::serialize::{decode, encode};
    let Some(input) = table::<M>().inputs().first().map(|v| v.name) else {
        return;
    };
    let mut i = Instance::<M>::new("bad", Box::new(Captured::default()), false);
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    let mut core = i.core().clone();
    core.inputs[0] = f64::NAN;
    let why = format!("input `{input}` must be finite");
    let e = decode::<M>(&encode(&core)).unwrap_err();
    assert!(e.contains(&why), "{e}");
    let e = i.restore(&core).unwrap_err();
    assert!(e.message.contains(&why), "{}", e.message);
}

/// Random call sequences, legal and illegal, in both interfaces: every call answers as the
/// FMI 2.0.4 state tables say ([`crate::hostile`]).
pub fn check_random_sequences<M: Model>(f: &Fixture) {
    use proptest::prelude::*;
    use proptest::test_runner::{Config, TestRunner};
    let mut runner = TestRunner::new(Config {
        cases: f.sequences,
        ..Config::default()
    });
    let sequences = (
        proptest::collection::vec(any::<u32>(), 1..40),
        any::<bool>(),
    );
    let r = runner.run(&sequences, |(codes, me)| {
        let ops: Vec<Op> = codes.into_iter().map(Op::from_code).collect();
        let kind = if me {
            Fmi2Type::ModelExchange
        } else {
            Fmi2Type::CoSimulation
        };
        let r = Session::<M>::new(kind).run(&ops);
        prop_assert!(r.is_ok(), "{:?}\n{:?}", r.err(), ops);
        Ok(())
    });
    if let Err(e) = r {
        panic!("{e}");
    }
}
