//! Issue 25's reproducers, in every FMU: the FMI 3.0 state machine as the standard reads
//! (FMI 3.0.2), where the FMUs once followed FMI 2.0's, and the stop time in both standards.
//! Each check states the sentence it holds the FMU to.

use super::hosted::vr;
use super::hosted3::Hosted3;
use super::{Fixture, Hosted};
use fmi_export::exports3::*;
use fmi_export::model::{Model, States};
use fmi_export::types::Fmi2Status;
use fmi_export::types3::*;

/// Every check of this module, in turn.
pub fn check_as_the_standard_reads<M: Model>(f: &Fixture) {
    type Check = fn(&Fixture);
    let checks: &[(&str, Check)] = &[
        (
            "FMI 3.0 fmi3SetFloat64 of the continuous-time states",
            check_set_states3::<M>,
        ),
        (
            "FMI 2.0 fmi2SetReal of the continuous-time states",
            check_set_states2::<M>,
        ),
        (
            "FMI 3.0 a discarded step, then a shorter one",
            check_retry_after_discard3::<M>,
        ),
        ("FMI 3.0 stopTime", check_stop_time3::<M>),
        ("FMI 2.0 stopTime", check_stop_time2::<M>),
        (
            "FMI 3.0 fmi3GetNumberOf* in model exchange only",
            check_get_number_of3::<M>,
        ),
        ("FMI 3.0 fmi3SetTime", check_set_time3::<M>),
        (
            "FMI 3.0 no get in Configuration Mode",
            check_configuration_gets3::<M>,
        ),
    ];
    for (name, check) in checks {
        eprintln!("{}: {name}", M::MODEL_IDENTIFIER);
        check(f);
    }
}

/// The value references of the continuous states, in state order.
fn state_vrs<M: Model>() -> Vec<u32> {
    let t = fmi_export::instance::table::<M>();
    t.state_names().iter().map(|n| vr::<M>(n)).collect()
}

/// The Real outputs that are not states (what the states and inputs determine).
fn other_outputs<M: Model>() -> Vec<u32> {
    let t = fmi_export::instance::table::<M>();
    let states = t.state_names();
    t.0.iter()
        .filter(|v| {
            matches!(v.access, fmi_export::variables::Access::RealOutput { .. })
                && !states.contains(&v.name)
        })
        .map(|v| v.vr)
        .collect()
}

/// The fixture's parameters set, then fmi3EnterInitializationMode from t = 0 with this
/// tolerance and stop time, and fmi3ExitInitializationMode (each must succeed).
fn init3<M: Model>(s: &Hosted3<M>, f: &Fixture, tolerance: Option<f64>, stop: Option<f64>) {
    for (n, x) in f.parameters {
        assert_eq!(s.set_real(n, *x), Fmi3Status::Ok, "{n}: {}", s.messages());
    }
    let flag = |d: bool| if d { FMI3_TRUE } else { FMI3_FALSE };
    // SAFETY: live instance.
    let st = unsafe {
        fmi3EnterInitializationMode::<M>(
            s.c,
            flag(tolerance.is_some()),
            tolerance.unwrap_or(0.0),
            0.0,
            flag(stop.is_some()),
            stop.unwrap_or(0.0),
        )
    };
    assert_eq!(st, Fmi3Status::Ok, "{}", s.messages());
    assert_eq!(
        s.exit_initialization_mode(),
        Fmi3Status::Ok,
        "{}",
        s.messages()
    );
}

fn bits(v: &[f64]) -> Vec<u64> {
    v.iter().map(|x| x.to_bits()).collect()
}

/// fmi3GetContinuousStates, fmi3GetContinuousStateDerivatives and the other outputs.
fn me_view3<M: Model>(s: &Hosted3<M>) -> (Vec<u64>, Vec<u64>, Vec<u64>) {
    let nx = M::States::LEN;
    let (mut x, mut dx) = (vec![0.0; nx], vec![0.0; nx]);
    // SAFETY: live instance; arrays of nx elements.
    unsafe {
        assert_eq!(
            fmi3GetContinuousStates::<M>(s.c, x.as_mut_ptr(), nx),
            Fmi3Status::Ok,
            "{}",
            s.messages()
        );
        assert_eq!(
            fmi3GetContinuousStateDerivatives::<M>(s.c, dx.as_mut_ptr(), nx),
            Fmi3Status::Ok,
            "{}",
            s.messages()
        );
    }
    let (st, y) = s.get_vrs(&other_outputs::<M>());
    assert_eq!(st, Fmi3Status::Ok, "{}", s.messages());
    (bits(&x), bits(&dx), bits(&y))
}

