//! The ceiling for any elastic element and the best torsion spring (linear programs), checked
//! against the model and against the spring families they must bound.

use std::f64::consts::PI;

use flapping_design::elastic::{
    best_torsion, ceiling, check, flap_at, tension_moment, ElasticProblem, ElasticTable, Sharing,
};
use flapping_design::spring::{Bounds, SpringProblem};
use flapping_wing::model::cycle::constant_speed_cycle;
use flapping_wing::model::{Params, Vehicle};

/// The best tension spring of `optimize` at the defaults (docs/validation.md).
const TENSION: [f64; 3] = [500.0, 0.1, 0.09208];

/// Nested knots (16, 31, 61) on 360 rows: refining never raises the peak; independent
/// elements never do worse than one shared; any linear g (a torsion spring) and the best
/// tension spring are elastic elements, so the ceiling lies below both; and the model's own
/// load torque plus the energy of the optimal table gives the program's F.
#[test]
fn ceiling_bounds_the_springs_and_converges_with_the_knots() {
    let p = Params::default();
    let prob = ElasticProblem::new(&p, 360).unwrap();
    let tension = SpringProblem::new(&p, 360, Bounds::paper())
        .unwrap()
        .cost(TENSION);
    let torsion_same = best_torsion(&prob, 10.0, Sharing::Same).unwrap();
    let torsion_own = best_torsion(&prob, 10.0, Sharing::Independent).unwrap();
    let mut previous = [f64::INFINITY; 2];
    for n in [16, 31, 61] {
        let same = ceiling(&prob, n, Sharing::Same).unwrap();
        let indep = ceiling(&prob, n, Sharing::Independent).unwrap();
        assert!(
            same.cost <= previous[0] + 1e-9,
            "{n}: {} after {}",
            same.cost,
            previous[0]
        );
        assert!(
            indep.cost <= previous[1] + 1e-9,
            "{n}: {} after {}",
            indep.cost,
            previous[1]
        );
        assert!(indep.cost <= same.cost + 1e-9);
        assert!(
            same.cost <= torsion_same.cost + 1e-9,
            "{} vs torsion {}",
            same.cost,
            torsion_same.cost
        );
        assert!(indep.cost <= torsion_own.cost + 1e-9);
        assert!(
            same.cost < tension - 0.1,
            "{} vs tension spring {tension}",
            same.cost
        );
        assert!(
            same.cost > 1.5,
            "a shared element cannot flatten the load: {}",
            same.cost
        );
        for c in [&same, &indep] {
            let ch = check(&p, &c.table, 360).unwrap();
            assert!(
                (ch.cost - c.cost).abs() < 1e-6,
                "{n}: model {} vs program {}",
                ch.cost,
                c.cost
            );
            assert!(ch.mean_change.abs() < 1e-9, "{}", ch.mean_change);
        }
        previous = [same.cost, indep.cost];
    }
}

/// The tension spring is a function of the flap angle: g(phi_R) phi_R' + g(phi_L) phi_L'
/// with the right wing's g on both wings is the model's spring load torque.
#[test]
fn tension_spring_is_one_elastic_element_of_the_flap_angle_on_both_wings() {
    let mut p = Params::default();
    (
        p.spring.stiffness,
        p.spring.free_length,
        p.spring.attachment,
    ) = (300.0, 0.03, 0.09);
    let x = [300.0, 0.03, 0.09];
    let v = Vehicle::new(p.clone()).unwrap();
    for k in 0..72 {
        let t1 = 2.0 * PI * k as f64 / 72.0;
        let (phi, d1) = flap_at(&v, t1);
        let g = tension_moment(&p, x, phi[0]) * d1[0] + tension_moment(&p, x, phi[1]) * d1[1];
        let model = v.snapshot(t1, 22.0, 0.0).load.spring;
        assert!((g - model).abs() < 1e-14, "{t1}: {g} vs {model}");
    }
}

