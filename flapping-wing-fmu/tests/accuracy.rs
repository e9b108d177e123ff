//! The accuracy of the default co-simulation configuration (host tolerance unset: rtol 1e-8,
//! atol 1e-10): crankAngle and crankWork after the 2 s default experiment at 1 ms steps,
//! torque-driven at the defaults, against the same run at tolerance 1e-12.

use flapping_wing::model::Vehicle;
use flapping_wing_fmu::settings::{crank_torque_start, Settings};
use flapping_wing_fmu::stepping::{Counts, Located, COUNTS, LOCATED, TABULATED};
use flapping_wing_fmu::{VehicleFmu, VehicleStates};
use fmi_export::instance::{Instance, Quiet};
use fmi_export::ode_solver::{integrate, integrate_from, Options};
use fmi_export::Model;

/// crankAngle [rad] and crankWork [J] after 2 s of 1 ms steps, torque-driven, as the FMU
/// integrates by default.
fn default_experiment(tolerance: Option<f64>) -> (f64, f64) {
    experiment(false, tolerance, LOCATED.get())
}

/// The co-simulation step holds every strip's stall state within a step and locates the
/// flips (flapping-wing-fmu/src/stepping.rs). Measured (crankAngle 46.06 rad, crankWork
/// 2.888 J after 2 s): default 3.8e-8 rad and 2.4e-9 J from the tight run; tolerance 1e-10
/// gives 5.2e-9 rad, and 1e-12 and 1e-13 agree to 2.6e-11 rad. The FMI layer's integrator
/// (which does not locate the flips; `print_located_vs_layer`) was 1.09e-4 rad and 6.8e-6 J
/// off at the default tolerance. The bounds leave a factor ~8.
#[test]
fn default_tolerance_is_within_3e_7_rad_and_2e_8_j_of_a_tight_run() {
    let (angle, work) = default_experiment(None);
    let (angle_ref, work_ref) = default_experiment(Some(1e-12));
    eprintln!(
        "crankAngle {angle} vs {angle_ref} ({:e} rad), crankWork {work} vs {work_ref} ({:e} J)",
        angle - angle_ref,
        work - work_ref
    );
    assert!(
        angle > 40.0 && work > 2.0,
        "the default run flaps: {angle} rad, {work} J"
    );
    assert!((angle - angle_ref).abs() < 3e-7, "{angle} vs {angle_ref}");
    // The physics does not change with the speed work, only the cost: the tight run agrees
    // with the tight run of the code before it (round 2 of issue 8, 46.05944362743573 rad
    // through fmpy at tolerance 1e-12) to 1e-7 rad (measured 4.6e-9; the layer's integrator
    // converges to 46.0594436230, 1.4e-10 from this one).
    assert!(
        (angle_ref - 46.05944362743573).abs() < 1e-7,
        "tight run {angle_ref} rad moved from the previous code's 46.05944362743573 rad"
    );
    assert!((work - work_ref).abs() < 2e-8, "{work} vs {work_ref}");
    // The tight run is converged: tolerance 1e-13 agrees to 1e-9 rad (measured 2.6e-11). A
    // locator that finds a later end of a held stall state than the first (where a strip's
    // margin dips below zero and back between stages) fails this by 2e-8.
    let (angle_13, _) = default_experiment(Some(1e-13));
    assert!(
        (angle_13 - angle_ref).abs() < 1e-9,
        "tolerance 1e-13: {angle_13} vs 1e-12: {angle_ref}"
    );
}

/// The tolerances' convergence table of the doc comment above:
/// `cargo test --release -p flapping-wing-fmu --test accuracy -- --ignored --nocapture`.
#[test]
#[ignore]
fn print_convergence() {
    for tol in [
        Some(1e-6),
        None,
        Some(1e-10),
        Some(1e-11),
        Some(1e-12),
        Some(1e-13),
    ] {
        let (a, w) = default_experiment(tol);
        eprintln!("{tol:?}: {a:.15} {w:.15}");
    }
}

