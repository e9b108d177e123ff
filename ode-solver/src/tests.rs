//! Tests of the Dormand-Prince integrator. Every tolerance is stated next to its assertion with
//! the reasoning behind it; measured values (printed with `--nocapture`) are in the comments.

use super::dopri5;
use super::*;
use std::convert::Infallible;

fn opts(rtol: f64, atol: f64) -> Options {
    Options {
        rtol,
        atol,
        ..Options::default()
    }
}

/// Integrates y' = lambda * y, y(0) = 1 over [0, t_end]; returns (relative error, outcome).
fn linear(lambda: f64, t_end: f64, rtol: f64) -> (f64, Outcome<1>) {
    let out = integrate(
        |_t, y: &[f64; 1]| Ok::<_, Infallible>([lambda * y[0]]),
        0.0,
        [1.0],
        t_end,
        0.0,
        // Essentially pure relative control (y stays above e^-15 ≈ 3e-7 >> 1e-20).
        &opts(rtol, 1e-20),
    )
    .expect("linear problem integrates");
    let exact = libm::exp(lambda * t_end);
    ((out.y[0] - exact).abs() / exact, out)
}

#[test]
fn exponential_decay_error_bounded_by_tolerance() {
    for rtol in [1e-6, 1e-8, 1e-10] {
        let (rel, out) = linear(-1.0, 5.0, rtol);
        println!("y'=-y rtol={rtol:e}: rel err {rel:e}, {out:?}");
        // Each accepted step has an estimated local error of at most ~rtol * |y| (the error
        // test), and the decay damps earlier errors, so the relative global error stays of
        // the order of rtol; 10 * rtol leaves room for the estimate being only an estimate.
        assert!(rel < 10.0 * rtol, "rtol {rtol:e}: relative error {rel:e}");
        assert_eq!(
            out.evaluations,
            6 * (out.accepted + out.rejected) + 2,
            "FSAL: 6 per step, plus f(t0) and the initial-step probe"
        );
    }
}

#[test]
fn linear_problems_error_bounded_and_converges() {
    for lambda in [-3.0, -0.5, 0.5, 1.0] {
        let t_end = 5.0;
        let (coarse, _) = linear(lambda, t_end, 1e-6);
        let (fine, out) = linear(lambda, t_end, 1e-10);
        println!("lambda={lambda}: rel err {coarse:e} (1e-6), {fine:e} (1e-10), {out:?}");
        // For growing solutions a relative error is carried along without damping, so the
        // global relative error is bounded by the sum of the local ones: steps * rtol.
        // For these smooth problems it is far smaller; 10 * rtol * (1 + |lambda| t_end) is a
        // bound that still fails on a wrong coefficient (errors ~h^2 or worse).
        let bound = |rtol: f64| 10.0 * rtol * (1.0 + lambda.abs() * t_end);
        assert!(coarse < bound(1e-6), "lambda {lambda}: {coarse:e}");
        assert!(fine < bound(1e-10), "lambda {lambda}: {fine:e}");
        // Tolerance proportionality: h ∝ rtol^(1/5) (4th-order estimate) and the propagated
        // 5th-order error ∝ h^5, so the error is roughly ∝ rtol; four decades of rtol must
        // buy at least two decades of error (measured: about four).
        assert!(
            fine < coarse / 100.0,
            "lambda {lambda}: {fine:e} vs {coarse:e}"
        );
    }
}

