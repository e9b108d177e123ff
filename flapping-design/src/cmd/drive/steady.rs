//! The steady state of the constant-speed analysis: the crank frequency f* at which the
//! constant-speed cycle's mean load torque equals the motor's crank torque at w = 2 pi f*.

use std::f64::consts::PI;

use anyhow::{anyhow, bail, Result};
use dc_motor_drive::{operating_point, DriveParams, Operating};
use flapping_wing::model::cycle::{constant_speed_cycle, CycleSummary};
use flapping_wing::model::{Params, Vehicle};

use crate::roots::brent;

/// Constant-speed cycle at crank frequency `f` [Hz].
fn cycle_at(params: &Params, f: f64, samples: usize) -> Result<CycleSummary> {
    let mut p = params.clone();
    p.drive.frequency = f;
    let v = Vehicle::new(p).map_err(|e| anyhow!("{e}"))?;
    Ok(constant_speed_cycle(&v, samples).summary)
}

/// The steady state of the constant-speed analysis.
#[derive(Debug, Clone)]
pub struct SteadyState {
    /// Crank frequency f* [Hz].
    pub frequency: f64,
    /// The cycle at f*.
    pub cycle: CycleSummary,
    /// The drive at w = 2 pi f*.
    pub drive: Operating,
    /// Brent iterations.
    pub iterations: usize,
    /// The bracket searched [Hz].
    pub bracket: (f64, f64),
}

/// Solves mean load torque of the constant-speed cycle at f = motor crank torque at 2 pi f,
/// at state of charge `soc` and throttle `throttle`. The bracket is (0, no-load speed / 2 pi]:
/// near f = 0 the mean load vanishes (every load is conservative or vanishes with the speed)
/// while the motor gives its stall torque; at the no-load speed the motor gives nothing.
pub fn steady_state(
    params: &Params,
    motor: &DriveParams,
    soc: f64,
    throttle: f64,
    samples: usize,
) -> Result<SteadyState> {
    let f_hi = motor.steady_crank_speed(soc, throttle, 0.0) / (2.0 * PI);
    if f_hi <= 0.0 {
        bail!("the motor does not turn at throttle {throttle}, SOC {soc}");
    }
    let f_lo = 1e-3 * f_hi;
    let g = |f: f64| -> Result<f64> {
        let c = cycle_at(params, f, samples)?;
        Ok(c.mean_load - operating_point(motor, soc, throttle, 2.0 * PI * f).crank_torque)
    };
    let (f, evals) = brent(g, f_lo, f_hi, 1e-13 * f_hi, 200)?;
    Ok(SteadyState {
        frequency: f,
        cycle: cycle_at(params, f, samples)?,
        drive: operating_point(motor, soc, throttle, 2.0 * PI * f),
        iterations: evals,
        bracket: (f_lo, f_hi),
    })
}
