//! The optimiser and the bound on problems with a known optimum.

use flapping_design::optim::{halton_starts, minimize_box, Settings};
use flapping_design::spring::{Bounds, SpringProblem};
use flapping_wing::model::Params;

#[test]
fn nelder_mead_finds_a_non_smooth_interior_optimum_and_a_bound_optimum() {
    // max of absolute values: non-smooth at the optimum (1, -0.5, 0.3), cost 1.
    let f = |x: &[f64]| {
        1.0 + (x[0] - 1.0)
            .abs()
            .max(2.0 * (x[1] + 0.5).abs())
            .max((x[2] - 0.3).abs())
    };
    let (lo, hi) = ([-2.0, -2.0, -2.0], [3.0, 3.0, 3.0]);
    let starts = halton_starts(&lo, &hi, 4);
    let r = minimize_box(&f, &lo, &hi, &starts, Settings::default()).unwrap();
    assert!((r.best.cost - 1.0).abs() < 1e-6, "{:?}", r.best);
    for (x, want) in r.best.x.iter().zip([1.0, -0.5, 0.3]) {
        assert!((x - want).abs() < 1e-5, "{:?}", r.best.x);
    }
    // The unconstrained optimum lies outside the box: the optimum is on the bound x0 = 0.5.
    let hi2 = [0.5, 3.0, 3.0];
    let r = minimize_box(&f, &lo, &hi2, &starts, Settings::default()).unwrap();
    assert!((r.best.x[0] - 0.5).abs() < 1e-6, "{:?}", r.best.x);
    assert!((r.best.cost - 1.5).abs() < 1e-6);
    assert!(r.evaluations > 0);
}

#[test]
fn synthetic_spring_problem_has_its_known_optimum() {
    // A spring-free load equal to a constant minus the load of the spring p*: with p* the
    // load is flat, F = 1, the least F any load with a positive mean can have.
    let star = [300.0, 0.03, 0.08];
    let real = SpringProblem::new(&Params::default(), 48, Bounds::paper()).unwrap();
    let u = real.unit_load(star[1], star[2]);
    let base: Vec<f64> = u.iter().map(|u| 0.05 - star[0] * u).collect();
    let prob = real.with_base(base);
    assert!((prob.cost(star) - 1.0).abs() < 1e-12);
    let b = Bounds::paper();
    let mut starts = vec![vec![100.0, 0.04, 0.04]];
    starts.extend(halton_starts(&b.lower, &b.upper, 5));
    let cost = |x: &[f64]| prob.cost([x[0], x[1], x[2]]);
    let r = minimize_box(&cost, &b.lower, &b.upper, &starts, Settings::default()).unwrap();
    assert!(r.best.cost < 1.0 + 1e-4, "{:?}", r.best);
    // The exact ks for the true (l0, r) recovers ks*.
    let k = prob.best_stiffness(star[1], star[2]);
    assert!(
        (k.ks - star[0]).abs() < 1e-6 && (k.cost - 1.0).abs() < 1e-12,
        "{k:?}"
    );
    // The proven bound is at most the optimum (1) and the search closes in on it.
    let bb = prob.branch_and_bound(4, 0.02, 20_000);
    assert!(
        bb.lower_bound <= 1.0 + 1e-12 && bb.lower_bound >= 1.0 - 1e-12,
        "{bb:?}"
    );
    assert!(bb.best_cost < 1.02, "{bb:?}");
}

#[test]
fn bound_is_below_every_sampled_design() {
    // The proven lower bound must lie below F at any design in the box.
    let prob = SpringProblem::new(&Params::default(), 36, Bounds::paper()).unwrap();
    let bb = prob.branch_and_bound(4, 0.05, 4000);
    let b = Bounds::paper();
    for x in halton_starts(&b.lower, &b.upper, 300) {
        let c = prob.cost([x[0], x[1], x[2]]);
        assert!(
            c >= bb.lower_bound - 1e-12,
            "{x:?}: {c} < {}",
            bb.lower_bound
        );
    }
}