/// The default experiment's 2000 doSteps of 1 ms through the integrator alone, with the first
/// stage carried across communication points (`carry`) or not: evaluations, accepted and
/// rejected steps per doStep and the final state.
fn integrator_run(s: &Settings, carry: bool) -> ([f64; 3], VehicleStates) {
    let m = VehicleFmu::build(s).unwrap();
    let u = [crank_torque_start()];
    let mut x = VehicleFmu::initial_states(s);
    let (mut h, mut f_end, mut counts) = (0.0, None, [0usize; 3]);
    for k in 0..2000 {
        let (t0, t1) = (k as f64 * 1e-3, (k + 1) as f64 * 1e-3);
        let f0 = if carry { f_end } else { None };
        let rhs = |t: f64, x: &VehicleStates| m.derivatives(t, x, &u);
        let o = integrate_from(rhs, t0, x, f0, t1, h, &Options::default()).unwrap();
        (x, h, f_end) = (o.y, o.h_next, o.f_end);
        for (c, n) in counts
            .iter_mut()
            .zip([o.evaluations, o.accepted, o.rejected])
        {
            *c += n;
        }
    }
    (counts.map(|c| c as f64 / 2000.0), x)
}

/// Right-hand-side evaluations and steps per 1 ms doStep of the default experiment, with and
/// without the first stage carried across communication points (docs/performance.md):
/// `cargo test --release -p flapping-wing-fmu --test accuracy -- --ignored --nocapture`.
#[test]
#[ignore]
fn print_evaluations_per_do_step() {
    for carry in [false, true] {
        let ([evals, acc, rej], _) = integrator_run(&Settings::default(), carry);
        eprintln!(
            "carry first stage {carry}: {evals:.2} evaluations, {acc:.2} accepted, {rej:.2} rejected steps per doStep"
        );
    }
}

/// The tight run (tolerance 1e-12) of the default experiment sampled every 10 us, and where
/// the stall state (`Vehicle::stall_state`) changes along it.
struct StallChanges {
    /// For each change, the sample interval it lies in: its index k (from t = k 1e-5 s) and
    /// the state and stall state at its start.
    changes: Vec<(usize, VehicleStates, Option<[u32; 2]>)>,
    /// Samples at which the acceleration slides on a stall jump.
    sliding: usize,
    /// The state after 2 s.
    end: VehicleStates,
}

/// The tight run's integrator options (tolerance 1e-12).
fn tight() -> Options {
    Options {
        rtol: 1e-12,
        atol: 1e-14,
        ..Options::default()
    }
}

/// The stall state of the default vehicle at `x`.
fn stall_state(v: &Vehicle, x: &VehicleStates) -> Option<[u32; 2]> {
    v.stall_state(x[0], x[1], crank_torque_start()).unwrap()
}

fn stall_changes() -> StallChanges {
    let s = Settings::default();
    let m = VehicleFmu::build(&s).unwrap();
    let v = Vehicle::new(s.params.clone()).unwrap();
    let u = [crank_torque_start()];
    let rhs = |t: f64, x: &VehicleStates| m.derivatives(t, x, &u);
    let opts = tight();
    let mut x = VehicleFmu::initial_states(&s);
    let mut prev = stall_state(&v, &x);
    let (mut changes, mut sliding) = (Vec::new(), 0);
    for k in 0..200_000 {
        let (t0, t1) = (k as f64 * 1e-5, (k + 1) as f64 * 1e-5);
        let x1 = integrate(rhs, t0, x, t1, 0.0, &opts).unwrap().y;
        let now = stall_state(&v, &x1);
        sliding += usize::from(now.is_none());
        if now != prev {
            changes.push((k, x, prev));
        }
        (x, prev) = (x1, now);
    }
    StallChanges {
        changes,
        sliding,
        end: x,
    }
}