#[test]
fn harmonic_oscillator_energy_and_phase_after_ten_periods() {
    let t_end = 10.0 * std::f64::consts::TAU;
    let mut errors = Vec::new();
    for rtol in [1e-6, 1e-9] {
        let out = integrate(
            |_t, y: &[f64; 2]| Ok::<_, Infallible>([y[1], -y[0]]),
            0.0,
            [1.0, 0.0],
            t_end,
            0.0,
            &opts(rtol, rtol),
        )
        .expect("oscillator integrates");
        let [x, v] = out.y;
        let energy_err = (0.5 * (x * x + v * v) - 0.5).abs();
        // Phase of (x, v) = (cos t, -sin t) after ten whole periods is 0.
        let phase_err = libm::atan2(-v, x).abs();
        println!(
            "oscillator rtol={rtol:e}: energy err {energy_err:e}, phase err {phase_err:e}, {out:?}"
        );
        // The flow is an isometry, so global errors are at most the sum of local ones; the
        // error test keeps each local error below ~ (rtol + atol) per unit amplitude, hence
        // |state error| <= steps * 2 * rtol. Energy error <= that (amplitude 1) and the
        // phase error <= that too (radians at radius 1).
        let bound = out.accepted as f64 * 2.0 * rtol;
        assert!(
            energy_err < bound,
            "rtol {rtol:e}: energy {energy_err:e} > {bound:e}"
        );
        assert!(
            phase_err < bound,
            "rtol {rtol:e}: phase {phase_err:e} > {bound:e}"
        );
        errors.push(((x - 1.0).abs() + v.abs(), out.accepted));
    }
    // Convergence: three decades of rtol must reduce the state error by at least two.
    assert!(errors[1].0 < errors[0].0 / 100.0, "{errors:?}");
}

/// Kepler problem (mu = 1, a = 1) from perihelion with eccentricity `e`; the exact state at
/// time t from Kepler's equation E - e sin E = t.
fn kepler_exact(e: f64, t: f64) -> [f64; 4] {
    let mut ecc_anom = t;
    // Newton converges from E = t for e = 0.5 in a handful of iterations; 50 is plenty.
    for _ in 0..50 {
        ecc_anom -= (ecc_anom - e * libm::sin(ecc_anom) - t) / (1.0 - e * libm::cos(ecc_anom));
    }
    let (s, c) = libm::sincos(ecc_anom);
    let b = (1.0 - e * e).sqrt();
    let rate = 1.0 / (1.0 - e * c);
    [c - e, b * s, -s * rate, b * c * rate]
}

fn kepler_rhs(_t: f64, y: &[f64; 4]) -> Result<[f64; 4], Infallible> {
    let r2 = y[0] * y[0] + y[1] * y[1];
    let r3 = r2 * r2.sqrt();
    Ok([y[2], y[3], -y[0] / r3, -y[1] / r3])
}

fn max_abs_diff(a: &[f64; 4], b: &[f64; 4]) -> f64 {
    a.iter()
        .zip(b)
        .map(|(x, y)| (x - y).abs())
        .fold(0.0, f64::max)
}

/// One fixed step of the bare method from the exact state at `t`.
fn kepler_one_step(e: f64, t: f64, h: f64) -> dopri5::Trial<4> {
    let y = kepler_exact(e, t);
    let mut f = kepler_rhs;
    let k1 = f(t, &y).unwrap_or_else(|never| match never {});
    let mut evals = 0;
    let trial = dopri5::step(&mut f, t, &y, &k1, h, t + h, &mut evals).expect("finite step");
    assert_eq!(evals, 6);
    trial
}

