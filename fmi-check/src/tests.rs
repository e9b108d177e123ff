//! The hostile host's own tests on the toy model x' = -k x + u (fmi_export::toy): every
//! call in every state of both standards' tables, through the C functions.

use fmi_export::instance::Phase;
use fmi_export::toy::Decay;
use fmi_export::types::Fmi2Status;

// ---------------------------------------------------------------------------------------
// The error and fatal states (FMI 2.0.4 section 2.1.3), through the C functions.

use crate::hostile::{allowed, allowed3, sequence, Op, Session, S};
use fmi_export::instance::Standard;
use fmi_export::types::Fmi2Type;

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
    let got = unsafe { fmi_export::exports::fmi2GetStatus::<Decay>(s.component(), 1, &mut st) };
    assert_eq!(got, Fmi2Status::Discard);
    assert_eq!(s.phase(), Phase::StepComplete, "a discard leaves the state");
}

/// No get or set of a scalar allocates, in either standard (the toy model has a Real, an
/// Integer and a Boolean parameter, an input and outputs).
#[test]
fn scalar_get_and_set_allocate_nothing() {
    crate::harness::alloc::check_scalar_get_set_allocates_nothing::<Decay>();
}
