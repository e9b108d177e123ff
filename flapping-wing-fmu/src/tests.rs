//! The vehicle's binding through the generic instance, in-process (no C).

use super::*;
use fmi_check::harness::Captured;
use fmi_export::instance::{Call, Clock, Core, Instance, Phase};
use fmi_export::serialize::{decode, encode};
use fmi_export::types::Fmi2Status;

const VR_CRANK_TORQUE: u32 = 40;

fn instance() -> (Instance<VehicleFmu>, Captured) {
    let log = Captured::default();
    (Instance::new("test", Box::new(log.clone()), false), log)
}

#[test]
fn wrong_state_is_refused_with_the_allowed_states() {
    let (inst, _) = instance();
    let f = inst.check(Call::DoStep).unwrap_err();
    assert_eq!(f.status, Fmi2Status::Error);
    assert!(f.message.contains("state Instantiated"), "{}", f.message);
    assert!(f.message.contains("StepComplete"), "{}", f.message);
}

#[test]
fn unknown_value_reference_names_the_valid_ones() {
    let (mut inst, _) = instance();
    inst.enter_initialization_mode().unwrap();
    let mut v = [0.0];
    let f = inst.get_real(&[99], &mut v).unwrap_err();
    assert!(
        f.message
            .starts_with("value reference 99 is not a Real variable; valid references are 0..=34"),
        "{}",
        f.message
    );
    let f = inst.get_real(&[100], &mut v).unwrap_err();
    assert!(
        f.message.contains("Integer variable `strips`"),
        "{}",
        f.message
    );
}

#[test]
fn parameters_read_back_and_reset_restores_starts() {
    let (mut inst, _) = instance();
    inst.set_real(&[12], &[0.2]).unwrap();
    inst.set_boolean(&[200], &[true]).unwrap();
    inst.enter_initialization_mode().unwrap();
    let mut v = [0.0];
    inst.get_real(&[12], &mut v).unwrap();
    assert_eq!(v[0], 0.2);
    inst.reset().unwrap();
    assert_eq!(inst.core(), &Core::default());
}

#[test]
fn outputs_cannot_be_set_and_fixed_parameters_only_before_initialisation() {
    let (mut inst, _) = instance();
    let f = inst.set_real(&[59], &[1.0]).unwrap_err();
    assert!(
        f.message
            .contains("`lift` (value reference 59) is an output"),
        "{}",
        f.message
    );
    let f = inst.set_real(&[81], &[1.0]).unwrap_err();
    assert!(f.message.contains("`der(crankSpeed)`"), "{}", f.message);
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let f = inst.set_real(&[12], &[1.0]).unwrap_err();
    assert!(
        f.message.contains("cannot be set in state StepComplete"),
        "{}",
        f.message
    );
    inst.set_real(&[VR_CRANK_TORQUE], &[0.01]).unwrap();
    assert!(inst.set_real(&[VR_CRANK_TORQUE], &[f64::NAN]).is_err());
}

#[test]
fn invalid_parameters_are_refused_at_exit_with_the_model_message() {
    let (mut inst, _) = instance();
    inst.set_real(&[12], &[f64::NAN]).unwrap();
    inst.enter_initialization_mode().unwrap();
    let f = inst.exit_initialization_mode().unwrap_err();
    assert!(f.message.contains("aero.chord"), "{}", f.message);
    assert_eq!(inst.phase(), Phase::InitializationMode);
}

#[test]
fn debug_logging_categories_are_honoured() {
    let (mut inst, log) = instance();
    inst.log(Fmi2Status::Ok, "hidden");
    inst.log(Fmi2Status::Error, "shown");
    assert_eq!(log.entries().len(), 1);
    inst.set_debug_logging(true, &["logEvents"]).unwrap();
    inst.log(Fmi2Status::Ok, "shown");
    inst.log(Fmi2Status::Error, "hidden");
    assert_eq!(log.entries().len(), 2);
    assert_eq!(log.entries()[1].category, "logEvents");
    let f = inst.set_debug_logging(true, &["logNothing"]).unwrap_err();
    assert!(
        f.message.contains("unknown log category `logNothing`"),
        "{}",
        f.message
    );
}