#[test]
fn order_of_the_tableau_on_a_nonlinear_system() {
    // Kepler with e = 0.5 is nonlinear and 4-dimensional, so it exercises the order
    // conditions that a scalar linear test cannot (those only check the stability
    // polynomial). Steps h, h/2, h/4 from the same exact state at t = 2.9 (near aphelion,
    // where h = 0.04..0.16 is already asymptotic but the 5th-order local error is still well
    // above roundoff; near perihelion the same ratios need h so small that roundoff wins):
    //  - the local error of the 5th-order result is C h^6: halving h divides it by 64;
    //  - the embedded estimate y5 - y4 is dominated by the 4th-order error C' h^5: ratio 32.
    // Measured: 64.09, 64.02 and 31.89, 31.98. A wrong coefficient drops the order and
    // halves the ratio (or worse), so a +-10 % window around the ideal value is decisive.
    let (e, t) = (0.5, 2.9);
    let mut local = Vec::new();
    let mut estimate = Vec::new();
    for h in [0.16, 0.08, 0.04] {
        let trial = kepler_one_step(e, t, h);
        local.push(max_abs_diff(&trial.y_new, &kepler_exact(e, t + h)));
        estimate.push(trial.err.iter().map(|x| x.abs()).fold(0.0, f64::max));
    }
    for i in 0..2 {
        let r_local = local[i] / local[i + 1];
        let r_est = estimate[i] / estimate[i + 1];
        println!("halving {i}: local error {:e} -> {:e} ratio {r_local:.2}; estimate {:e} -> {:e} ratio {r_est:.2}",
            local[i], local[i + 1], estimate[i], estimate[i + 1]);
        assert!(
            (0.9 * 64.0..1.1 * 64.0).contains(&r_local),
            "local ratio {r_local}"
        );
        assert!(
            (0.9 * 32.0..1.1 * 32.0).contains(&r_est),
            "estimate ratio {r_est}"
        );
    }

    // Global error with fixed steps over [2, 4] (around aphelion): order 5, halving h
    // divides it by 32.
    let (ta, tb) = (2.0, 4.0);
    let global = |n: usize| {
        let h = (tb - ta) / n as f64;
        let mut f = kepler_rhs;
        let mut y = kepler_exact(e, ta);
        let mut evals = 0;
        for i in 0..n {
            let t = ta + i as f64 * h;
            let k1 = f(t, &y).unwrap_or_else(|never| match never {});
            y = dopri5::step(&mut f, t, &y, &k1, h, t + h, &mut evals)
                .expect("finite step")
                .y_new;
        }
        max_abs_diff(&y, &kepler_exact(e, tb))
    };
    let (g1, g2, g3) = (global(10), global(20), global(40));
    println!(
        "fixed-step global errors {g1:e} {g2:e} {g3:e}: ratios {:.2} {:.2}",
        g1 / g2,
        g2 / g3
    );
    for r in [g1 / g2, g2 / g3] {
        assert!((0.85 * 32.0..1.15 * 32.0).contains(&r), "global ratio {r}");
    }
}

#[test]
fn fixed_step_global_error_after_integrate_matches_expectations() {
    // integrate() on the Kepler problem (nonlinear, 4 states) over one full orbit (2 pi s):
    // the adaptive result must meet the same kind of bound as the linear problems.
    let t_end = std::f64::consts::TAU;
    let out = integrate(
        kepler_rhs,
        0.0,
        kepler_exact(0.5, 0.0),
        t_end,
        0.0,
        &opts(1e-9, 1e-12),
    )
    .expect("Kepler integrates");
    let err = max_abs_diff(&out.y, &kepler_exact(0.5, t_end));
    println!("Kepler e=0.5 one orbit rtol 1e-9: max error {err:e}, {out:?}");
    // Sum of local errors, each <= ~rtol * |y| (|y| <= 2 here): steps * 2e-9.
    assert!(err < out.accepted as f64 * 2e-9, "error {err:e}");
}