/// Where the evaluations per doStep go (docs/performance.md, "Accuracy of the default
/// configuration"): with stall switched off the default experiment takes one Dormand-Prince
/// step per doStep; with it, the number of stall-state changes along the tight run and the
/// time spent sliding on a stall jump:
/// `cargo test --release -p flapping-wing-fmu --test accuracy -- --ignored --nocapture`.
#[test]
#[ignore]
fn print_what_the_stall_flips_cost() {
    for stall in [true, false] {
        let mut s = Settings::default();
        if !stall {
            (s.params.aero.stall_angle_min, s.params.aero.stall_angle_max) = (-1000.0, 1000.0);
        }
        let ([evals, _, _], x) = integrator_run(&s, true);
        eprintln!(
            "stall {}: {evals:.2} evaluations per doStep, crankAngle {} rad after 2 s",
            if stall { "on" } else { "off" },
            x[0]
        );
    }
    let c = stall_changes();
    let intervals: std::collections::BTreeSet<usize> =
        c.changes.iter().map(|&(k, _, _)| k / 100).collect();
    eprintln!(
        "{} stall-state changes in 2 s, in {} of the 2000 communication intervals; sliding on a jump {:.1} % of the time",
        c.changes.len(),
        intervals.len(),
        c.sliding as f64 / 2000.0
    );
}