/// A linear table g = kt (phi - phi0) is the model's torsion spring: `check` (energy
/// differences of the table along the kinematics) gives the full model's F.
#[test]
fn linear_table_is_the_model_torsion_spring() {
    let mut p = Params::default();
    (
        p.torsion.stiffness,
        p.torsion.neutral_right,
        p.torsion.neutral_left,
    ) = (0.3, -0.2, 0.1);
    let knots: Vec<f64> = (0..11).map(|i| -0.6 + 0.12 * i as f64).collect();
    let table = ElasticTable {
        values: [
            knots.iter().map(|x| 0.3 * (x + 0.2)).collect(),
            knots.iter().map(|x| 0.3 * (x - 0.1)).collect(),
        ],
        knots,
    };
    let ch = check(&p, &table, 144).unwrap();
    let v = Vehicle::new(p).unwrap();
    let f = constant_speed_cycle(&v, 144).summary.peak_to_mean;
    assert!((ch.cost - f).abs() < 1e-8, "{} vs model {f}", ch.cost);
    assert!(ch.mean_change.abs() < 1e-10, "{}", ch.mean_change);
}

/// The torsion program's optimum is no worse than any (kt, phi0) of a scan, and the model
/// with it set gives the program's F.
#[test]
fn torsion_program_beats_a_scan_and_matches_the_model() {
    let p = Params::default();
    let prob = ElasticProblem::new(&p, 180).unwrap();
    let best = best_torsion(&prob, 10.0, Sharing::Same).unwrap();
    let cost = |kt: f64, phi0: f64| {
        let m: Vec<f64> = (0..prob.base.len())
            .map(|k| {
                let (phi, d) = (prob.flap[k], prob.gain[k]);
                prob.base[k] + kt * ((phi[0] - phi0) * d[0] + (phi[1] - phi0) * d[1])
            })
            .collect();
        flapping_design::spring::peak_to_mean(&m)
    };
    let mut scan = f64::INFINITY;
    for i in 0..=60 {
        for j in 0..=60 {
            scan = scan.min(cost(0.01 * i as f64, -0.6 + 0.02 * j as f64));
        }
    }
    assert!(best.cost <= scan + 1e-9, "{} vs scan {scan}", best.cost);
    assert!((cost(best.kt, best.phi0[0]) - best.cost).abs() < 1e-9);
    let mut q = p.clone();
    (
        q.torsion.stiffness,
        q.torsion.neutral_right,
        q.torsion.neutral_left,
    ) = (best.kt, best.phi0[0], best.phi0[1]);
    let f = constant_speed_cycle(&Vehicle::new(q).unwrap(), 180)
        .summary
        .peak_to_mean;
    assert!((f - best.cost).abs() < 1e-9, "{f} vs {}", best.cost);
}

/// The in-phase reading's mechanism (crank plus twice the right side) is a consistent
/// mechanism: in a vacuum its constant-speed load is dE/dt1 of its own kinetic and gravity
/// energy, E = D w^2/2 + V (central differences), and its mean is zero.
#[test]
fn in_phase_mechanism_load_is_the_derivative_of_its_energy() {
    use flapping_design::cmd::ceiling::{in_phase_base, in_phase_reflected};
    let mut p = Params::default();
    p.flight.air_density = 0.0;
    let base = in_phase_base(&p, 72).unwrap();
    let v = Vehicle::new(p).unwrap();
    let w = 2.0 * PI * 3.5;
    let energy = |t1: f64| {
        let (r, _) = in_phase_reflected(&v, t1);
        0.5 * r.d * w * w + r.potential
    };
    let h = 1e-5;
    let scale = base.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    assert!(scale > 0.01, "{scale}");
    for (k, b) in base.iter().enumerate() {
        let t1 = 2.0 * PI * k as f64 / 72.0;
        let fd = (energy(t1 + h) - energy(t1 - h)) / (2.0 * h);
        assert!((b - fd).abs() < 1e-7 * scale, "{t1}: {b} vs {fd}");
    }
    assert!(base.iter().sum::<f64>().abs() / 72.0 < 1e-12 * scale);
}