#[test]
fn lands_exactly_on_t_end_and_never_evaluates_outside_the_interval() {
    // 1000 communication steps of 1 ms, each ending at k * 1e-3 computed independently of
    // the previous end (as an FMU master does), versus one call over [0, 1].
    let rhs = |_t: f64, y: &[f64; 2]| Ok::<_, Infallible>([y[1], -y[0]]);
    let o = opts(1e-10, 1e-12);
    let mut y = [1.0, 0.0];
    let mut t = 0.0;
    let mut h = 0.0;
    let mut total_steps = 0;
    for k in 1..=1000 {
        let t_end = k as f64 * 1e-3;
        let (mut lo, mut hi) = (f64::INFINITY, f64::NEG_INFINITY);
        let out = integrate(
            |tt, yy: &[f64; 2]| {
                lo = lo.min(tt);
                hi = hi.max(tt);
                rhs(tt, yy)
            },
            t,
            y,
            t_end,
            h,
            &o,
        )
        .expect("step integrates");
        // FSAL evaluates f at the end of the last step, so the largest time f saw is the end
        // time the solver reached: it must be t_end bit for bit, and nothing before t.
        assert_eq!(hi.to_bits(), t_end.to_bits(), "call {k}: ended at {hi}");
        assert_eq!(lo.to_bits(), t.to_bits(), "call {k}: started at {lo}");
        assert!(out.h_next > 0.0 && out.h_next.is_finite());
        total_steps += out.accepted + out.rejected;
        y = out.y;
        t = t_end;
        h = out.h_next;
    }
    let one = integrate(rhs, 0.0, [1.0, 0.0], 1.0, 0.0, &o).expect("one call");
    let diff = (y[0] - one.y[0]).abs().max((y[1] - one.y[1]).abs());
    let exact = (libm::cos(1.0_f64) - y[0])
        .abs()
        .max((-(libm::sin(1.0_f64)) - y[1]).abs());
    println!("1000 calls: {total_steps} steps, diff to one call {diff:e}, error {exact:e}; one call {one:?}");
    // 1 ms is far below the tolerance-driven step (~0.03 s for the single call), so each
    // call is a single step of exactly its interval ...
    assert_eq!(total_steps, 1000);
    // ... with local error ~ h^6 / 600 ≈ 2e-21, i.e. roundoff (1000 steps * ~1e-16):
    // the chained result is at roundoff level (measured 9e-16) ...
    assert!(exact < 1e-12, "chained error {exact:e}");
    // ... and the single call within its worst-case bound steps * 2 * rtol (measured 7e-12).
    let bound = one.accepted as f64 * 2.0 * 1e-10;
    assert!(diff < bound, "chained vs single call {diff:e} > {bound:e}");

    // An awkward interval whose length is not representable, single call: exact landing.
    let t_end = 0.1 + 0.2; // 0.30000000000000004
    let mut hi = f64::NEG_INFINITY;
    let out = integrate(
        |tt, yy: &[f64; 2]| {
            hi = hi.max(tt);
            rhs(tt, yy)
        },
        0.1,
        [1.0, 0.0],
        t_end,
        0.013,
        &o,
    )
    .expect("integrates");
    assert_eq!(hi.to_bits(), t_end.to_bits());
    assert!(out.accepted > 1);

    // A pair where t0 + (t_end - t0) rounds to 28.595266835111232 != t_end: the solver must
    // not compute the end as t + h. y' = 1 has zero error estimate, so this is one step.
    let (t0, t_end) = (0.09103770695709379, 28.59526683511123);
    assert_ne!(
        t0 + (t_end - t0),
        t_end,
        "the pair must exhibit the rounding"
    );
    let mut seen = Vec::new();
    let out = integrate(
        |tt, _y: &[f64; 1]| {
            seen.push(tt);
            Ok::<_, Infallible>([1.0])
        },
        t0,
        [0.0],
        t_end,
        100.0,
        &o,
    )
    .expect("integrates");
    assert_eq!(out.accepted, 1);
    assert!(
        seen.iter().all(|&tt| (t0..=t_end).contains(&tt)),
        "{seen:?}"
    );
    assert_eq!(seen.last().map(|x| x.to_bits()), Some(t_end.to_bits()));
    assert!((out.y[0] - (t_end - t0)).abs() < 1e-13);
}

#[test]
fn h_next_is_the_controller_proposal_not_the_cut_final_step() {
    // y' = -y over [0, 1] with a huge first trial step: the controller settles on ~0.2 s
    // steps (rtol 1e-6, see the decay test), and the last step is cut to fit. h_next must not
    // be the cut step: passing it on should let the next call take about as big steps.
    let rhs = |_t: f64, y: &[f64; 1]| Ok::<_, Infallible>([-y[0]]);
    let o = opts(1e-6, 1e-9);
    let first = integrate(rhs, 0.0, [1.0], 1.0, 0.0, &o).expect("first");
    let second = integrate(rhs, 1.0, first.y, 3.0, first.h_next, &o).expect("second");
    println!("first {first:?}\nsecond {second:?}");
    assert!(first.h_next > 0.05, "h_next {}", first.h_next);
    // Zero rejections: a sensible h_next is accepted straight away.
    assert_eq!(second.rejected, 0);
    // h_max is respected by h_next.
    let capped =
        integrate(rhs, 0.0, [1.0], 1.0, 0.0, &Options { h_max: 0.01, ..o }).expect("capped");
    assert!(capped.h_next <= 0.01);
    assert!(
        capped.accepted >= 100,
        "h_max 0.01 over 1 s needs >= 100 steps"
    );
}