/// Finding 1. FMI 3.0 section 3.2.1 (Continuous-Time Mode): fmi3Set{VariableType} "only for
/// variables with causality = input and variability = continuous, and continuous-time
/// states"; section 2.3.5 (Event Mode): "... and continuous-time states with reinit =
/// false". Setting the states one by one is setting them with fmi3SetContinuousStates. Not
/// in Initialization Mode (2.3.3: initial = exact only; the states are calculated), not in
/// co-simulation's Step Mode (4.2.1: inputs and tunable parameters).
pub fn check_set_states3<M: Model>(f: &Fixture) {
    let vrs = state_vrs::<M>();
    let nx = vrs.len();
    let moved = |x: &[f64]| -> Vec<f64> {
        x.iter()
            .enumerate()
            .map(|(i, v)| v - 0.01 * (i + 1) as f64)
            .collect()
    };
    // Event Mode, right after fmi3ExitInitializationMode (the reproducer: one state).
    let a = Hosted3::<M>::model_exchange();
    a.init(f.parameters);
    let mut x0 = vec![0.0; nx];
    // SAFETY: live instance; an array of nx elements.
    let st = unsafe { fmi3GetContinuousStates::<M>(a.c, x0.as_mut_ptr(), nx) };
    assert_eq!(st, Fmi3Status::Ok, "{}", a.messages());
    // Away from the ends of a clamped output (stateOfCharge starts at 1).
    let x1 = moved(&x0);
    // SAFETY: live instance; one reference and one value.
    let st = unsafe { fmi3SetFloat64::<M>(a.c, &vrs[0], 1, &x1[0], 1) };
    assert_eq!(st, Fmi3Status::Ok, "Event Mode: {}", a.messages());
    let mut x = vec![0.0; nx];
    // SAFETY: live instance; an array of nx elements.
    let st = unsafe { fmi3GetContinuousStates::<M>(a.c, x.as_mut_ptr(), nx) };
    assert_eq!(st, Fmi3Status::Ok, "{}", a.messages());
    assert_eq!(
        x[0].to_bits(),
        x1[0].to_bits(),
        "the state set in Event Mode"
    );
    assert_eq!(bits(&x[1..]), bits(&x0[1..]), "the other states unchanged");
    // Continuous-Time Mode: every state through fmi3SetFloat64 against fmi3SetContinuousStates.
    let b = Hosted3::<M>::model_exchange();
    b.init(f.parameters);
    let u = (f.inputs)(0.02);
    for s in [&a, &b] {
        // SAFETY: live instance.
        assert_eq!(
            unsafe { fmi3EnterContinuousTimeMode::<M>(s.c) },
            Fmi3Status::Ok
        );
        // SAFETY: live instance.
        assert_eq!(unsafe { fmi3SetTime::<M>(s.c, 0.02) }, Fmi3Status::Ok);
        assert_eq!(s.set_inputs(&u), Fmi3Status::Ok);
    }
    // SAFETY: live instances; arrays of nx elements.
    unsafe {
        assert_eq!(
            fmi3SetFloat64::<M>(a.c, vrs.as_ptr(), nx, x1.as_ptr(), nx),
            Fmi3Status::Ok,
            "Continuous-Time Mode: {}",
            a.messages()
        );
        assert_eq!(
            fmi3SetContinuousStates::<M>(b.c, x1.as_ptr(), nx),
            Fmi3Status::Ok
        );
    }
    assert_eq!(
        me_view3(&a),
        me_view3(&b),
        "fmi3SetFloat64 of the states is fmi3SetContinuousStates"
    );
    // A non-finite state is refused as fmi3SetContinuousStates refuses it.
    // SAFETY: live instance; one reference and one value.
    let st = unsafe { fmi3SetFloat64::<M>(a.c, &vrs[0], 1, &f64::NAN, 1) };
    assert_eq!(st, Fmi3Status::Error);
    assert!(
        a.last_message().contains("must be finite, got NaN"),
        "{}",
        a.messages()
    );

    // Refused where the standard does not list the states: Initialization Mode, Step Mode.
    let init = Hosted3::<M>::model_exchange();
    assert_eq!(init.enter_initialization_mode(), Fmi3Status::Ok);
    let cs = Hosted3::<M>::co_simulation();
    cs.init(f.parameters);
    for (s, state) in [(&init, "InitializationMode"), (&cs, "StepMode")] {
        // SAFETY: live instance; one reference and one value.
        let st = unsafe { fmi3SetFloat64::<M>(s.c, &vrs[0], 1, &1.0, 1) };
        assert_eq!(st, Fmi3Status::Error, "{state}");
        let m = s.last_message();
        assert!(
            m.contains("is a continuous-time state")
                && m.contains("sections 2.3.5 and 3.2.1")
                && m.contains(&format!("not in state {state}")),
            "{m}"
        );
    }
}

