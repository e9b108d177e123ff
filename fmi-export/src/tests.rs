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