#[test]
fn zero_length_interval_returns_y0_without_evaluating() {
    let mut calls = 0;
    let out = integrate(
        |_t, y: &[f64; 2]| {
            calls += 1;
            Ok::<_, Infallible>(*y)
        },
        2.5,
        [1.0, -2.0],
        2.5,
        0.1,
        &Options::default(),
    )
    .expect("empty interval");
    assert_eq!(calls, 0);
    assert_eq!(out.y, [1.0, -2.0]);
    assert_eq!((out.accepted, out.rejected, out.evaluations), (0, 0, 0));
    assert_eq!(out.h_next, 0.1);
}

#[test]
fn rhs_error_reports_last_accepted_state() {
    let out = integrate(
        |t, y: &[f64; 1]| {
            if t > 0.5 {
                Err(format!("crank jammed at {t}"))
            } else {
                Ok([-y[0]])
            }
        },
        0.0,
        [1.0],
        2.0,
        0.0,
        &opts(1e-8, 1e-10),
    );
    println!("{out:?}");
    match out {
        Err(SolverError::Rhs { t, message, y }) => {
            // The solver halves the failing step RHS_RETRIES times, so it ends at an accepted
            // time <= 0.5 (f errors after 0.5) and not far before it: within one accepted
            // step (< 0.1 s at rtol 1e-8, see the decay test).
            assert!(t <= 0.5 && t > 0.4, "last accepted t = {t}");
            assert!(message.starts_with("crank jammed at "), "{message}");
            // The reported state is the solution at t (rtol 1e-8: relative error < 1e-7).
            assert_eq!(y.len(), 1);
            assert!((y[0] - libm::exp(-t)).abs() < 1e-7, "y = {y:?} at t = {t}");
        }
        other => panic!("expected Rhs error, got {other:?}"),
    }
    // An error at the very first evaluation reports t0 and y0.
    let err = integrate(
        |_t, _y: &[f64; 1]| Err::<[f64; 1], _>("no"),
        1.0,
        [3.0],
        2.0,
        0.0,
        &Options::default(),
    )
    .expect_err("fails at once");
    assert_eq!(
        err,
        SolverError::Rhs {
            t: 1.0,
            message: "no".into(),
            y: vec![3.0]
        }
    );
    assert_eq!(err.last_time(), Some(1.0));
}

#[test]
fn blow_up_fails_quickly() {
    // y' = y^2, y(0) = 1: y = 1 / (1 - t), infinite at t = 1. No integrator can pass t = 1.
    let mut calls = 0usize;
    let res = integrate(
        |_t, y: &[f64; 1]| {
            calls += 1;
            Ok::<_, Infallible>([y[0] * y[0]])
        },
        0.0,
        [1.0],
        2.0,
        0.0,
        &Options::default(),
    );
    println!("blow-up: {res:?}, {calls} evaluations");
    let err = res.expect_err("cannot pass the singularity");
    assert!(
        matches!(
            err,
            SolverError::StepSizeTooSmall { .. }
                | SolverError::NonFinite { .. }
                | SolverError::TooManySteps { .. }
        ),
        "{err:?}"
    );
    let t = err.last_time().expect("has a time");
    // The discrete solution's singularity sits where the true one does up to the global
    // error (measured: stopped at 1 + 5e-10 with y ≈ 5e14), so it stops within 1e-6 of t = 1.
    assert!((t - 1.0).abs() < 1e-6, "stopped at {t}");
    // "Quickly": bounded by max_steps (100 000 steps = 600 000 evaluations) by construction;
    // in practice the step shrinks geometrically towards t = 1 and h_min is hit after a few
    // hundred steps.
    assert!(calls < 10_000, "{calls} evaluations");
}

