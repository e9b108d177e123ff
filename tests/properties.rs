//! Property tests over random valid linkages: closure, derivative consistency, energy.

use flapping_wing::model::kinematics::angle_diff;
use flapping_wing::model::{Params, Vehicle};
use flapping_wing::solver::{integrate, Options};
use proptest::prelude::*;
use std::f64::consts::PI;

/// A random linkage near the default scale; invalid draws are discarded by validation.
fn linkage() -> impl Strategy<Value = Params> {
    (
        0.003..0.009f64,
        0.012..0.030f64,
        0.010..0.025f64,
        0.005..0.025f64,
        -0.005..0.020f64,
        0.1..0.4f64,
    )
        .prop_filter_map("not a valid crank-rocker", |(l1, l2, l3, dx, dy, l4)| {
            let mut p = Params::default();
            let g = &mut p.geometry;
            (g.crank_length, g.coupler_length, g.rocker_length) = (l1, l2, l3);
            (g.pivot_x, g.pivot_y, g.wing_length) = (dx, dy, l4);
            let v = Vehicle::new(p.clone()).ok()?;
            // Keep linkages whose transmission angle stays away from lock-up (|sin mu| > 0.2),
            // where finite differences are meaningful.
            let ok = (0..72).all(|k| {
                let pose = v.linkage().pose(2.0 * PI * k as f64 / 72.0);
                libm::sin(pose.right.coupler().value - pose.right.rocker.value).abs() > 0.2
            });
            ok.then_some(p)
        })
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 48, ..ProptestConfig::default() })]

    #[test]
    fn loops_close_and_derivatives_agree(p in linkage(), t1 in 0.0..2.0 * PI) {
        let v = Vehicle::new(p).unwrap();
        let link = v.linkage();
        let h = 1e-5;
        let (m, c, q) = (link.pose(t1 - h), link.pose(t1), link.pose(t1 + h));
        prop_assert!(link.right.residual(t1, &c.right) < 1e-12);
        prop_assert!(link.left.residual(t1, &c.left) < 1e-12);
        for (a, b, x) in [
            (m.right.rocker, q.right.rocker, c.right.rocker),
            (m.right.coupler(), q.right.coupler(), c.right.coupler()),
            (m.left.rocker, q.left.rocker, c.left.rocker),
            (m.left.coupler(), q.left.coupler(), c.left.coupler()),
        ] {
            // With |sin mu| > 0.2 the derivatives are O(10) at most: FD error < 1e-8 * scale.
            let fd1 = angle_diff(b.value, a.value) / (2.0 * h);
            let fd2 = (b.d1 - a.d1) / (2.0 * h);
            prop_assert!((fd1 - x.d1).abs() < 1e-6 * (1.0 + x.d1.abs()), "d1 {} vs {}", x.d1, fd1);
            prop_assert!((fd2 - x.d2).abs() < 1e-5 * (1.0 + x.d2.abs()), "d2 {} vs {}", x.d2, fd2);
        }
        let mirror = link.pose(PI - t1).right.rocker.value;
        prop_assert!(angle_diff(c.left.rocker.value, PI - mirror).abs() < 1e-12);
        let (_, rm, _) = v.pose(t1 - h);
        let (_, rc, _) = v.pose(t1);
        let (_, rp, _) = v.pose(t1 + h);
        prop_assert!((0.5 * (rp.d - rm.d) / (2.0 * h) - rc.c).abs() < 1e-6 * rc.d.max(1e-6));
        prop_assert!(((rp.potential - rm.potential) / (2.0 * h) - rc.g).abs() < 1e-8);
    }
}

proptest! {
    #![proptest_config(ProptestConfig { cases: 12, ..ProptestConfig::default() })]

    /// Free motion in vacuum with springs conserves energy over 3 revolutions.
    #[test]
    fn free_motion_conserves_energy(mut p in linkage(), ks in 0.0..400.0f64) {
        p.flight.air_density = 0.0;
        p.spring.stiffness = ks;
        let v = Vehicle::new(p).unwrap();
        let energy = |y: &[f64; 2]| {
            let s = v.snapshot(y[0], y[1], 0.0);
            s.kinetic_energy + s.potential_energy
        };
        let potential = |t1: f64| v.snapshot(t1, 0.0, 0.0).potential_energy;
        let barrier = (0..360).map(|k| potential(2.0 * PI * k as f64 / 360.0) - potential(0.0)).fold(0.0, f64::max);
        let inertia = 2.0 * v.snapshot(0.0, 1.0, 0.0).kinetic_energy;
        let y0 = [0.0, (8.0 * barrier / inertia).sqrt().max(20.0)];
        let period = 2.0 * PI / y0[1];
        // A tension spring that goes slack has a kink in its force: the integrator's order drops
        // there, and at rtol 1e-12 a slack spring loses up to ~2e-9 of the energy (the saved
        // regression case; 5e-11 at 1e-13, so it is integration error, not the model).
        let opts = Options { rtol: 1e-13, atol: 1e-13, ..Options::default() };
        let rhs = |_t: f64, y: &[f64; 2]| v.crank_acceleration(y[0], y[1], 0.0).map(|a| [y[1], a]);
        let out = integrate(rhs, 0.0, y0, 3.0 * period, 0.0, &opts).unwrap();
        let e0 = energy(&y0);
        prop_assert!((energy(&out.y) - e0).abs() < 1e-9 * e0, "{} vs {e0}", energy(&out.y));
    }
}
