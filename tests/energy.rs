//! Energy conservation of the free mechanism and the work balance of the driven one.

use flapping_wing::model::{Params, Vehicle};
use flapping_wing::solver::{integrate, Options};
use std::f64::consts::PI;

fn tight() -> Options {
    Options {
        rtol: 1e-12,
        atol: 1e-12,
        ..Options::default()
    }
}

/// Aero off (vacuum), no input torque, springs on: kinetic + gravity + spring energy is
/// conserved (kinetic energy includes the drive inertia, 1e-4 kg m^2 by default). The tolerance 1e-8 relative over 50 revolutions is set by the integrator
/// (rtol 1e-12 per step, ~1e4 steps); a wrong C = D'/2, G or spring torque breaks it by
/// orders of magnitude.
#[test]
fn free_motion_conserves_energy_over_50_revolutions() {
    let mut p = Params::default();
    p.flight.air_density = 0.0;
    p.spring.stiffness = 375.1;
    p.spring.free_length = 0.025;
    p.spring.attachment = 0.1;
    let v = Vehicle::new(p).unwrap();
    let energy = |y: &[f64; 2]| {
        let s = v.snapshot(y[0], y[1], 0.0);
        s.kinetic_energy + s.potential_energy
    };
    let rhs = |_t: f64, y: &[f64; 2]| v.crank_acceleration(y[0], y[1], 0.0).map(|a| [y[1], a]);
    // Start with four times the kinetic energy needed to pass the highest potential.
    let potential = |t1: f64| v.snapshot(t1, 0.0, 0.0).potential_energy;
    let barrier = (0..360)
        .map(|k| potential(2.0 * PI * k as f64 / 360.0) - potential(0.0))
        .fold(0.0, f64::max);
    let inertia = 2.0 * v.snapshot(0.0, 1.0, 0.0).kinetic_energy;
    let mut y = [0.0, (8.0 * barrier / inertia).sqrt()];
    let e0 = energy(&y);
    let (mut t, mut h) = (0.0, 0.0);
    let mut worst: f64 = 0.0;
    let mut turns = 0.0;
    while y[0] < 50.0 * 2.0 * PI {
        let out = integrate(rhs, t, y, t + 0.05, h, &tight()).unwrap();
        (t, y, h) = (t + 0.05, out.y, out.h_next);
        worst = worst.max((energy(&y) - e0).abs() / e0);
        turns = y[0] / (2.0 * PI);
        assert!(t < 100.0, "the crank stalled at {turns} turns");
    }
    assert!(turns >= 50.0);
    assert!(
        worst < 1e-8,
        "relative energy drift {worst:e} over {turns:.1} turns"
    );
}

/// W(t) = int (M t1d - P_aero) dt at constant motor torque from the cycle speed for 2 s.
fn work_balance(p: Params) -> (f64, f64) {
    let v = Vehicle::new(p).unwrap();
    let torque = 0.07;
    let energy = |y: &[f64; 3]| {
        let s = v.snapshot(y[0], y[1], 0.0);
        s.kinetic_energy + s.potential_energy
    };
    let rhs = |_t: f64, y: &[f64; 3]| {
        v.snapshot_torque_driven(y[0], y[1], torque)
            .map(|s| [y[1], s.crank_acceleration, torque * y[1] - s.aero_power])
    };
    let y0 = [0.0, 2.0 * PI * 3.5, 0.0];
    let out = integrate(rhs, 0.0, y0, 2.0, 0.0, &tight()).unwrap();
    let motor_work = torque * (out.y[0] - y0[0]);
    (out.y[2] - (energy(&out.y) - energy(&y0)), motor_work)
}

/// With aero on and a constant motor torque, the work of the motor minus the work done on
/// the air equals the change of mechanical energy, W = dE. With stall disabled the
/// right-hand side is smooth and the balance closes at the integrator's accuracy (measured
/// 8e-14 J at rtol 1e-12, with motor work ~ 3.6 J); a missing or mis-signed power term would
/// leave an error of order the aerodynamic work (~ 2 J).
#[test]
fn driven_motion_balances_motor_work_air_work_and_stored_energy() {
    let mut p = Params::default();
    p.spring.stiffness = 200.0;
    p.aero.stall_angle_min = -1e3;
    p.aero.stall_angle_max = 1e3;
    let (error, motor_work) = work_balance(p);
    assert!(motor_work > 0.5, "motor work {motor_work}");
    assert!(error.abs() < 1e-11, "W - dE = {error:e} J");
}

/// With stall the right-hand side jumps where a strip's stall flag flips. An embedded error
/// estimate cannot see the part of the error both orders share across a jump, so the balance
/// stops improving near 5e-9 J (measured 2e-9 to 7e-9 J for rtol 1e-11 to 1e-13); it must
/// still close to 1e-8 J, 3e-9 of the motor work, which also proves the Filippov blend keeps
/// the work exact along sliding motions.
#[test]
fn driven_motion_with_stall_balances_work_to_discontinuity_accuracy() {
    let mut p = Params::default();
    p.spring.stiffness = 200.0;
    let (error, motor_work) = work_balance(p);
    assert!(motor_work > 0.5, "motor work {motor_work}");
    assert!(error.abs() < 1e-8, "W - dE = {error:e} J");
}
