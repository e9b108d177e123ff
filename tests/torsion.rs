//! Torsion springs at the rocker pivots: energy conservation of the free mechanism, zero mean
//! torque over a constant-speed cycle, and the torque against the energy by finite differences.

use flapping_wing::model::{Params, Vehicle};
use flapping_wing::solver::{integrate, Options};
use std::f64::consts::PI;

/// Stiff torsion springs with different neutral angles per wing, tension spring off.
fn torsion_params() -> Params {
    let mut p = Params::default();
    p.torsion.stiffness = 0.05;
    p.torsion.neutral_right = 0.2;
    p.torsion.neutral_left = -0.1;
    p
}

/// Aero off, no input torque, torsion and tension springs on: kinetic + gravity + spring
/// energy is conserved to the integrator's accuracy (rtol 1e-12 per step) over 20
/// revolutions; a torsion torque of the wrong sign or without dphi/dt1 breaks it at order 1.
#[test]
fn free_motion_with_torsion_springs_conserves_energy() {
    let mut p = torsion_params();
    p.flight.air_density = 0.0;
    p.spring.stiffness = 20.0;
    p.spring.free_length = 0.025;
    p.spring.attachment = 0.1;
    let v = Vehicle::new(p).unwrap();
    let energy = |y: &[f64; 2]| {
        let s = v.snapshot(y[0], y[1], 0.0);
        s.kinetic_energy + s.potential_energy
    };
    let potential = |t1: f64| v.snapshot(t1, 0.0, 0.0).potential_energy;
    let (lo, hi) = (0..360)
        .map(|k| potential(2.0 * PI * k as f64 / 360.0))
        .fold((f64::INFINITY, f64::NEG_INFINITY), |(a, b), u| {
            (a.min(u), b.max(u))
        });
    // The torsion springs store a large part of the potential swing.
    let only_torsion = {
        let mut q = torsion_params();
        q.flight.air_density = 0.0;
        q.flight.gravity = 0.0;
        Vehicle::new(q).unwrap()
    };
    let swing = (0..360)
        .map(|k| {
            only_torsion
                .snapshot(2.0 * PI * k as f64 / 360.0, 0.0, 0.0)
                .potential_energy
        })
        .fold(0.0, f64::max);
    assert!(
        swing > 0.2 * (hi - lo),
        "torsion swing {swing} of {}",
        hi - lo
    );
    let inertia = 2.0 * v.snapshot(0.0, 1.0, 0.0).kinetic_energy;
    let mut y = [0.0, (8.0 * (hi - lo) / inertia).sqrt()];
    let e0 = energy(&y);
    let opts = Options {
        rtol: 1e-12,
        atol: 1e-12,
        ..Options::default()
    };
    let rhs = |_t: f64, y: &[f64; 2]| v.crank_acceleration(y[0], y[1], 0.0).map(|a| [y[1], a]);
    let (mut t, mut h, mut worst) = (0.0, 0.0, 0.0f64);
    while y[0] < 20.0 * 2.0 * PI {
        let out = integrate(rhs, t, y, t + 0.05, h, &opts).unwrap();
        (t, y, h) = (t + 0.05, out.y, out.h_next);
        worst = worst.max((energy(&y) - e0).abs() / e0);
        assert!(
            t < 100.0,
            "the crank stalled at {} turns",
            y[0] / (2.0 * PI)
        );
    }
    assert!(worst < 1e-8, "relative energy drift {worst:e}");
}

/// A torsion spring is conservative: over a constant-speed revolution its load torque
/// averages to zero (the sample mean of a smooth periodic function, exact to rounding at 720
/// samples), while its peak is of the order of the aerodynamic load.
#[test]
fn torsion_spring_torque_has_zero_mean_over_a_cycle() {
    let v = Vehicle::new(torsion_params()).unwrap();
    let w = 2.0 * PI * 3.5;
    let n = 720;
    let m: Vec<f64> = (0..n)
        .map(|k| {
            v.snapshot(2.0 * PI * k as f64 / n as f64, w, 0.0)
                .load
                .spring
        })
        .collect();
    let peak = m.iter().fold(0.0f64, |a, x| a.max(x.abs()));
    let mean = m.iter().sum::<f64>() / n as f64;
    assert!(peak > 0.01, "peak spring torque {peak}");
    assert!(mean.abs() < 1e-12 * peak, "mean {mean:e} of peak {peak}");
}

/// Q_spring = -dU/dt1 per wing, U = kt (phi - phi0)^2 / 2, by central differences; and the
/// closed form -kt (phi - phi0) dphi/dt1 with the snapshot's flap angles.
#[test]
fn torsion_torque_is_minus_the_derivative_of_its_energy() {
    let v = Vehicle::new(torsion_params()).unwrap();
    let h = 1e-5;
    for k in 0..72 {
        let t1 = 2.0 * PI * k as f64 / 72.0 + 0.01;
        let (_, _, s) = v.pose(t1);
        let (_, _, sp) = v.pose(t1 + h);
        let (_, _, sm) = v.pose(t1 - h);
        for i in 0..2 {
            let fd = -(sp[i].energy - sm[i].energy) / (2.0 * h);
            assert!(
                (s[i].torque - fd).abs() < 1e-8 * (1.0 + fd.abs()),
                "wing {i} at {t1}: {} vs {fd}",
                s[i].torque
            );
        }
        let snap = v.snapshot(t1, 1.0, 0.0);
        let (pose, _, _) = v.pose(t1);
        let closed = -0.05 * (snap.flap_angle_right - 0.2) * pose.flap_right.d1
            - 0.05 * (snap.flap_angle_left + 0.1) * pose.flap_left.d1;
        assert!((s[0].torque + s[1].torque - closed).abs() < 1e-15);
        assert!((snap.load.spring + closed).abs() < 1e-15);
    }
}

/// Zero stiffness is off; a negative or non-finite one is rejected by name.
#[test]
fn torsion_parameters_are_validated() {
    let mut p = Params::default();
    p.torsion.neutral_right = 0.3;
    let v = Vehicle::new(p.clone()).unwrap();
    assert_eq!(v.snapshot(0.7, 22.0, 0.0).load.spring, 0.0);
    p.torsion.stiffness = -1.0;
    let e = Vehicle::new(p.clone()).unwrap_err().to_string();
    assert!(e.contains("torsion.stiffness"), "{e}");
    p.torsion.stiffness = 1.0;
    p.torsion.neutral_left = f64::NAN;
    let e = Vehicle::new(p).unwrap_err().to_string();
    assert!(e.contains("torsion.neutral_left"), "{e}");
}
