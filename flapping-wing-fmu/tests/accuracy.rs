//! The accuracy of the default co-simulation configuration (host tolerance unset: rtol 1e-8,
//! atol 1e-10): crankAngle and crankWork after the 2 s default experiment at 1 ms steps,
//! torque-driven at the defaults, against the same run at tolerance 1e-12.

use flapping_wing_fmu::VehicleFmu;
use fmi2_slave::instance::{Instance, Quiet};

/// crankAngle [rad] and crankWork [J] after 2 s of 1 ms steps.
fn default_experiment(tolerance: Option<f64>) -> (f64, f64) {
    let mut i = Instance::<VehicleFmu>::new("accuracy", Box::new(Quiet), false);
    i.setup_experiment(tolerance, 0.0, Some(2.0)).unwrap();
    i.enter_initialization_mode().unwrap();
    i.exit_initialization_mode().unwrap();
    for k in 0..2000 {
        i.do_step(k as f64 * 1e-3, 1e-3).unwrap();
    }
    let mut out = [0.0; 2];
    i.get_real(&[50, 74], &mut out).unwrap();
    (out[0], out[1])
}

/// Measured (crankAngle 46.06 rad, crankWork 2.888 J after 2 s): default 1.09e-4 rad and
/// 6.8e-6 J from the tight run; tolerance 1e-10 gives 5.5e-7 rad, 1e-6 gives 5.5e-4 rad, and
/// 1e-12 and 1e-13 agree to 1.3e-8 rad (the stall flips are not located, so the error
/// shrinks about in proportion to the tolerance, not faster). The bounds leave a factor ~3.
#[test]
fn default_tolerance_is_within_3e_4_rad_and_2e_5_j_of_a_tight_run() {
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
    assert!((angle - angle_ref).abs() < 3e-4, "{angle} vs {angle_ref}");
    // The physics does not change with the speed work, only the cost: the tight run agrees
    // with the tight run of the code before it (round 2 of issue 8, 46.05944362743573 rad
    // through fmpy at tolerance 1e-12) to 1e-7 rad (measured 1.2e-8).
    assert!(
        (angle_ref - 46.05944362743573).abs() < 1e-7,
        "tight run {angle_ref} rad moved from the previous code's 46.05944362743573 rad"
    );
    assert!((work - work_ref).abs() < 2e-5, "{work} vs {work_ref}");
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

/// Right-hand-side evaluations and steps per 1 ms doStep of the default experiment, with and
/// without the first stage carried across communication points (docs/performance.md):
/// `cargo test --release -p flapping-wing-fmu --test accuracy -- --ignored --nocapture`.
#[test]
#[ignore]
fn print_evaluations_per_do_step() {
    use flapping_wing_fmu::settings::{crank_torque_start, Settings};
    use fmi2_slave::Model;
    let m = VehicleFmu::build(&Settings::default()).unwrap();
    let u = [crank_torque_start()];
    let opts = fmi2_slave::ode_solver::Options::default();
    for carry in [false, true] {
        let mut x = VehicleFmu::initial_states(&Settings::default());
        let (mut h, mut f_end, mut evals, mut acc, mut rej) = (0.0, None, 0, 0, 0);
        for k in 0..2000 {
            let (t0, t1) = (k as f64 * 1e-3, (k + 1) as f64 * 1e-3);
            let f0 = if carry { f_end } else { None };
            let rhs = |t: f64, x: &[f64; 4]| m.derivatives(t, x, &u);
            let o = fmi2_slave::ode_solver::integrate_from(rhs, t0, x, f0, t1, h, &opts).unwrap();
            (x, h, f_end) = (o.y, o.h_next, o.f_end);
            (evals, acc, rej) = (evals + o.evaluations, acc + o.accepted, rej + o.rejected);
        }
        eprintln!(
            "carry first stage {carry}: {:.2} evaluations, {:.2} accepted, {:.2} rejected steps per doStep",
            evals as f64 / 2000.0,
            acc as f64 / 2000.0,
            rej as f64 / 2000.0
        );
    }
}

/// Where the evaluations per doStep go (docs/performance.md, "Accuracy of the default
/// configuration"): with stall switched off the default experiment takes one Dormand-Prince
/// step per doStep; with it, the number of stall-state changes along the trajectory (sampled
/// every 10 us from a tolerance-1e-11 run) and the time spent sliding on a stall jump:
/// `cargo test --release -p flapping-wing-fmu --test accuracy -- --ignored --nocapture`.
#[test]
#[ignore]
fn print_what_the_stall_flips_cost() {
    use flapping_wing::model::Vehicle;
    use flapping_wing_fmu::settings::{crank_torque_start, Settings};
    use fmi2_slave::ode_solver::{integrate_from, Options};
    use fmi2_slave::Model;
    let u = [crank_torque_start()];
    for stall in [true, false] {
        let mut s = Settings::default();
        if !stall {
            (s.params.aero.stall_angle_min, s.params.aero.stall_angle_max) = (-1000.0, 1000.0);
        }
        let m = VehicleFmu::build(&s).unwrap();
        let mut x = VehicleFmu::initial_states(&s);
        let (mut h, mut f_end, mut evals) = (0.0, None, 0);
        for k in 0..2000 {
            let rhs = |t: f64, x: &[f64; 4]| m.derivatives(t, x, &u);
            let (t0, t1) = (k as f64 * 1e-3, (k + 1) as f64 * 1e-3);
            let o = integrate_from(rhs, t0, x, f_end, t1, h, &Options::default()).unwrap();
            (x, h, f_end, evals) = (o.y, o.h_next, o.f_end, evals + o.evaluations);
        }
        eprintln!(
            "stall {}: {:.2} evaluations per doStep, crankAngle {} rad after 2 s",
            if stall { "on" } else { "off" },
            evals as f64 / 2000.0,
            x[0]
        );
    }
    let s = Settings::default();
    let m = VehicleFmu::build(&s).unwrap();
    let v = Vehicle::new(s.params.clone()).unwrap();
    let opts = Options {
        rtol: 1e-11,
        atol: 1e-13,
        ..Options::default()
    };
    let mut x = VehicleFmu::initial_states(&s);
    let (mut h, mut prev, mut changes, mut sliding) = (0.0, None, 0, 0);
    let mut intervals = std::collections::BTreeSet::new();
    for k in 0..200_000 {
        let rhs = |t: f64, x: &[f64; 4]| m.derivatives(t, x, &u);
        let (t0, t1) = (k as f64 * 1e-5, (k + 1) as f64 * 1e-5);
        let o = integrate_from(rhs, t0, x, None, t1, h, &opts).unwrap();
        (x, h) = (o.y, o.h_next);
        let state = v.stall_state(x[0], x[1], u[0]).unwrap();
        sliding += usize::from(state.is_none());
        if prev.is_some_and(|p| p != state) {
            changes += 1;
            intervals.insert(k / 100);
        }
        prev = Some(state);
    }
    eprintln!(
        "{changes} stall-state changes in 2 s, in {} of the 2000 communication intervals; sliding on a jump {:.1} % of the time",
        intervals.len(),
        sliding as f64 / 2000.0
    );
}

/// What locating the stall flips could save (docs/performance.md, "Not reached"): the
/// stall-state changes of a tight run (found at 10 us, then bisected to 1e-10 s), and the
/// default integration with every step boundary forced onto them, as if an event-located
/// integrator had found them for free: evaluations per doStep and the error after 2 s:
/// `cargo test --release -p flapping-wing-fmu --test accuracy -- --ignored --nocapture`.
#[test]
#[ignore]
fn print_ideal_event_location() {
    use flapping_wing::model::Vehicle;
    use flapping_wing_fmu::settings::{crank_torque_start, Settings};
    use fmi2_slave::ode_solver::{integrate, integrate_from, Options};
    use fmi2_slave::Model;
    let u = [crank_torque_start()];
    let s = Settings::default();
    let m = VehicleFmu::build(&s).unwrap();
    let v = Vehicle::new(s.params.clone()).unwrap();
    let tight = Options {
        rtol: 1e-12,
        atol: 1e-14,
        ..Options::default()
    };
    let rhs = |t: f64, x: &[f64; 4]| m.derivatives(t, x, &u);
    let state = |x: &[f64; 4]| v.stall_state(x[0], x[1], u[0]).unwrap();
    // Changes of the stall state, bisected in time.
    let dt = 1e-5;
    let mut x = VehicleFmu::initial_states(&s);
    let mut events = Vec::new();
    let mut prev = state(&x);
    for k in 0..200_000 {
        let (t0, t1) = (k as f64 * dt, (k + 1) as f64 * dt);
        let x1 = integrate(rhs, t0, x, t1, 0.0, &tight).unwrap().y;
        let now = state(&x1);
        if now != prev {
            let (mut lo, mut hi) = (t0, t1);
            while hi - lo > 1e-10 {
                let mid = 0.5 * (lo + hi);
                let xm = integrate(rhs, t0, x, mid, 0.0, &tight).unwrap().y;
                if state(&xm) == prev {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            events.push(0.5 * (lo + hi));
        }
        (x, prev) = (x1, now);
    }
    let angle_ref = x[0];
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
        x[0] - angle_ref
    );
}