/// What locating the stall flips could save (docs/performance.md, "Not reached"): the
/// stall-state changes of the tight run bisected to 1e-10 s, and the default integration with
/// every step boundary forced onto them, as if an event-located integrator had found them for
/// free: evaluations per doStep and the error after 2 s:
/// `cargo test --release -p flapping-wing-fmu --test accuracy -- --ignored --nocapture`.
#[test]
#[ignore]
fn print_ideal_event_location() {
    let s = Settings::default();
    let m = VehicleFmu::build(&s).unwrap();
    let v = Vehicle::new(s.params.clone()).unwrap();
    let u = [crank_torque_start()];
    let rhs = |t: f64, x: &VehicleStates| m.derivatives(t, x, &u);
    let c = stall_changes();
    let opts = tight();
    let events: Vec<f64> = c
        .changes
        .iter()
        .map(|&(k, x, prev)| {
            let t0 = k as f64 * 1e-5;
            let (mut lo, mut hi) = (t0, t0 + 1e-5);
            while hi - lo > 1e-10 {
                let mid = 0.5 * (lo + hi);
                let xm = integrate(rhs, t0, x, mid, 0.0, &opts).unwrap().y;
                if stall_state(&v, &xm) == prev {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            0.5 * (lo + hi)
        })
        .collect();
    // The default integration with the step boundaries forced onto the changes.
    let opts = Options::default();
    let mut x = VehicleFmu::initial_states(&s);
    let (mut h, mut f_end, mut evals, mut next) = (0.0, None, 0, 0);
    for k in 0..2000 {
        let (t0, t1) = (k as f64 * 1e-3, (k + 1) as f64 * 1e-3);
        let mut t = t0;
        while next < events.len() && events[next] < t1 {
            let o = integrate_from(rhs, t, x, f_end, events[next], h, &opts).unwrap();
            // The right-hand side changes at the event: no first stage carried over.
            (x, h, f_end, t, evals) = (o.y, o.h_next, None, events[next], evals + o.evaluations);
            next += 1;
        }
        let o = integrate_from(rhs, t, x, f_end, t1, h, &opts).unwrap();
        (x, h, f_end, evals) = (o.y, o.h_next, o.f_end, evals + o.evaluations);
    }
    eprintln!(
        "{} stall-state changes; with the steps forced onto them: {:.2} evaluations per doStep, crankAngle off by {:e} rad from the tight run",
        events.len(),
        evals as f64 / 2000.0,
        x[0] - c.end[0]
    );
}

/// crankAngle [rad] and crankWork [J] after the 2 s default experiment at `tolerance`, at
/// the prescribed speed or torque-driven, with the located integration for the drives in
/// `located` (prescribed speed, torque-driven) and the FMI layer's otherwise.
fn experiment(prescribed: bool, tolerance: Option<f64>, located: Located) -> (f64, f64) {
    let before = LOCATED.replace(located);
    let mut i = Instance::<VehicleFmu>::new("accuracy", Box::new(Quiet), false);
    i.setup_experiment(tolerance, 0.0, Some(2.0)).unwrap();
    i.set_boolean(&[200], &[prescribed]).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    for k in 0..2000 {
        i.do_step(k as f64 * 1e-3, 1e-3).unwrap();
    }
    let mut out = [0.0; 2];
    i.get_real(&[50, 74], &mut out).unwrap();
    LOCATED.set(before);
    (out[0], out[1])
}

/// The prescribed-speed crank takes the revolution table (stepping::step_prescribed): its
/// crank work (the integral of loadTorque over the crank angle, which jumps where a strip's
/// stall state flips) after the 2 s default experiment at the default tolerance is within
/// 1e-9 J of the tolerance-1e-12 run (measured 4.0e-11 J); that agrees with the located
/// integration of the same states at tolerance 1e-12 (Dormand-Prince with the stall states
/// held, as before the table) to 1e-10 J (measured 6.5e-13 J) and with the FMI layer's
/// integrator at tolerance 1e-12 to 2e-9 J (measured 4.8e-10 J; the layer's integrator at
/// the default tolerance is 7.4e-6 J off).
#[test]
fn prescribed_speed_is_within_1e_9_j_of_a_tight_run() {
    let tabulated = |on: bool, tolerance| {
        let before = TABULATED.replace(on);
        let r = experiment(true, tolerance, (true, false));
        TABULATED.set(before);
        r
    };
    let (angle, work) = tabulated(true, None);
    let (angle_ref, work_ref) = tabulated(true, Some(1e-12));
    let (_, work_located) = tabulated(false, Some(1e-12));
    let (_, work_located_default) = tabulated(false, None);
    let (_, work_layer) = experiment(true, Some(1e-12), (false, false));
    let (_, work_layer_default) = experiment(true, None, (false, false));
    eprintln!(
        "crankWork {work} vs {work_ref} ({:e} J), located {work_located} ({:e} J; default {:e} J off), layer {work_layer} ({:e} J), layer default {:e} J off",
        work - work_ref,
        work_ref - work_located,
        work_located_default - work_located,
        work_ref - work_layer,
        work_layer_default - work_layer
    );
    // 2 s at 2 pi f from the start angle: the angle is exact.
    assert!((angle - angle_ref).abs() < 1e-12, "{angle} vs {angle_ref}");
    assert!(work > 1.0, "the crank does work: {work} J");
    assert!((work - work_ref).abs() < 1e-9, "{work} vs {work_ref}");
    assert!(
        (work_ref - work_located).abs() < 1e-10,
        "{work_ref} vs {work_located}"
    );
    assert!(
        (work_ref - work_layer).abs() < 2e-9,
        "{work_ref} vs {work_layer}"
    );
}

/// Torque-driven, the located integration and the FMI layer's integrator after the 2 s
/// default experiment at several tolerances (docs/performance.md, "Round 4"):
/// `cargo test --release -p flapping-wing-fmu --test accuracy print_located_vs_layer --
/// --ignored --nocapture`.
#[test]
#[ignore]
fn print_located_vs_layer() {
    for tol in [None, Some(1e-10), Some(1e-12), Some(1e-13)] {
        let (a, w) = experiment(false, tol, (true, true));
        let (a_layer, w_layer) = experiment(false, tol, (true, false));
        eprintln!(
            "{tol:?}: located {a:.12} rad {w:.12} J, layer {a_layer:.12} rad {w_layer:.12} J"
        );
    }
}

/// The located integration's work per doStep over the 2 s default experiment, at 20 and 80
/// strips: evaluations, steps, located switches (docs/performance.md, "Round 4"):
/// `cargo test --release -p flapping-wing-fmu --test accuracy print_located_counts --
/// --ignored --nocapture`.
#[test]
#[ignore]
fn print_located_counts() {
    for strips in [20.0, 80.0] {
        COUNTS.set(Counts::ZERO);
        let mut i = Instance::<VehicleFmu>::new("accuracy", Box::new(Quiet), false);
        i.setup_experiment(None, 0.0, Some(2.0)).unwrap();
        let strips_vr = flapping_wing_fmu::variables::by_name("strips").unwrap().vr;
        i.set_integer(&[strips_vr], &[strips as i32]).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
        for k in 0..2000 {
            i.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        }
        let c = COUNTS.get();
        let n = c.do_steps as f64;
        eprintln!(
            "strips {strips}: per doStep {:.2} evaluations, {:.3} accepted / {:.3} rejected steps, {:.3} switches ({} in 2 s)",
            c.evaluations as f64 / n,
            c.accepted as f64 / n,
            c.rejected as f64 / n,
            c.switches as f64 / n,
            c.switches
        );
    }
}

/// Evaluations per simulated millisecond against the communication step (docs/performance.md,
/// "Round 5"): the located integration takes steps up to the communication step, and longer
/// communication steps save evaluations but lose accuracy. Also with stall switched off and at
/// prescribed speed. `cargo test --release -p flapping-wing-fmu --test accuracy
/// print_counts_by_communication_step -- --ignored --nocapture`.
#[test]
#[ignore]
fn print_counts_by_communication_step() {
    let runs: [(f64, bool, bool); 9] = [
        (1e-3, false, false),
        (2e-3, false, false),
        (1e-2, false, false),
        (1e-1, false, false),
        (1e-3, true, false),
        (1e-2, true, false),
        (1e-1, true, false),
        (1e-3, false, true),
        (1e-2, false, true),
    ];
    for (h, stall_off, prescribed) in runs {
        COUNTS.set(Counts::ZERO);
        let mut i = Instance::<VehicleFmu>::new("accuracy", Box::new(Quiet), false);
        i.setup_experiment(None, 0.0, Some(2.0)).unwrap();
        i.set_boolean(&[200], &[prescribed]).unwrap();
        if stall_off {
            for (name, x) in [("stallAngleMin", -1000.0), ("stallAngleMax", 1000.0)] {
                let vr = flapping_wing_fmu::variables::by_name(name).unwrap().vr;
                i.set_real(&[vr], &[x]).unwrap();
            }
        }
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
        let n = (2.0 / h).round() as u64;
        for k in 0..n {
            i.do_step(k as f64 * h, h).unwrap();
        }
        let mut out = [0.0; 2];
        i.get_real(&[50, 74], &mut out).unwrap();
        let c = COUNTS.get();
        let per_ms = |x: u64| x as f64 / 2000.0;
        eprintln!(
            "step {h} s, stall off {stall_off}, prescribed {prescribed}: per ms {:.2} evaluations, \
             {:.3} accepted / {:.3} rejected steps, {:.3} switches; crankAngle {} rad, crankWork {} J",
            per_ms(c.evaluations),
            per_ms(c.accepted),
            per_ms(c.rejected),
            per_ms(c.switches),
            out[0],
            out[1]
        );
    }
}

/// Evaluations per doStep of the default experiment with the motor torque held and with a
/// new one before every doStep (a coupled host; 0.0627 + 1e-4 sin(0.01 k) N m): 10.17 and
/// 11.11 (the first stage is then not carried over). `cargo test --release -p
/// flapping-wing-fmu --test accuracy print_counts_with_a_changing_input -- --ignored
/// --nocapture`.
#[test]
#[ignore]
fn print_counts_with_a_changing_input() {
    for vary in [false, true] {
        COUNTS.set(Counts::ZERO);
        let mut i = Instance::<VehicleFmu>::new("accuracy", Box::new(Quiet), false);
        i.setup_experiment(None, 0.0, Some(2.0)).unwrap();
        i.enter_initialization_mode().unwrap();
        i.exit_initialization_mode().unwrap();
        for k in 0..2000 {
            if vary {
                let u = crank_torque_start() + 1e-4 * libm::sin(k as f64 * 0.01);
                i.set_real(&[flapping_wing_fmu::variables::VR_CRANK_TORQUE], &[u])
                    .unwrap();
            }
            i.do_step(k as f64 * 1e-3, 1e-3).unwrap();
        }
        let c = COUNTS.get();
        let per = |x: u64| x as f64 / c.do_steps as f64;
        eprintln!(
            "new torque every doStep {vary}: per doStep {:.2} evaluations, {:.3} accepted / \
             {:.3} rejected steps, {:.3} switches",
            per(c.evaluations),
            per(c.accepted),
            per(c.rejected),
            per(c.switches)
        );
    }
}
