//! The periodic orbit of the torque-driven crank under the motor curve at a frozen state of
//! charge, found by shooting over one revolution.

use std::f64::consts::PI;

use anyhow::{anyhow, bail, Result};
use dc_motor_drive::{operating_point, DriveParams};
use flapping_wing::model::{Params, Vehicle};
use flapping_wing::solver::{integrate, Options as SolverOptions};

use super::coupled_params;

/// The periodic orbit of the torque-driven crank under the motor curve at a frozen state of
/// charge: the crank speed w0 at t1 = 0 that returns after one revolution.
#[derive(Debug, Clone, Copy)]
pub struct Periodic {
    /// Crank speed at t1 = 0 (mod 2 pi) [rad/s].
    pub speed_at_zero: f64,
    /// Period of one revolution [s].
    pub period: f64,
    /// 1 / period [Hz].
    pub frequency: f64,
    /// Time means over the revolution: lift, thrust [N], aero power, chemical power [W],
    /// crank torque [N m].
    pub mean_lift: f64,
    /// Mean thrust [N].
    pub mean_thrust: f64,
    /// Mean aerodynamic power [W].
    pub mean_aero_power: f64,
    /// Mean chemical (battery) power [W].
    pub mean_chemical_power: f64,
    /// Mean battery current [A].
    pub mean_battery_current: f64,
    /// Slowest and fastest crank speed over the revolution [rad/s].
    pub speed_range: (f64, f64),
    /// Shooting iterations.
    pub iterations: usize,
}

/// One revolution of the crank in angle (t1 from 0 to 2 pi) from speed w0; returns the
/// state [t, w, int lift, int thrust, int P_aero, int P_chem, int i_b] and min/max speed.
fn revolution(
    v: &Vehicle,
    motor: &DriveParams,
    soc: f64,
    throttle: f64,
    w0: f64,
    rtol: f64,
) -> Result<([f64; 7], (f64, f64))> {
    let opts = SolverOptions {
        rtol,
        atol: rtol * 1e-2,
        ..SolverOptions::default()
    };
    let rhs = |t1: f64, y: &[f64; 7]| -> Result<[f64; 7], String> {
        let w = y[1];
        if w <= 0.0 {
            return Err(format!("crank stopped (w = {w}) at t1 = {t1}"));
        }
        let op = operating_point(motor, soc, throttle, w);
        let s = v
            .snapshot_torque_driven(t1, w, op.crank_torque)
            .map_err(|e| e.to_string())?;
        let iw = 1.0 / w;
        Ok([
            iw,
            s.crank_acceleration * iw,
            s.lift * iw,
            s.thrust * iw,
            s.aero_power * iw,
            op.chemical_power * iw,
            op.battery_current * iw,
        ])
    };
    let (mut lo, mut hi) = (w0, w0);
    let mut y = [0.0, w0, 0.0, 0.0, 0.0, 0.0, 0.0];
    let mut h = 0.0;
    let n = 72;
    for k in 0..n {
        let (a, b) = (
            2.0 * PI * k as f64 / n as f64,
            2.0 * PI * (k + 1) as f64 / n as f64,
        );
        let o = integrate(rhs, a, y, b, h, &opts).map_err(|e| anyhow!("{e}"))?;
        y = o.y;
        h = o.h_next;
        lo = lo.min(y[1]);
        hi = hi.max(y[1]);
    }
    Ok((y, (lo, hi)))
}

/// Shooting for the periodic orbit (secant on P(w0) - w0), starting at the constant-speed
/// steady state `w_guess`.
pub fn periodic_orbit(
    params: &Params,
    motor: &DriveParams,
    soc: f64,
    throttle: f64,
    w_guess: f64,
    rtol: f64,
) -> Result<Periodic> {
    let v = Vehicle::new(coupled_params(params, motor)).map_err(|e| anyhow!("{e}"))?;
    let r =
        |w0: f64| -> Result<f64> { Ok(revolution(&v, motor, soc, throttle, w0, rtol)?.0[1] - w0) };
    let (mut x0, mut x1) = (w_guess, w_guess * 1.01);
    let (mut r0, mut r1) = (r(x0)?, r(x1)?);
    let mut it = 2;
    while (x1 - x0).abs() > 1e-11 * x1.abs() && r1 != r0 {
        let x2 = x1 - r1 * (x1 - x0) / (r1 - r0);
        (x0, r0) = (x1, r1);
        x1 = x2;
        r1 = r(x1)?;
        it += 1;
        if it > 30 {
            bail!("periodic orbit: shooting did not converge (last w0 = {x1})");
        }
    }
    let (y, range) = revolution(&v, motor, soc, throttle, x1, rtol)?;
    let t = y[0];
    Ok(Periodic {
        speed_at_zero: x1,
        period: t,
        frequency: 1.0 / t,
        mean_lift: y[2] / t,
        mean_thrust: y[3] / t,
        mean_aero_power: y[4] / t,
        mean_chemical_power: y[5] / t,
        mean_battery_current: y[6] / t,
        speed_range: range,
        iterations: it,
    })
}