#[test]
fn non_finite_derivative_is_rejected_then_reported() {
    // f is NaN beyond t = 0.5: trial steps crossing it are cut by 4 until h < h_min.
    let res = integrate(
        |t, y: &[f64; 1]| Ok::<_, Infallible>(if t > 0.5 { [f64::NAN] } else { [-y[0]] }),
        0.0,
        [1.0],
        1.0,
        0.0,
        &Options {
            h_min: 1e-6,
            ..Options::default()
        },
    );
    println!("{res:?}");
    match res {
        Err(SolverError::NonFinite { t, y }) => {
            // Cutting by 4 down to h_min = 1e-6 gets within ~4e-6 of 0.5.
            assert!(t <= 0.5 && t > 0.5 - 1e-4, "t = {t}");
            assert!((y[0] - libm::exp(-t)).abs() < 1e-6);
        }
        other => panic!("expected NonFinite, got {other:?}"),
    }
    // A non-finite derivative at the start is reported at once.
    let res = integrate(
        |_t, _y: &[f64; 1]| Ok::<_, Infallible>([f64::INFINITY]),
        0.0,
        [1.0],
        1.0,
        0.0,
        &Options::default(),
    );
    assert_eq!(
        res,
        Err(SolverError::NonFinite {
            t: 0.0,
            y: vec![1.0]
        })
    );
}

#[test]
fn max_steps_limits_the_work() {
    let mut calls = 0usize;
    let res = integrate(
        |_t, y: &[f64; 2]| {
            calls += 1;
            Ok::<_, Infallible>([y[1], -y[0]])
        },
        0.0,
        [1.0, 0.0],
        1000.0,
        0.0,
        &Options {
            max_steps: 10,
            ..Options::default()
        },
    );
    match res {
        Err(SolverError::TooManySteps { t, steps, y }) => {
            assert_eq!(steps, 10);
            assert!(t > 0.0 && t < 1000.0);
            assert_eq!(y.len(), 2);
        }
        other => panic!("expected TooManySteps, got {other:?}"),
    }
    // 10 steps * 6 + f(t0) + initial-step probe.
    assert_eq!(calls, 62);
}

#[test]
fn invalid_requests_are_rejected_with_a_message() {
    let d = Options::default();
    let ok = |_t: f64, y: &[f64; 1]| Ok::<_, Infallible>(*y);
    let cases: Vec<(&str, f64, [f64; 1], f64, Options)> = vec![
        ("end before start", 1.0, [0.0], 0.5, d),
        ("NaN t0", f64::NAN, [0.0], 1.0, d),
        ("infinite t_end", 0.0, [0.0], f64::INFINITY, d),
        ("overflowing interval", -f64::MAX, [0.0], f64::MAX, d),
        ("NaN y0", 0.0, [f64::NAN], 1.0, d),
        (
            "negative rtol",
            0.0,
            [0.0],
            1.0,
            Options { rtol: -1e-6, ..d },
        ),
        (
            "negative atol",
            0.0,
            [0.0],
            1.0,
            Options { atol: -1e-6, ..d },
        ),
        (
            "NaN rtol",
            0.0,
            [0.0],
            1.0,
            Options {
                rtol: f64::NAN,
                ..d
            },
        ),
        (
            "both tolerances zero",
            0.0,
            [0.0],
            1.0,
            Options {
                rtol: 0.0,
                atol: 0.0,
                ..d
            },
        ),
        ("zero h_min", 0.0, [0.0], 1.0, Options { h_min: 0.0, ..d }),
        (
            "negative h_min",
            0.0,
            [0.0],
            1.0,
            Options { h_min: -1.0, ..d },
        ),
        (
            "NaN h_max",
            0.0,
            [0.0],
            1.0,
            Options {
                h_max: f64::NAN,
                ..d
            },
        ),
        (
            "h_max below h_min",
            0.0,
            [0.0],
            1.0,
            Options {
                h_min: 1e-3,
                h_max: 1e-4,
                ..d
            },
        ),
        (
            "zero max_steps",
            0.0,
            [0.0],
            1.0,
            Options { max_steps: 0, ..d },
        ),
    ];
    for (name, t0, y0, t_end, o) in cases {
        match integrate(ok, t0, y0, t_end, 0.0, &o) {
            Err(e @ SolverError::InvalidRequest(_)) => {
                assert_eq!(e.last_time(), None);
                let text = e.to_string();
                assert!(
                    text.starts_with("invalid integration request: ") && text.len() > 35,
                    "{name}: {text}"
                );
            }
            other => panic!("{name}: expected InvalidRequest, got {other:?}"),
        }
    }
    // A non-positive or non-finite h_start is not an error: it asks for an automatic step.
    for h_start in [0.0, -1.0, f64::NAN, f64::INFINITY] {
        integrate(ok, 0.0, [1.0], 1.0, h_start, &d).expect("automatic first step");
    }
}