#[test]
fn clock_counts_steps_and_absorbs_host_rounding() {
    let mut c = Clock::new(0.0);
    for k in 1..=1000u32 {
        let next = f64::from(k) * 1e-3;
        c = c.advanced(next - c.time());
    }
    assert_eq!(c.n, 1000);
    assert_eq!(c.time(), 1000.0 * 1e-3);
}

/// With prescribed speed the states are integrated too: the angle's derivative is the
/// constant w, which Dormand-Prince integrates exactly up to rounding, and the speed's is 0.
#[test]
fn prescribed_speed_steps_turn_the_crank_at_two_pi_f() {
    let (mut inst, _) = instance();
    inst.set_boolean(&[200], &[true]).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    inst.do_step(0.0, 0.1).unwrap();
    let w = std::f64::consts::TAU * 3.5;
    let x = inst.core().x;
    assert!((x[0] - w * 0.1).abs() < 1e-13, "{x:?}");
    assert_eq!(x[1], w);
    let f = inst.do_step(0.5, 0.1).unwrap_err();
    assert!(
        f.message
            .contains("currentCommunicationPoint 0.5 does not match the instance's time 0.1"),
        "{}",
        f.message
    );
    assert!(inst.do_step(0.1, 0.0).is_err());
}

fn sample() -> Core<VehicleFmu> {
    let mut settings = Settings::default();
    settings.params.aero.strips = 13;
    settings.prescribed_speed = true;
    Core {
        phase: Phase::StepComplete,
        settings,
        x: [1.234_567_890_123, -0.1 / 3.0, 0.25, 0.125],
        clock: Clock {
            start: 0.0,
            base: 0.5,
            step: 1e-3,
            n: 17,
        },
        tolerance: Some(1e-7),
        h_next: 3.3e-4,
        ..Core::default()
    }
}

#[test]
fn serialized_round_trip_is_exact() {
    let c = sample();
    assert_eq!(decode::<VehicleFmu>(&encode(&c)).unwrap(), c);
}

#[test]
fn corrupted_blobs_are_refused() {
    let b = encode(&sample());
    let mut bad = b.clone();
    let k = bad.len() / 2;
    bad[k] ^= 0x40;
    assert!(decode::<VehicleFmu>(&bad)
        .unwrap_err()
        .contains("corrupted"));
    assert!(decode::<VehicleFmu>(&b[..b.len() - 3])
        .unwrap_err()
        .contains("truncated"));
    let e = decode::<VehicleFmu>(b"hello world, not a state").unwrap_err();
    assert!(e.contains("not a serialized FlappingWing FMU state"), "{e}");
}

#[test]
fn foreign_builds_are_refused() {
    let mut b = encode(&sample());
    b[8] = 9;
    assert!(decode::<VehicleFmu>(&b)
        .unwrap_err()
        .contains("format version 9"));
    let mut b = encode(&sample());
    b[15] = b'z';
    let e = decode::<VehicleFmu>(&b).unwrap_err();
    assert!(e.contains("this FMU's GUID is"), "{e}");
}

/// crankWork - aeroWork - (kineticEnergy + potentialEnergy - E0) after a torque-driven run
/// of 2 s with steps of 1 ms under a varying crankTorque, with springs; and the crank work.
fn work_balance_error(tolerance: Option<f64>) -> (f64, f64) {
    work_balance_error_of(false, tolerance)
}