/// FMI 2.0.4 section 3.2.3, the table's condition 5 for fmi2SetReal in Continuous-Time
/// Mode: "for a variable with causality = "input" and variability = "continuous", and for a
/// continuous-time state variable" (a clarification of FMI 2.0.1); Event Mode's condition 4
/// ("causality = "input", or (causality = "parameter" and variability = "tunable")") does not
/// include the states.
pub fn check_set_states2<M: Model>(f: &Fixture) {
    use fmi_export::exports::*;
    let vrs = state_vrs::<M>();
    let nx = vrs.len();
    let a = Hosted::<M>::model_exchange();
    a.init(f.parameters);
    // Event Mode: refused.
    // SAFETY: live instance; one reference and one value.
    let st = unsafe { fmi2SetReal::<M>(a.c, &vrs[0], 1, &1.0) };
    assert_eq!(st, Fmi2Status::Error);
    assert!(
        a.messages()
            .contains("fmi2SetReal sets it in ContinuousTimeMode of model exchange only"),
        "{}",
        a.messages()
    );
    assert_eq!(a.reset(), Fmi2Status::Ok);
    let b = Hosted::<M>::model_exchange();
    for s in [&a, &b] {
        s.init(f.parameters);
        // SAFETY: live instance.
        assert_eq!(
            unsafe { fmi2EnterContinuousTimeMode::<M>(s.c) },
            Fmi2Status::Ok
        );
    }
    let mut x = vec![0.0; nx];
    // SAFETY: live instances; arrays of nx elements.
    unsafe {
        assert_eq!(
            fmi2GetContinuousStates::<M>(a.c, x.as_mut_ptr(), nx),
            Fmi2Status::Ok
        );
        x.iter_mut().for_each(|v| *v += 0.01);
        assert_eq!(
            fmi2SetReal::<M>(a.c, vrs.as_ptr(), nx, x.as_ptr()),
            Fmi2Status::Ok,
            "{}",
            a.messages()
        );
        assert_eq!(
            fmi2SetContinuousStates::<M>(b.c, x.as_ptr(), nx),
            Fmi2Status::Ok
        );
        let (mut da, mut db) = (vec![0.0; nx], vec![1.0; nx]);
        assert_eq!(
            fmi2GetDerivatives::<M>(a.c, da.as_mut_ptr(), nx),
            Fmi2Status::Ok
        );
        assert_eq!(
            fmi2GetDerivatives::<M>(b.c, db.as_mut_ptr(), nx),
            Fmi2Status::Ok
        );
        assert_eq!(bits(&da), bits(&db), "fmi2SetReal of the states");
    }
}