#[test]
fn van_der_pol_mu5_completes_in_reasonable_steps() {
    // x'' - mu (1 - x^2) x' + x = 0, mu = 5, from (2, 0) over 20 s (about 1.8 relaxation
    // periods of ~11.4 s). Mildly stiff: on the slow branches the Jacobian has an eigenvalue
    // ~ -mu (x^2 - 1) ≈ -15 at |x| = 2, and DOPRI5's stability interval on the negative axis
    // is ~3.3, so h <= ~0.2 there: >= ~100 steps from stability alone; the fast jumps need
    // accuracy-limited small steps. 2000 steps is a generous ceiling that a broken controller
    // (no growth, or stuck at h_min) exceeds by far.
    let mu = 5.0;
    let out = integrate(
        |_t, y: &[f64; 2]| Ok::<_, Infallible>([y[1], mu * (1.0 - y[0] * y[0]) * y[1] - y[0]]),
        0.0,
        [2.0, 0.0],
        20.0,
        0.0,
        &opts(1e-6, 1e-8),
    )
    .expect("Van der Pol integrates");
    println!("Van der Pol mu=5: {out:?}");
    assert!(out.accepted + out.rejected < 2000, "{out:?}");
    // Consistency with a tight-tolerance reference: rtol 1e-6 over a relaxation oscillation
    // (phase errors are amplified at the jumps) -> agree to 1e-3.
    let reference = integrate(
        |_t, y: &[f64; 2]| Ok::<_, Infallible>([y[1], mu * (1.0 - y[0] * y[0]) * y[1] - y[0]]),
        0.0,
        [2.0, 0.0],
        20.0,
        0.0,
        &opts(1e-12, 1e-14),
    )
    .expect("reference");
    let d = (out.y[0] - reference.y[0]).abs();
    println!("reference {reference:?}, |dx| = {d:e}");
    assert!(d < 1e-3, "|dx| = {d:e}");
}

#[test]
fn rhs_error_in_trial_is_retried_with_halved_steps() {
    // f fails only for states far from the solution (a trial that overshoots): here for any
    // y[0] < 0.3, which a big first step on y' = -y from 1 produces, but the true solution
    // over [0, 1] stays above e^-1 ≈ 0.37. The halving retry must recover.
    let out = integrate(
        |_t, y: &[f64; 1]| {
            if y[0] < 0.3 {
                Err("out of domain")
            } else {
                Ok([-y[0]])
            }
        },
        0.0,
        [1.0],
        1.0,
        2.0,
        &opts(1e-3, 1e-6),
    )
    .expect("recovers by halving");
    println!("{out:?}");
    assert!(out.rejected >= 1);
    assert!((out.y[0] - libm::exp(-1.0_f64)).abs() < 1e-2);
}

/// Passing the previous call's last stage as the first stage of the next call reproduces the
/// two calls without it bit for bit, with one evaluation fewer.
#[test]
fn integrate_from_with_the_last_stage_skips_one_evaluation_and_changes_nothing() {
    let f = |t: f64, y: &[f64; 2]| -> Result<[f64; 2], String> { Ok([y[1], -y[0] + libm::sin(t)]) };
    let opts = Options::default();
    let a = integrate(f, 0.0, [1.0, 0.0], 0.5, 0.0, &opts).unwrap();
    let b = integrate(f, 0.5, a.y, 1.0, a.h_next, &opts).unwrap();
    let c = integrate_from(f, 0.5, a.y, a.f_end, 1.0, a.h_next, &opts).unwrap();
    assert_eq!(c.y, b.y);
    assert_eq!(c.h_next, b.h_next);
    assert_eq!(c.evaluations + 1, b.evaluations);
    assert_eq!(a.f_end, Some(f(0.5, &a.y).unwrap()));
    assert!(integrate_from(f, 0.5, a.y, Some([f64::NAN, 0.0]), 1.0, 0.0, &opts).is_err());
}