/// crankWork - aeroWork - (the mechanical energy gained) after 2 s of 1 ms steps under a
/// varying torque (or at prescribed speed), and crankWork [J].
fn work_balance_error_of(prescribed: bool, tolerance: Option<f64>) -> (f64, f64) {
    let (mut inst, _) = instance();
    inst.set_boolean(&[200], &[prescribed]).unwrap();
    inst.set_real(&[18], &[200.0]).unwrap(); // springStiffness: the springs store energy too
    inst.setup_experiment(tolerance, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    // crankWork, aeroWork, kineticEnergy, potentialEnergy
    let vrs = [74, 75, 72, 73];
    let mut v = [0.0; 4];
    inst.get_real(&vrs, &mut v).unwrap();
    let e0 = v[2] + v[3];
    assert_eq!((v[0], v[1]), (0.0, 0.0));
    let h = 1e-3;
    for k in 0..2000 {
        let t = k as f64 * h;
        let u = 0.065 + 0.02 * libm::sin(7.0 * t);
        inst.set_real(&[VR_CRANK_TORQUE], &[u]).unwrap();
        inst.do_step(t, h).unwrap();
    }
    inst.get_real(&vrs, &mut v).unwrap();
    (v[0] - v[1] - (v[2] + v[3] - e0), v[0])
}

/// The work integrals close the energy balance W_crank - W_air = dE. The right-hand side
/// jumps where a strip's stall state flips, which no embedded error estimate sees fully, so
/// the balance closes at the integrator's accuracy only up to those jumps. Measured over 2 s
/// (crank work 3.3 J): 2.9e-6 J at the default tolerances (rtol 1e-8, atol 1e-10; ~1e-6 of
/// the work, the integrator's accuracy over ~2000 restarted steps) and 2.0e-9 J at tolerance
/// 1e-12 (rtol 1e-12, atol 1e-14), where the stall jumps dominate (as in tests/energy.rs).
/// The bounds leave a factor 5 to 7; a missing or mis-signed power term would leave an
/// error of order the air work (~2 J).
#[test]
fn work_integrals_balance_the_mechanical_energy() {
    let (default, work) = work_balance_error(None);
    let (tight, _) = work_balance_error(Some(1e-12));
    eprintln!("W - dE: default {default:e} J, tight {tight:e} J, crank work {work} J");
    assert!(work > 1.0, "crank work {work} J");
    assert!(
        default.abs() < 2e-5,
        "default tolerances: W - dE = {default:e} J"
    );
    assert!(tight.abs() < 1e-8, "tolerance 1e-12: W - dE = {tight:e} J");
}

/// At prescribed speed the revolution table's two integrals balance the mechanical energy
/// the crank angle gives (kinetic and spring energy at the end angle), over seven
/// revolutions, to rounding: their difference is the quadrature of dE/d(angle), which is
/// smooth (the stall jumps of the load and the air power cancel) and which the
/// Gauss-Lobatto pieces integrate to ~1e-15 J (measured 3.7e-15 J default, 6.4e-15 J tight).
#[test]
fn the_revolution_table_balances_the_mechanical_energy() {
    let (default, work) = work_balance_error_of(true, None);
    let (tight, _) = work_balance_error_of(true, Some(1e-12));
    eprintln!("prescribed W - dE: default {default:e} J, tight {tight:e} J, crank work {work} J");
    assert!(work > 1.0, "crank work {work} J");
    assert!(
        default.abs() < 1e-12,
        "default tolerances: W - dE = {default:e} J"
    );
    assert!(tight.abs() < 1e-12, "tolerance 1e-12: W - dE = {tight:e} J");
}

/// At prescribed speed the steps come from the revolution table: after one revolution no
/// step evaluates the model, a restored FMU state of the same parameters keeps the table
/// (and replays bit for bit), and one of other parameters builds its own.
#[test]
fn the_revolution_table_is_built_once_and_kept_across_restores() {
    let evaluations = || stepping::COUNTS.get().evaluations;
    let (mut inst, _) = instance();
    inst.set_boolean(&[200], &[true]).unwrap();
    inst.setup_experiment(None, 0.0, None).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let steps = |inst: &mut Instance<VehicleFmu>, from: u32, n: u32| {
        let start = evaluations();
        let mut xs = Vec::new();
        for k in from..from + n {
            inst.do_step(f64::from(k) * 1e-3, 1e-3).unwrap();
            xs.push(inst.core().x.map(f64::to_bits));
        }
        (evaluations() - start, xs)
    };
    // One revolution at 3.5 Hz is 286 ms.
    let (built, _) = steps(&mut inst, 0, 300);
    assert!(built > 200, "{built} evaluations for the first revolution");
    let saved = inst.core().clone();
    let (later, first) = steps(&mut inst, 300, 400);
    assert_eq!(later, 0, "evaluations after the first revolution");
    inst.restore(&saved).unwrap();
    let (replayed, again) = steps(&mut inst, 300, 400);
    assert_eq!(
        replayed, 0,
        "evaluations after restoring a state of the same parameters"
    );
    assert_eq!(again, first, "the replay");
    // Other parameters: the model is rebuilt, with a table of its own.
    let mut other = saved.clone();
    other.settings.params.aero.strips = 13;
    inst.restore(&other).unwrap();
    let (rebuilt, _) = steps(&mut inst, 300, 10);
    assert!(rebuilt > 0, "a state of other parameters reused the table");
    // And the same parameters from a fresh instance replay the same bits.
    let (mut fresh, _) = instance();
    fresh.restore(&saved).unwrap();
    let (_, fresh_xs) = steps(&mut fresh, 300, 400);
    assert_eq!(fresh_xs, first, "a fresh instance's replay");
}

/// The four spanwise arrays at one time, state and input come from one computation of the
/// distribution, bit for bit the values of a fresh one; a new input, state or time (a set, a
/// step) computes it again; the stations need none.
#[test]
fn spanwise_arrays_share_one_computation_per_state_and_input() {
    for prescribed in [false, true] {
        let settings = Settings {
            prescribed_speed: prescribed,
            ..Settings::default()
        };
        let m = VehicleFmu::build(&settings).unwrap();
        let n = settings.params.aero.strips as usize;
        let x = VehicleFmu::initial_states(&settings);
        let read = |t: f64, x: &VehicleStates, u: f64| -> Vec<Vec<f64>> {
            (0..5)
                .map(|index| {
                    let mut out = vec![0.0; n];
                    m.array_output(t, x, &[u], index, &mut out).unwrap();
                    out
                })
                .collect()
        };
        let bits = |a: &[Vec<f64>]| -> Vec<Vec<u64>> {
            a.iter()
                .map(|v| v.iter().map(|y| y.to_bits()).collect())
                .collect()
        };
        let fresh = |x: &VehicleStates, u: f64| {
            let d = match m.prescribed_speed {
                Some(w) => m.vehicle.spanwise(x[0], w, 0.0),
                None => m.vehicle.spanwise_torque_driven(x[0], x[1], u).unwrap(),
            };
            let stations = m.vehicle.strip_stations();
            bits(&[
                stations,
                d.lift[0].clone(),
                d.lift[1].clone(),
                d.thrust[0].clone(),
                d.thrust[1].clone(),
            ])
        };
        let u = 0.06;
        let first = read(0.0, &x, u);
        assert_eq!(m.spanwise.computations(), 1, "prescribed {prescribed}");
        assert_eq!(bits(&first), fresh(&x, u), "prescribed {prescribed}");
        assert_eq!(bits(&read(0.0, &x, u)), bits(&first));
        assert_eq!(
            m.spanwise.computations(),
            1,
            "the same bits: no new computation"
        );
        let mut moved = x;
        moved[0] += 0.3;
        for (k, (t, x, u)) in [(0.0, x, 0.07), (1e-3, x, 0.07), (1e-3, moved, 0.07)]
            .into_iter()
            .enumerate()
        {
            let again = read(t, &x, u);
            assert_eq!(
                m.spanwise.computations(),
                2 + k as u64,
                "prescribed {prescribed}"
            );
            assert_eq!(bits(&again), fresh(&x, u), "prescribed {prescribed}");
        }
    }
}
