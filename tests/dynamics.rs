//! Reflected inertia, gravity and spring terms against finite differences.

use flapping_wing::model::{Params, Vehicle};
use std::f64::consts::PI;

fn sprung() -> Vehicle {
    let mut p = Params::default();
    p.spring.stiffness = 375.1;
    p.spring.free_length = 0.025;
    p.spring.attachment = 0.1;
    Vehicle::new(p).unwrap()
}

#[test]
fn c_is_half_the_derivative_of_d_and_g_is_the_derivative_of_v() {
    let v = sprung();
    let h = 1e-5;
    for k in 0..360 {
        let t1 = 2.0 * PI * k as f64 / 360.0 + 0.003;
        let (_, m, _) = v.pose(t1 - h);
        let (_, c, _) = v.pose(t1);
        let (_, p, _) = v.pose(t1 + h);
        let dd = (p.d - m.d) / (2.0 * h);
        let dv = (p.potential - m.potential) / (2.0 * h);
        // Central differences: relative truncation ~ h^2 ~ 1e-10 of the scale of D (1e-4).
        let scale_d = c.d.abs().max(1e-6);
        assert!(
            (0.5 * dd - c.c).abs() < 1e-6 * scale_d,
            "C {} vs fd {} at {t1}",
            c.c,
            0.5 * dd
        );
        assert!((dv - c.g).abs() < 1e-9, "G {} vs fd {dv} at {t1}", c.g);
    }
}

#[test]
fn spring_torque_is_minus_the_derivative_of_spring_energy() {
    let v = sprung();
    let h = 1e-6;
    for k in 0..360 {
        let t1 = 2.0 * PI * k as f64 / 360.0 + 0.002;
        let energy = |t: f64| {
            let (_, _, s) = v.pose(t);
            s[0].energy + s[1].energy
        };
        let (_, _, s) = v.pose(t1);
        let fd = -(energy(t1 + h) - energy(t1 - h)) / (2.0 * h);
        let q = s[0].torque + s[1].torque;
        assert!(
            (fd - q).abs() < 1e-7 * (1.0 + q.abs()),
            "Q_spring {q} vs fd {fd} at {t1}"
        );
    }
}

/// Centres of mass (mass, length, centre, body angle) of all seven links, computed from the
/// joint positions independently of the dynamics module.
fn centres(v: &Vehicle, t1: f64) -> Vec<(f64, f64, [f64; 2], f64)> {
    let p = v.params();
    let (g, m) = (&p.geometry, &p.masses);
    let pose = v.linkage().pose(t1);
    let e = |a: f64| [libm::cos(a), libm::sin(a)];
    let at = |o: [f64; 2], l: f64, a: f64| [o[0] + l * libm::cos(a), o[1] + l * libm::sin(a)];
    let a = at([0.0, 0.0], g.crank_length, t1);
    let mut out = vec![(
        m.crank,
        g.crank_length,
        at([0.0, 0.0], 0.5 * g.crank_length, t1),
        t1,
    )];
    for (sx, lp, psi) in [
        (1.0, pose.right, pose.psi_right),
        (-1.0, pose.left, pose.psi_left),
    ] {
        let c = [sx * g.pivot_x, g.pivot_y];
        let er = e(lp.rocker.value);
        out.push((
            m.coupler,
            g.coupler_length,
            at(a, 0.5 * g.coupler_length, lp.coupler().value),
            lp.coupler().value,
        ));
        out.push((
            m.rocker,
            g.rocker_length,
            [
                c[0] - 0.5 * g.rocker_length * er[0],
                c[1] - 0.5 * g.rocker_length * er[1],
            ],
            lp.rocker.value,
        ));
        out.push((
            m.wing,
            g.wing_length,
            at(c, 0.5 * g.wing_length, psi.value),
            psi.value,
        ));
    }
    out
}

#[test]
fn reflected_inertia_and_gravity_are_the_sums_over_the_links() {
    let v = Vehicle::new(Params::default()).unwrap();
    let g_eff = v.params().flight.gravity * libm::cos(v.params().flight.axis_angle);
    let h = 1e-6;
    for k in 0..36 {
        let t1 = 2.0 * PI * k as f64 / 36.0 + 0.01;
        let (a, b, c) = (centres(&v, t1 - h), centres(&v, t1 + h), centres(&v, t1));
        let mut d = 0.0;
        for (x, y) in a.iter().zip(&b) {
            let vx = (y.2[0] - x.2[0]) / (2.0 * h);
            let vy = (y.2[1] - x.2[1]) / (2.0 * h);
            let w = (y.3 - x.3) / (2.0 * h);
            d += x.0 * (vx * vx + vy * vy) + x.0 * x.1 * x.1 / 12.0 * w * w;
        }
        let potential: f64 = c.iter().map(|x| x.0 * g_eff * x.2[1]).sum();
        let (_, r, _) = v.pose(t1);
        // FD velocities carry ~h^2 relative truncation and ~eps |x|/h = 2e-11 m/rad rounding,
        // which adds up to ~1e-14 kg m^2 in D (m v dv): significant only near dead centre.
        assert!(
            (d - r.d).abs() < 1e-8 * r.d + 1e-14,
            "D {} vs link sum {d} at {t1}",
            r.d
        );
        assert!(
            (potential - r.potential).abs() < 1e-15,
            "V {} vs {potential}",
            r.potential
        );
    }
}