/// Finding 2. FMI 3.0 section 2.2.3, fmi3Discard: "The call was not successful and the FMU is
/// in the same state as before the call ... Advanced importers may try alternative
/// approaches to continue the simulation by calling the function with different
/// arguments"; section 4.2.1, fmi3DoStep: "the function can return with fmi3Discard, if the
/// FMU is in the same state as before the call". FMI 3.0 has no StepDiscarded state: after a
/// discarded step the FMU is in Step Mode at the time before the call, and a shorter step
/// from there gives what it gives without the discarded attempt, bit for bit. FMI 2.0 keeps
/// its StepFailed state.
pub fn check_retry_after_discard3<M: Model>(f: &Fixture) {
    let names = super::fmi3::real_outputs::<M>();
    let h = 1e-3;
    // A step of 1e9 s that the work budget cannot make; at the default tolerance, or (an FMU
    // whose default tolerance makes it) at a tolerance of 1e-18, where 1 ms steps still work.
    let mut discarded = false;
    for tolerance in [None, Some(1e-18)] {
        let plain = Hosted3::<M>::co_simulation();
        init3(&plain, f, tolerance, None);
        let retried = Hosted3::<M>::co_simulation();
        init3(&retried, f, tolerance, None);
        let (mut t, mut reached) = (0.0f64, 0.0f64);
        for k in 0..30 {
            let u = (f.inputs)(t);
            assert_eq!(plain.set_inputs(&u), Fmi3Status::Ok);
            assert_eq!(retried.set_inputs(&u), Fmi3Status::Ok);
            if k == 10 {
                let (st, last) = retried.step(t, 1e9);
                if st == Fmi3Status::Ok {
                    break;
                }
                discarded = true;
                assert_eq!(st, Fmi3Status::Discard, "{}", retried.messages());
                assert_eq!(
                    last.to_bits(),
                    reached.to_bits(),
                    "lastSuccessfulTime: still where the last step ended"
                );
                assert!(
                    retried
                        .last_message()
                        .contains("the FMU stays in StepMode at t = ")
                        && retried.last_message().contains("section 2.2.3"),
                    "{}",
                    retried.messages()
                );
            }
            assert_eq!(plain.step(t, h).0, Fmi3Status::Ok, "{}", plain.messages());
            let (st, last) = retried.step(t, h);
            assert_eq!(st, Fmi3Status::Ok, "step {k}: {}", retried.messages());
            reached = last;
            t += h;
            assert_eq!(
                bits(&plain.get(&names)),
                bits(&retried.get(&names)),
                "step {k}: as if the discarded step had not been tried"
            );
        }
        if discarded {
            break;
        }
    }
    assert!(discarded, "no tolerance made a step of 1e9 s discard");
    // The reproducer: tolerance 1e-300 discards a step; the next fmi3DoStep is a
    // call of Step Mode (it may discard again, it is not refused).
    let tight = Hosted3::<M>::co_simulation();
    init3(&tight, f, Some(1e-300), None);
    let (first, _) = tight.step(0.0, 1e-4);
    let (second, _) = tight.step(0.0, 0.01);
    assert!(
        first == Fmi3Status::Discard && second == Fmi3Status::Discard,
        "tolerance 1e-300: {first:?}, then {second:?}: {}",
        tight.messages()
    );
    assert!(
        !tight.messages().contains("not allowed in state"),
        "{}",
        tight.messages()
    );
    assert_eq!(tight.terminate(), Fmi3Status::Ok, "still in Step Mode");

    // FMI 2.0 keeps its rule: after fmi2Discard only the status queries, the getters,
    // fmi2Terminate, fmi2Reset and the FMU-state functions (FMI 2.0.4 section 4.2.4).
    let two = Hosted::<M>::co_simulation();
    // SAFETY: live instance.
    let st =
        unsafe { fmi_export::exports::fmi2SetupExperiment::<M>(two.c, 1, 1e-300, 0.0, 0, 0.0) };
    assert_eq!(st, Fmi2Status::Ok);
    assert_eq!(two.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(two.exit_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(
        two.step(0.0, 1e-4),
        Fmi2Status::Discard,
        "{}",
        two.messages()
    );
    assert_eq!(two.step(0.0, h), Fmi2Status::Error);
    assert!(
        two.messages()
            .contains("fmi2DoStep: not allowed in state StepFailed"),
        "{}",
        two.messages()
    );
}

/// Finding 3, FMI 3.0. Section 2.3.2, fmi3EnterInitializationMode: "If the environment tries
/// to compute past stopTime, the FMU has to return fmi3Error". The last step may end at
/// stopTime within the rounding of the host's summed time (as the Reference FMUs allow, with
/// their tolerance; OMSimulator sums 1 ms steps).
pub fn check_stop_time3<M: Model>(f: &Fixture) {
    let init_stop = |s: &Hosted3<M>, stop: f64| init3(s, f, None, Some(stop));
    // The reproducer: stopTime 0.904204, a step to 1.77772.
    let s = Hosted3::<M>::co_simulation();
    init_stop(&s, 0.904204);
    assert_eq!(s.step(0.0, 1.77772).0, Fmi3Status::Error);
    let m = s.last_message();
    assert!(
        m.contains("ends at 1.77772 s, past the stopTime 0.904204 s")
            && m.contains("FMI 3.0 section 2.3.2"),
        "{m}"
    );
    assert_eq!(
        s.terminate(),
        Fmi3Status::Error,
        "an error ends in Terminated"
    );
    // A host summing its steps: 0.1 + 0.1 + 0.1 = 0.30000000000000004 ends at stopTime 0.3;
    // the step after it is past.
    let s = Hosted3::<M>::co_simulation();
    init_stop(&s, 0.3);
    let mut t = 0.0;
    for _ in 0..3 {
        assert_eq!(s.step(t, 0.1).0, Fmi3Status::Ok, "{}", s.messages());
        t += 0.1;
    }
    assert!(t > 0.3);
    assert_eq!(s.step(t, 0.1).0, Fmi3Status::Error);
    // 1 ms steps summed to stopTime 0.1 (OMSimulator's way); 1e-3 past it is refused.
    let s = Hosted3::<M>::co_simulation();
    init_stop(&s, 0.1);
    let mut t = 0.0;
    for k in 0..100 {
        assert_eq!(
            s.step(t, 1e-3).0,
            Fmi3Status::Ok,
            "step {k}: {}",
            s.messages()
        );
        t += 1e-3;
    }
    assert_eq!(s.step(t, 1e-3).0, Fmi3Status::Error);
    // Without a stop time, nothing is refused.
    let s = Hosted3::<M>::co_simulation();
    s.init(f.parameters);
    assert_eq!(s.step(0.0, 0.2).0, Fmi3Status::Ok, "{}", s.messages());
}

/// Finding 3, FMI 2.0. FMI 2.0.4 section 2.1.6, fmi2SetupExperiment: "If stopTimeDefined =
/// fmi2True, then stopTime is the defined final value of the independent variable ... and if
/// the environment tries to compute past stopTime the FMU has to return fmi2Status =
/// fmi2Error." The issue's reproducer: stopTime 0.1, 200 steps of 1 ms.
pub fn check_stop_time2<M: Model>(f: &Fixture) {
    let s = Hosted::<M>::co_simulation();
    for (n, x) in f.parameters {
        assert_eq!(s.set_real(n, *x), Fmi2Status::Ok);
    }
    // SAFETY: live instance.
    let st = unsafe { fmi_export::exports::fmi2SetupExperiment::<M>(s.c, 0, 0.0, 0.0, 1, 0.1) };
    assert_eq!(st, Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Ok);
    let mut t = 0.0;
    let mut statuses = Vec::new();
    for _ in 0..200 {
        statuses.push(s.step(t, 1e-3));
        t += 1e-3;
    }
    assert!(
        statuses[..100].iter().all(|&x| x == Fmi2Status::Ok),
        "{}",
        s.messages()
    );
    assert_eq!(statuses[100], Fmi2Status::Error, "the step past 0.1 s");
    assert!(
        s.messages().contains("past the stopTime 0.1 s")
            && s.messages().contains("FMI 2.0.4 section 2.1.6"),
        "{}",
        s.messages()
    );
    assert!(
        statuses[101..].iter().all(|&x| x == Fmi2Status::Error),
        "then in the Error state"
    );
}

/// Finding 4. FMI 3.0 section 2.3.2, fmi3GetNumberOfContinuousStates and
/// fmi3GetNumberOfEventIndicators: "This function can only be called in Model Exchange";
/// the states whose sections list them are Instantiated (2.3.2) and Event Mode (2.3.5).
pub fn check_get_number_of3<M: Model>(f: &Fixture) {
    let n_of = |s: &Hosted3<M>| {
        let (mut n, mut m) = (usize::MAX, usize::MAX);
        // SAFETY: live instance; the out-pointers are locals.
        unsafe {
            (
                fmi3GetNumberOfContinuousStates::<M>(s.c, &mut n),
                n,
                fmi3GetNumberOfEventIndicators::<M>(s.c, &mut m),
                m,
            )
        }
    };
    let nx = M::States::LEN;
    let me = Hosted3::<M>::model_exchange();
    assert_eq!(
        n_of(&me),
        (Fmi3Status::Ok, nx, Fmi3Status::Ok, 0),
        "Instantiated"
    );
    me.init(f.parameters);
    assert_eq!(
        n_of(&me),
        (Fmi3Status::Ok, nx, Fmi3Status::Ok, 0),
        "Event Mode"
    );
    // SAFETY: live instance.
    unsafe { fmi3EnterContinuousTimeMode::<M>(me.c) };
    assert_eq!(n_of(&me).0, Fmi3Status::Error, "Continuous-Time Mode");
    assert!(
        me.messages()
            .contains("fmi3GetNumberOfContinuousStates: not allowed in state ContinuousTimeMode; allowed in: Instantiated, EventMode (FMI 3.0 section 3.2.1"),
        "{}",
        me.messages()
    );
    for cs in [Hosted3::<M>::co_simulation(), {
        let s = Hosted3::<M>::co_simulation();
        s.init(f.parameters);
        s
    }] {
        let (a, _, b, _) = n_of(&cs);
        assert_eq!(
            (a, b),
            (Fmi3Status::Error, Fmi3Status::Error),
            "co-simulation"
        );
        assert!(
            cs.messages().contains("fmi3GetNumberOfContinuousStates: a model-exchange function; this instance was instantiated for co-simulation (fmi3InstantiateCoSimulation; FMI 3.0 sections 2.3 and 3.2"),
            "{}",
            cs.messages()
        );
    }
}

/// Findings 5 and 6. FMI 3.0 section 3.2.1: fmi3SetTime is a call of Continuous-Time Mode
/// (Event Mode, 2.3.5, does not list it); "time must be larger or equal to: startTime, the
/// time at the second last call to fmi3CompletedIntegratorStep, the time at the last call to
/// fmi3EnterEventMode". A restored FMU state brings its own bounds.
pub fn check_set_time3<M: Model>(f: &Fixture) {
    let s = Hosted3::<M>::model_exchange();
    s.init(f.parameters);
    let set_time = |t: f64| {
        // SAFETY: live instance.
        unsafe { fmi3SetTime::<M>(s.c, t) }
    };
    let cis = || {
        let (mut e, mut t) = (9, 9);
        // SAFETY: live instance; the out-pointers are locals.
        let st = unsafe { fmi3CompletedIntegratorStep::<M>(s.c, FMI3_TRUE, &mut e, &mut t) };
        assert_eq!((st, e, t), (Fmi3Status::Ok, 0, 0), "{}", s.messages());
    };
    let ctm = || {
        // SAFETY: live instance.
        let st = unsafe { fmi3EnterContinuousTimeMode::<M>(s.c) };
        assert_eq!(st, Fmi3Status::Ok, "{}", s.messages());
    };
    // Event Mode (after fmi3ExitInitializationMode).
    assert_eq!(set_time(0.0), Fmi3Status::Error);
    assert!(
        s.last_message().contains(
            "fmi3SetTime: not allowed in state EventMode; allowed in: ContinuousTimeMode (FMI 3.0 section 2.3.5"
        ),
        "{}",
        s.messages()
    );
    assert_eq!(s.reset(), Fmi3Status::Ok);
    s.init(f.parameters);
    ctm();
    // Before startTime (the issue's -1e300).
    assert_eq!(set_time(-1e300), Fmi3Status::Error);
    assert!(
        s.last_message()
            .contains(" s is before startTime, 0 s (FMI 3.0 section 3.2.1"),
        "{}",
        s.messages()
    );
    assert_eq!(s.reset(), Fmi3Status::Ok);
    s.init(f.parameters);
    ctm();
    // Back over one completed integrator step, not over two.
    assert_eq!(set_time(0.1), Fmi3Status::Ok);
    cis();
    assert_eq!(
        set_time(0.05),
        Fmi3Status::Ok,
        "one step back: {}",
        s.messages()
    );
    assert_eq!(set_time(0.2), Fmi3Status::Ok);
    cis();
    let saved = s.save();
    assert_eq!(
        set_time(0.1),
        Fmi3Status::Ok,
        "to the second-last: {}",
        s.messages()
    );
    assert_eq!(set_time(0.3), Fmi3Status::Ok);
    cis();
    assert_eq!(set_time(0.15), Fmi3Status::Error);
    assert!(
        s.last_message().contains(
            "time 0.15 s is before the time at the second-last fmi3CompletedIntegratorStep, 0.2 s"
        ),
        "{}",
        s.messages()
    );
    // The state saved at 0.2 s: back to 0.1 s is allowed again.
    assert_eq!(s.restore(&saved), Fmi3Status::Ok, "{}", s.messages());
    assert_eq!(set_time(0.1), Fmi3Status::Ok, "restored: {}", s.messages());
    // Not back over the last fmi3EnterEventMode.
    assert_eq!(set_time(0.25), Fmi3Status::Ok);
    // SAFETY: live instance.
    assert_eq!(unsafe { fmi3EnterEventMode::<M>(s.c) }, Fmi3Status::Ok);
    ctm();
    assert_eq!(
        set_time(0.25),
        Fmi3Status::Ok,
        "at the event: {}",
        s.messages()
    );
    assert_eq!(set_time(0.24), Fmi3Status::Error);
    assert!(
        s.last_message()
            .contains("is before the time at the last fmi3EnterEventMode, 0.25 s"),
        "{}",
        s.messages()
    );
    s.free_state(saved);
}

/// Finding 7. FMI 3.0 section 2.3.6, Configuration Mode, allowed function calls:
/// fmi3Set{VariableType} "Only for variables with causality = structuralParameter ..." and
/// fmi3ExitConfigurationMode (with the FMU-state functions, fmi3SetDebugLogging and fmi3Reset
/// of the super state FMU State Settable, 2.3.1); no get. Only for an FMU with structural
/// parameters (the others refuse fmi3EnterConfigurationMode).
pub fn check_configuration_gets3<M: Model>(_: &Fixture) {
    let t = fmi_export::instance::table::<M>();
    let Some(sp) = t.0.iter().find(|v| v.structural) else {
        return;
    };
    let real = super::fmi3::first_real_parameter::<M>().vr;
    let int =
        t.0.iter()
            .find(|v| v.base_type() == fmi_export::variables::BaseType::Integer && !v.structural)
            .map(|v| v.vr);
    let boolean =
        t.0.iter()
            .find(|v| v.base_type() == fmi_export::variables::BaseType::Boolean)
            .map(|v| v.vr);
    type Get = fn(Fmi3Instance, Option<u32>, u32, u32) -> (&'static str, Option<Fmi3Status>);
    let gets: [Get; 4] = [
        |c, _, real, _| {
            let mut v = 0.0;
            // SAFETY: live instance; one reference and one value.
            (
                "fmi3GetFloat64",
                Some(unsafe { fmi3GetFloat64::<M>(c, &real, 1, &mut v, 1) }),
            )
        },
        |c, _, _, sp| {
            let mut v = 0u64;
            // SAFETY: live instance; one reference and one value.
            (
                "fmi3GetUInt64",
                Some(unsafe { fmi3GetUInt64::<M>(c, &sp, 1, &mut v, 1) }),
            )
        },
        |c, int, _, _| {
            let mut v = 0i32;
            // SAFETY: live instance; one reference and one value.
            (
                "fmi3GetInt32",
                int.map(|vr| unsafe { fmi3GetInt32::<M>(c, &vr, 1, &mut v, 1) }),
            )
        },
        |c, boolean, _, _| {
            let mut v = 0u8;
            // SAFETY: live instance; one reference and one value.
            (
                "fmi3GetBoolean",
                boolean.map(|vr| unsafe { fmi3GetBoolean::<M>(c, &vr, 1, &mut v, 1) }),
            )
        },
    ];
    for (i, get) in gets.iter().enumerate() {
        let s = Hosted3::<M>::co_simulation();
        // SAFETY: live instance.
        assert_eq!(
            unsafe { fmi3EnterConfigurationMode::<M>(s.c) },
            Fmi3Status::Ok
        );
        let arg = if i == 3 { boolean } else { int };
        let (name, st) = get(s.c, arg, real, sp.vr);
        let Some(st) = st else { continue };
        assert_eq!(st, Fmi3Status::Error, "{name} in Configuration Mode");
        assert!(
            s.last_message().contains(&format!(
                "{name}: not allowed in state ConfigurationMode; allowed in: Instantiated, InitializationMode, StepMode, Terminated (FMI 3.0 section 2.3.6"
            )),
            "{}",
            s.messages()
        );
        // In Instantiated, after fmi3ExitConfigurationMode, the start values are read.
        assert_eq!(s.reset(), Fmi3Status::Ok);
        // SAFETY: live instance.
        unsafe {
            assert_eq!(fmi3EnterConfigurationMode::<M>(s.c), Fmi3Status::Ok);
            assert_eq!(fmi3ExitConfigurationMode::<M>(s.c), Fmi3Status::Ok);
        }
        assert_eq!(
            get(s.c, arg, real, sp.vr).1,
            Some(Fmi3Status::Ok),
            "{name} in Instantiated"
        );
    }
}
