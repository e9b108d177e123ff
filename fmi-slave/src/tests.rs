//! The layer's own tests on the toy model x' = -k x + u (toy.rs), independent of any
//! product model: closed-form solution, state machine, validation, reset and FMU states.

use crate::instance::{Call, Instance, Phase, Quiet};
use crate::serialize::{decode, encode};
use crate::toy::Decay;
use crate::types::Fmi2Status;

const VR_K: u32 = 0;
const VR_U: u32 = 10;
const VR_X: u32 = 20;

fn instantiated() -> Instance<Decay> {
    Instance::new("decay", Box::new(Quiet), false)
}

fn initialised(tolerance: Option<f64>) -> Instance<Decay> {
    let mut i = instantiated();
    i.setup_experiment(tolerance, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    i
}

fn x(i: &mut Instance<Decay>) -> f64 {
    let mut v = [0.0];
    i.get_real(&[VR_X], &mut v).unwrap();
    v[0]
}

/// k = 2, x0 = 1, u = 0.5 (the starts): x(t) = 0.25 + 0.75 exp(-2 t).
#[test]
fn co_simulation_steps_follow_the_closed_form_and_land_on_n_h() {
    let mut i = initialised(Some(1e-10));
    for n in 0..100 {
        i.check(Call::DoStep).unwrap();
        i.do_step(n as f64 * 0.01, 0.01).unwrap();
    }
    let exact = 0.25 + 0.75 * libm::exp(-2.0f64);
    // rtol 1e-10 per step over 100 steps: the global error is far below 1e-8.
    assert!((x(&mut i) - exact).abs() < 1e-8, "{} vs {exact}", x(&mut i));
    // Time is start + n h, not a sum of 100 rounded increments.
    assert_eq!(i.time(), 100.0 * 0.01);
    assert_eq!(i.phase(), Phase::StepComplete);
}

#[test]
fn calls_outside_their_states_are_refused_naming_the_state() {
    let i = instantiated();
    let e = i.check(Call::DoStep).unwrap_err();
    assert_eq!(e.status, Fmi2Status::Error);
    assert!(
        e.message.contains("not allowed in state Instantiated"),
        "{}",
        e.message
    );
    assert!(i.check(Call::ExitInitializationMode).is_err());
    assert!(i
        .check(Call::GetDerivatives)
        .unwrap_err()
        .message
        .contains("model-exchange function"));
    let mut j = initialised(None);
    assert!(j.check(Call::EnterInitializationMode).is_err());
    j.terminate().unwrap();
    assert!(j
        .check(Call::DoStep)
        .unwrap_err()
        .message
        .contains("Terminated"));
    assert!(j.check(Call::Reset).is_ok());
}

#[test]
fn a_communication_point_that_is_not_the_instance_time_is_an_error() {
    let mut i = initialised(None);
    let e = i.do_step(0.5, 0.1).unwrap_err();
    assert!(e.message.contains("does not match"), "{}", e.message);
    assert!(i.do_step(0.0, -0.1).is_err());
    assert!(i.do_step(0.0, f64::NAN).is_err());
}

#[test]
fn parameters_are_validated_by_the_model_at_exit_initialization_mode() {
    let mut i = instantiated();
    i.set_real(&[VR_K], &[f64::NAN]).unwrap();
    i.enter_initialization_mode().unwrap();
    let e = i.exit_initialization_mode().unwrap_err();
    assert!(e.message.contains("k must be finite"), "{}", e.message);
    // Still in InitializationMode: the host may correct and retry.
    assert_eq!(i.phase(), Phase::InitializationMode);
    i.set_real(&[VR_K], &[3.0]).unwrap();
    i.exit_initialization_mode().unwrap();
}

#[test]
fn reset_restores_start_values_and_reruns_bit_identically() {
    let run = |i: &mut Instance<Decay>| {
        i.set_real(&[VR_U], &[1.5]).unwrap();
        for n in 0..10 {
            i.do_step(n as f64 * 0.1, 0.1).unwrap();
        }
        x(i)
    };
    let mut i = initialised(None);
    let first = run(&mut i);
    i.reset().unwrap();
    assert_eq!(i.phase(), Phase::Instantiated);
    let mut u = [0.0];
    i.setup_experiment(None, 0.0, None).unwrap();
    i.enter_initialization_mode().unwrap();
    i.get_real(&[VR_U], &mut u).unwrap();
    assert_eq!(u[0], 0.5, "the input is back at its start");
    i.exit_initialization_mode().unwrap();
    assert_eq!(run(&mut i).to_bits(), first.to_bits());
}

#[test]
fn a_serialized_state_replays_bit_identically_and_a_damaged_one_is_refused() {
    let mut i = initialised(None);
    for n in 0..5 {
        i.do_step(n as f64 * 0.1, 0.1).unwrap();
    }
    let blob = encode(i.core());
    let ahead: Vec<u64> = (5..10)
        .map(|n| {
            i.do_step(n as f64 * 0.1, 0.1).unwrap();
            x(&mut i).to_bits()
        })
        .collect();
    let core = decode::<Decay>(&blob).unwrap();
    i.restore(&core).unwrap();
    let replay: Vec<u64> = (5..10)
        .map(|n| {
            i.do_step(n as f64 * 0.1, 0.1).unwrap();
            x(&mut i).to_bits()
        })
        .collect();
    assert_eq!(ahead, replay);
    let mut damaged = blob.clone();
    let mid = damaged.len() / 2;
    damaged[mid] ^= 0x40;
    assert!(decode::<Decay>(&damaged).is_err());
    assert!(decode::<Decay>(&blob[..blob.len() - 1]).is_err());
}

// ---------------------------------------------------------------------------------------
// The error and fatal states (FMI 2.0.4 section 2.1.3), through the C functions.

use crate::hostile::{allowed, allowed3, sequence, Op, Session, S};
use crate::instance::Standard;
use crate::types::Fmi2Type;

/// Every call of the hostile host's repertoire, once.
fn every_op() -> Vec<Op> {
    vec![
        Op::SetupExperiment,
        Op::EnterInit,
        Op::ExitInit,
        Op::DoStep(1e-3),
        Op::Terminate,
        Op::Reset,
        Op::GetReals,
        Op::GetOthers,
        Op::SetInputs(0.5),
        Op::SetParameter,
        Op::GetState,
        Op::SetState(0),
        Op::SerializeRoundTrip(0),
        Op::FreeState(0),
        Op::SetDebugLogging,
        Op::GetStatus(0),
        Op::CancelStep,
        Op::EnterEventMode,
        Op::NewDiscreteStates,
        Op::EnterContinuousTimeMode,
        Op::CompletedIntegratorStep,
        Op::SetTime(0.0),
        Op::MoveStates(0.0),
        Op::GetDerivatives,
        Op::SetupStop(0.0),
        Op::SetStates(0.5),
        Op::GetStatus(4),
    ]
}

/// Every call of the FMI 3.0 repertoire, once.
fn every_op3() -> Vec<Op> {
    let mut ops = every_op();
    ops.extend([
        Op::EnterInitStop(0.0),
        Op::EnterInitTight,
        Op::GetNumberOf,
        Op::Retry,
        Op::EnterConfiguration,
        Op::ExitConfiguration,
        Op::WrongValueCount,
        Op::SetStructural(7),
        Op::GetArrays,
        Op::SetTime(-1e300),
        Op::SetTime(2e-3),
    ]);
    ops
}

/// FMI 3.0: each state reached, then each call in it: what the table does not allow ends
/// in Terminated (section 2.3.1); the session checks the rest (a stop time, the bounds of
/// fmi3SetTime, Step Mode after a discarded step).
#[test]
fn every_call_in_every_state_follows_the_fmi3_table() {
    let ct = [Op::EnterInit, Op::ExitInit, Op::EnterContinuousTimeMode];
    let paths: Vec<(Fmi2Type, Vec<Op>)> = vec![
        (Fmi2Type::CoSimulation, vec![]),
        (Fmi2Type::CoSimulation, vec![Op::EnterInit]),
        (Fmi2Type::CoSimulation, vec![Op::EnterInit, Op::ExitInit]),
        (
            Fmi2Type::CoSimulation,
            vec![Op::EnterInitStop(0.0), Op::ExitInit],
        ),
        (
            Fmi2Type::CoSimulation,
            vec![
                Op::EnterInit,
                Op::ExitInit,
                Op::SetInputs(1e300),
                Op::DoStep(1e9),
            ],
        ),
        (
            Fmi2Type::CoSimulation,
            vec![Op::EnterInit, Op::ExitInit, Op::Terminate],
        ),
        (Fmi2Type::ModelExchange, vec![]),
        (Fmi2Type::ModelExchange, vec![Op::EnterInit, Op::ExitInit]),
        (Fmi2Type::ModelExchange, ct.to_vec()),
        (
            Fmi2Type::ModelExchange,
            [
                &ct[..],
                &[
                    Op::SetTime(3e-3),
                    Op::CompletedIntegratorStep,
                    Op::SetTime(5e-3),
                    Op::CompletedIntegratorStep,
                ],
            ]
            .concat(),
        ),
        (
            Fmi2Type::ModelExchange,
            vec![Op::EnterInit, Op::ExitInit, Op::GetState, Op::DoStep(1e-3)],
        ),
    ];
    let mut reached = std::collections::HashSet::new();
    for (kind, path) in &paths {
        for op in every_op3() {
            let mut s = Session::<Decay>::with_standard(*kind, Standard::Fmi3);
            s.run(path)
                .unwrap_or_else(|v| panic!("{kind:?} path {path:?}: {v:?}"));
            let before = S::of(s.phase());
            reached.insert(format!("{kind:?} {before:?}"));
            s.run(&[op])
                .unwrap_or_else(|v| panic!("{kind:?} after {path:?}: {v:?}"));
            if !allowed3(*kind, before, op.in_fmi3()) {
                assert_eq!(S::of(s.phase()), S::Terminated, "{op:?} in {before:?}");
            }
            assert_ne!(
                S::of(s.phase()),
                S::StepFailed,
                "FMI 3.0 has no StepDiscarded"
            );
        }
    }
    for state in [
        "CoSimulation Instantiated",
        "CoSimulation Init",
        "CoSimulation StepComplete",
        "CoSimulation Terminated",
        "ModelExchange Event",
        "ModelExchange Continuous",
        "ModelExchange Terminated",
    ] {
        assert!(reached.contains(state), "{state}: {reached:?}");
    }
}

/// Each state reached, then each call in it: the table says what is allowed and where it
/// leads; in Error only the table's calls succeed, and fmi2Reset or fmi2SetFMUstate leave it.
#[test]
fn every_call_in_every_state_follows_the_table() {
    let paths: &[(Fmi2Type, &[Op])] = &[
        (Fmi2Type::CoSimulation, &[]),
        (Fmi2Type::CoSimulation, &[Op::EnterInit]),
        (Fmi2Type::CoSimulation, &[Op::EnterInit, Op::ExitInit]),
        (
            Fmi2Type::CoSimulation,
            &[
                Op::EnterInit,
                Op::ExitInit,
                Op::SetInputs(1e300),
                Op::DoStep(1e9),
            ],
        ),
        (
            Fmi2Type::CoSimulation,
            &[Op::EnterInit, Op::ExitInit, Op::Terminate],
        ),
        (
            Fmi2Type::CoSimulation,
            &[Op::EnterInit, Op::ExitInit, Op::GetState, Op::CancelStep],
        ),
        (Fmi2Type::ModelExchange, &[Op::EnterInit, Op::ExitInit]),
        (
            Fmi2Type::ModelExchange,
            &[Op::EnterInit, Op::ExitInit, Op::EnterContinuousTimeMode],
        ),
        (
            Fmi2Type::ModelExchange,
            &[Op::EnterInit, Op::ExitInit, Op::GetState, Op::DoStep(1e-3)],
        ),
    ];
    let mut reached = std::collections::HashSet::new();
    for (kind, path) in paths {
        for op in every_op() {
            let mut s = Session::<Decay>::new(*kind);
            s.run(path).unwrap();
            let before = S::of(s.phase());
            reached.insert(format!("{kind:?} {before:?}"));
            s.run(&[op])
                .unwrap_or_else(|v| panic!("{kind:?} after {path:?}: {v:?}"));
            let after = S::of(s.phase());
            if !allowed(*kind, before, op) {
                assert_eq!(after, S::Error, "{op:?} in {before:?}");
            }
            if before == S::Error {
                // Leave the error state: back to a saved state if there is one, else reset.
                s.run(&[Op::SetState(0)]).unwrap();
                s.run(&[Op::Reset]).unwrap();
                assert_eq!(S::of(s.phase()), S::Instantiated);
            }
        }
    }
    assert!(reached.contains("CoSimulation StepFailed"), "{reached:?}");
    assert!(reached.contains("CoSimulation Error"), "{reached:?}");
    assert!(reached.contains("ModelExchange Error"), "{reached:?}");
}

/// After fmi2Fatal every call but fmi2FreeInstance is refused and the state stays Fatal.
#[test]
fn fatal_allows_nothing_but_free() {
    for kind in [Fmi2Type::CoSimulation, Fmi2Type::ModelExchange] {
        let mut s = Session::<Decay>::new(kind);
        s.run(&[Op::EnterInit, Op::ExitInit, Op::GetState]).unwrap();
        s.make_fatal();
        for op in every_op() {
            s.run(&[op]).unwrap();
            assert_eq!(s.phase(), Phase::Fatal, "{op:?}");
        }
        // Dropping the session calls fmi2FreeInstance, which is allowed.
    }
}

/// Random sequences of legal and illegal calls agree with the table at every call.
#[test]
fn random_call_sequences_follow_the_table() {
    for seed in 0..400 {
        for kind in [Fmi2Type::CoSimulation, Fmi2Type::ModelExchange] {
            let ops = sequence(seed, 60);
            Session::<Decay>::new(kind)
                .run(&ops)
                .unwrap_or_else(|v| panic!("seed {seed} {kind:?}: {v:?}\n{ops:?}"));
        }
    }
}

/// fmi2GetStatus(fmi2PendingStatus) is fmi2Discard (section 4.2.3): no asynchronous step.
#[test]
fn pending_status_is_discard() {
    let mut s = Session::<Decay>::new(Fmi2Type::CoSimulation);
    s.run(&[Op::EnterInit, Op::ExitInit]).unwrap();
    // SAFETY: the session's instance is live.
    let mut st = Fmi2Status::Ok;
    let got = unsafe { crate::exports::fmi2GetStatus::<Decay>(s.component(), 1, &mut st) };
    assert_eq!(got, Fmi2Status::Discard);
    assert_eq!(s.phase(), Phase::StepComplete, "a discard leaves the state");
}

/// A blob with a NaN input, state or time and a recomputed checksum is refused by content,
/// as fmi2SetReal refuses the value; so is a restored core with one.
#[test]
fn blobs_are_validated_by_content() {
    let mut i = initialised(None);
    let good = i.core().clone();
    let damaged: [fn(&mut crate::instance::Core<Decay>); 6] = [
        |c| c.inputs[0] = f64::NAN,
        |c| c.input_derivatives[0] = f64::INFINITY,
        |c| c.x[0] = f64::NAN,
        |c| c.clock.base = f64::NAN,
        |c| c.tolerance = Some(2.0),
        |c| c.phase = Phase::StepFailed,
    ];
    for (k, damage) in damaged.iter().enumerate() {
        let mut c = good.clone();
        damage(&mut c);
        // encode recomputes the checksum: only the content is wrong.
        let e = decode::<Decay>(&encode(&c)).expect_err("refused");
        assert!(e.contains("is invalid"), "{k}: {e}");
        let f = i.restore(&c).expect_err("refused");
        assert!(f.message.contains("is invalid"), "{k}: {}", f.message);
        assert_eq!(i.core(), &good, "a refused state changes nothing");
    }
    assert_eq!(decode::<Decay>(&encode(&good)).unwrap(), good);
}
