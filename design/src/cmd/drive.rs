//! `drive`: the vehicle driven by the battery, DC motor and gearbox of the `dc-motor-drive`
//! crate. Two things, for the same motor curve:
//!
//! - the library's **steady state**: the crank frequency f* at which the constant-speed
//!   cycle's mean load torque equals the motor's crank torque at w = 2 pi f* (Brent on a
//!   bracket), and, as a refinement, the **periodic orbit** of the torque-driven crank under
//!   the motor curve at the same (frozen) state of charge, found by shooting over one
//!   revolution;
//! - the **monolithic coupled reference**: one ODE for crank, state of charge and every energy
//!   integral, from rest, with the vehicle's drive inertia set to the motor's reflected
//!   inertia, and its energy balance.

use std::f64::consts::PI;
use std::path::Path;
use std::time::Instant;

use anyhow::{anyhow, bail, Context, Result};
use dc_motor_drive::{operating_point, soc_rate, DriveParams, Operating};
use flapping_wing::model::cycle::{constant_speed_cycle, CycleSummary};
use flapping_wing::model::{Params, Snapshot, Vehicle};
use flapping_wing::solver::{integrate, Options as SolverOptions};
use serde_json::{json, Value};

use crate::analysis::summary_json;
use crate::grid::integrate_on_grid;
use crate::output::{write_csv, write_json};
use crate::plot::{save, Panel, RefLine, Series, PALETTE};

/// Default throttle: the motor crate's throttle for 22 rad/s (3.5 Hz) at the constant-speed
/// mean load on a fresh battery (`motor/README.md`).
pub const DEFAULT_THROTTLE: f64 = 0.843;

/// Reads a motor parameter file (JSON, the `DriveParams` of `dc-motor-drive`, every field
/// given), or the defaults when `path` is `None`; validated.
pub fn load_motor(path: Option<&Path>) -> Result<DriveParams> {
    let p = match path {
        None => DriveParams::default(),
        Some(f) => {
            let text =
                std::fs::read_to_string(f).with_context(|| format!("reading {}", f.display()))?;
            serde_json::from_str(&text).with_context(|| format!("parsing {}", f.display()))?
        }
    };
    p.validate().map_err(|e| anyhow!("motor parameters: {e}"))?;
    Ok(p)
}

/// The vehicle parameters with the drive inertia set to the motor's reflected inertia
/// N^2 J_rotor.
pub fn coupled_params(vehicle: &Params, motor: &DriveParams) -> Params {
    let mut p = vehicle.clone();
    p.drive.inertia = motor.reflected_inertia();
    p
}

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

/// Brent's method for a root of `g` in [a, b] with g(a) g(b) <= 0, to `xtol` absolute.
/// Returns the root and the number of evaluations.
pub fn brent(
    mut g: impl FnMut(f64) -> Result<f64>,
    mut a: f64,
    mut b: f64,
    xtol: f64,
    max_iter: usize,
) -> Result<(f64, usize)> {
    let (mut fa, mut fb) = (g(a)?, g(b)?);
    if fa == 0.0 {
        return Ok((a, 2));
    }
    if fb == 0.0 {
        return Ok((b, 2));
    }
    if fa.signum() == fb.signum() {
        bail!("no sign change on [{a}, {b}]: g = {fa:e}, {fb:e}");
    }
    let (mut c, mut fc) = (a, fa);
    let mut d = b - a;
    let mut e = d;
    for it in 0..max_iter {
        // Evaluations so far: the two ends and one per iteration.
        let evals = 2 + it;
        if fb.signum() == fc.signum() {
            c = a;
            fc = fa;
            d = b - a;
            e = d;
        }
        if fc.abs() < fb.abs() {
            a = b;
            b = c;
            c = a;
            fa = fb;
            fb = fc;
            fc = fa;
        }
        let tol = 2.0 * f64::EPSILON * b.abs() + 0.5 * xtol;
        let m = 0.5 * (c - b);
        if m.abs() <= tol || fb == 0.0 {
            return Ok((b, evals));
        }
        if e.abs() >= tol && fa.abs() > fb.abs() {
            let s = fb / fa;
            let (mut p, mut q);
            if a == c {
                p = 2.0 * m * s;
                q = 1.0 - s;
            } else {
                let qa = fa / fc;
                let r = fb / fc;
                p = s * (2.0 * m * qa * (qa - r) - (b - a) * (r - 1.0));
                q = (qa - 1.0) * (r - 1.0) * (s - 1.0);
            }
            if p > 0.0 {
                q = -q;
            } else {
                p = -p;
            }
            if 2.0 * p < (3.0 * m * q - (tol * q).abs()).min((e * q).abs()) {
                e = d;
                d = p / q;
            } else {
                d = m;
                e = m;
            }
        } else {
            d = m;
            e = m;
        }
        a = b;
        fa = fb;
        b += if d.abs() > tol { d } else { tol.copysign(m) };
        fb = g(b)?;
    }
    bail!("Brent did not converge in {max_iter} iterations (last {b})")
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

/// Options of the monolithic run.
#[derive(Debug, Clone)]
pub struct Options {
    /// Throttle (PWM duty) [-].
    pub throttle: f64,
    /// Initial state of charge; `None`: the motor parameters' `battery.initial_soc`.
    pub soc0: Option<f64>,
    /// End time [s].
    pub t_end: f64,
    /// Output interval [s].
    pub dt: f64,
    /// Relative tolerance of the integrator.
    pub rtol: f64,
    /// Samples per revolution of the constant-speed cycle.
    pub samples: usize,
    /// Length of the final window over which the settled values are taken [s].
    pub window: f64,
    /// Also solve the periodic orbit (shooting).
    pub periodic: bool,
    /// Write the plot.
    pub plots: bool,
}

/// Column names of `drive.csv`.
pub const COLUMNS: [&str; 27] = [
    "time_s",
    "crank_angle_rad",
    "crank_speed_rad_s",
    "crank_frequency_Hz",
    "crank_torque_Nm",
    "lift_N",
    "thrust_N",
    "aero_power_W",
    "kinetic_energy_J",
    "potential_energy_J",
    "state_of_charge",
    "battery_voltage_V",
    "open_circuit_voltage_V",
    "battery_current_A",
    "motor_current_A",
    "motor_speed_rad_s",
    "battery_energy_J",
    "battery_loss_J",
    "copper_loss_J",
    "friction_loss_J",
    "gear_loss_J",
    "shaft_work_J",
    "aero_work_J",
    "lift_impulse_Ns",
    "thrust_impulse_Ns",
    "energy_residual_J",
    "shaft_residual_J",
];

/// State of the monolithic ODE: crank angle and speed, state of charge, then the integrals
/// battery energy (V_oc i_b), battery, copper, friction and gear losses, shaft work, aero
/// work, lift and thrust impulses.
const N_STATE: usize = 12;

fn rhs(
    v: &Vehicle,
    motor: &DriveParams,
    throttle: f64,
    y: &[f64; N_STATE],
) -> Result<([f64; N_STATE], Operating, Snapshot), String> {
    let op = operating_point(motor, y[2], throttle, y[1]);
    let s = v
        .snapshot_torque_driven(y[0], y[1], op.crank_torque)
        .map_err(|e| e.to_string())?;
    Ok((
        [
            y[1],
            s.crank_acceleration,
            soc_rate(motor, &op),
            op.chemical_power,
            op.battery_loss,
            op.copper_loss,
            op.friction_loss,
            op.gear_loss,
            op.shaft_power,
            s.aero_power,
            s.lift,
            s.thrust,
        ],
        op,
        s,
    ))
}

/// Settled values over the whole revolutions inside the final window: crossings of the
/// crank angle through multiples of 2 pi, located by cubic Hermite interpolation of the
/// angle between output samples; the means are differences of the impulse integrals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settled {
    /// Whole revolutions in the window.
    pub revolutions: usize,
    /// First and last crossing times [s].
    pub from: f64,
    /// Last crossing time [s].
    pub to: f64,
    /// Revolutions / (to - from) [Hz].
    pub frequency: f64,
    /// Mean lift [N].
    pub mean_lift: f64,
    /// Mean thrust [N].
    pub mean_thrust: f64,
}

/// Hermite interpolation on [t0, t1] of a value with its derivatives at both ends.
fn hermite(t0: f64, t1: f64, y0: f64, y1: f64, d0: f64, d1: f64, t: f64) -> f64 {
    let h = t1 - t0;
    let s = (t - t0) / h;
    let (s2, s3) = (s * s, s * s * s);
    (2.0 * s3 - 3.0 * s2 + 1.0) * y0
        + (s3 - 2.0 * s2 + s) * h * d0
        + (-2.0 * s3 + 3.0 * s2) * y1
        + (s3 - s2) * h * d1
}

/// Crossings of the crank angle through multiples of 2 pi at or after `from` [s]: (time,
/// lift impulse, thrust impulse) there, by cubic Hermite interpolation between output rows
/// (columns by [`COLUMNS`]).
pub fn crossings(rows: &[Vec<f64>], from: f64) -> Vec<(f64, f64, f64)> {
    let (ti, ai, wi) = (0, 1, 2);
    let (li, thi, lii, tii) = (5, 6, 23, 24);
    let mut cross = Vec::new();
    for w in rows.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if a[ti] < from {
            continue;
        }
        let (ka, kb) = ((a[ai] / (2.0 * PI)).floor(), (b[ai] / (2.0 * PI)).floor());
        if kb > ka {
            let target = kb * 2.0 * PI;
            let (mut lo, mut hi) = (a[ti], b[ti]);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                if hermite(a[ti], b[ti], a[ai], b[ai], a[wi], b[wi], mid) < target {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let t = 0.5 * (lo + hi);
            let il = hermite(a[ti], b[ti], a[lii], b[lii], a[li], b[li], t);
            let it = hermite(a[ti], b[ti], a[tii], b[tii], a[thi], b[thi], t);
            cross.push((t, il, it));
        }
    }
    cross
}

/// Finds the settled values from rows of `drive.csv` (columns by [`COLUMNS`]): the whole
/// revolutions that start inside the final `window` seconds.
pub fn settled(rows: &[Vec<f64>], window: f64) -> Option<Settled> {
    let t_end = rows.last()?[0];
    let cross = crossings(rows, t_end - window);
    if cross.len() < 2 {
        return None;
    }
    let (first, last) = (cross[0], cross[cross.len() - 1]);
    let span = last.0 - first.0;
    Some(Settled {
        revolutions: cross.len() - 1,
        from: first.0,
        to: last.0,
        frequency: (cross.len() - 1) as f64 / span,
        mean_lift: (last.1 - first.1) / span,
        mean_thrust: (last.2 - first.2) / span,
    })
}

/// Runs everything and writes `drive.csv`, `drive.json` and `drive.png` into `out`.
pub fn run(params: &Params, motor: &DriveParams, opts: &Options, out: &Path) -> Result<Value> {
    super::ensure_dir(out)?;
    if !(opts.dt > 0.0 && opts.t_end > 0.0 && opts.t_end.is_finite()) {
        bail!(
            "need dt > 0 and t_end > 0, got dt = {}, t_end = {}",
            opts.dt,
            opts.t_end
        );
    }
    if !(0.0..=1.0).contains(&opts.throttle) {
        bail!("throttle must be in [0, 1], got {}", opts.throttle);
    }
    let soc0 = opts.soc0.unwrap_or(motor.battery.initial_soc);
    let cp = coupled_params(params, motor);
    let v = Vehicle::new(cp.clone()).map_err(|e| anyhow!("{e}"))?;

    let clock = Instant::now();
    let ss = steady_state(&cp, motor, soc0, opts.throttle, opts.samples)?;
    let steady_wall = clock.elapsed().as_secs_f64();
    let periodic = if opts.periodic {
        Some(periodic_orbit(
            params,
            motor,
            soc0,
            opts.throttle,
            2.0 * PI * ss.frequency,
            opts.rtol.max(1e-12),
        )?)
    } else {
        None
    };

    // Monolithic run from rest.
    let sopts = SolverOptions {
        rtol: opts.rtol,
        atol: opts.rtol * 1e-2,
        ..SolverOptions::default()
    };
    let steps = (opts.t_end / opts.dt).round().max(1.0) as usize;
    let mut y = [0.0; N_STATE];
    y[2] = soc0;
    let mut rows = Vec::with_capacity(steps + 1);
    let e0 = {
        let (_, _, s) = rhs(&v, motor, opts.throttle, &y).map_err(|e| anyhow!("{e}"))?;
        s.kinetic_energy + s.potential_energy
    };
    let row = |t: f64, y: &[f64; N_STATE]| -> Result<Vec<f64>> {
        let (_, op, s) =
            rhs(&v, motor, opts.throttle, y).map_err(|e| anyhow!("at t = {t} s: {e}"))?;
        let stored = s.kinetic_energy + s.potential_energy - e0;
        let losses = y[4] + y[5] + y[6] + y[7];
        Ok(vec![
            t,
            y[0],
            y[1],
            y[1] / (2.0 * PI),
            op.crank_torque,
            s.lift,
            s.thrust,
            s.aero_power,
            s.kinetic_energy,
            s.potential_energy,
            y[2],
            op.battery_voltage,
            op.open_circuit_voltage,
            op.battery_current,
            op.motor_current,
            op.motor_speed,
            y[3],
            y[4],
            y[5],
            y[6],
            y[7],
            y[8],
            y[9],
            y[10],
            y[11],
            y[3] - (y[9] + losses + stored),
            y[8] - (y[9] + stored),
        ])
    };
    let clock = Instant::now();
    let (_, stats) = integrate_on_grid(
        |_t, y: &[f64; N_STATE]| rhs(&v, motor, opts.throttle, y).map(|r| r.0),
        y,
        (opts.dt, steps, opts.t_end),
        &sopts,
        |t, y| {
            rows.push(row(t, y)?);
            Ok(())
        },
    )?;
    let wall = clock.elapsed().as_secs_f64();
    write_csv(&out.join("drive.csv"), &COLUMNS, &rows)?;

    let last = rows.last().expect("rows");
    let first = &rows[0];
    let st = settled(&rows, opts.window.min(opts.t_end));
    let max_abs = |j: usize| rows.iter().map(|r| r[j].abs()).fold(0.0, f64::max);
    let e_batt = last[16];
    let settled_json = st.map_or(Value::Null, |s| {
        json!({
            "window_s": opts.window.min(opts.t_end),
            "revolutions": s.revolutions,
            "from_s": s.from,
            "to_s": s.to,
            "frequency_Hz": s.frequency,
            "mean_lift_N": s.mean_lift,
            "mean_thrust_N": s.mean_thrust,
            "frequency_minus_steady_Hz": s.frequency - ss.frequency,
            "frequency_relative_to_steady": s.frequency / ss.frequency - 1.0,
        })
    });
    let result = json!({
        "throttle": opts.throttle,
        "initial_soc": soc0,
        "drive_inertia_kg_m2": motor.reflected_inertia(),
        "steady_state": {
            "method": "Brent on mean_load(f) - M_motor(2 pi f), constant-speed cycle",
            "frequency_Hz": ss.frequency,
            "crank_speed_rad_s": 2.0 * PI * ss.frequency,
            "bracket_Hz": [ss.bracket.0, ss.bracket.1],
            "evaluations": ss.iterations,
            "motor_crank_torque_Nm": ss.drive.crank_torque,
            "torque_balance_relative": (ss.cycle.mean_load - ss.drive.crank_torque) / ss.drive.crank_torque,
            "cycle": summary_json(&ss.cycle),
            "battery_current_A": ss.drive.battery_current,
            "battery_voltage_V": ss.drive.battery_voltage,
            "motor_current_A": ss.drive.motor_current,
            "chemical_power_W": ss.drive.chemical_power,
            "shaft_power_W": ss.drive.shaft_power,
            "battery_loss_W": ss.drive.battery_loss,
            "copper_loss_W": ss.drive.copper_loss,
            "friction_loss_W": ss.drive.friction_loss,
            "gear_loss_W": ss.drive.gear_loss,
            "wall_time_s": steady_wall,
            "neglects": "the speed ripple within a revolution (the motor works along its curve, the aerodynamic loads are nonlinear in the speed, and the inertia torque's mean is not zero when the speed varies, only its work is) and the discharge of the battery",
        },
        "periodic_orbit": periodic.map_or(Value::Null, |p| json!({
            "method": "shooting over one revolution at the frozen initial SOC, torque-driven crank under the motor curve",
            "frequency_Hz": p.frequency,
            "period_s": p.period,
            "crank_speed_at_zero_rad_s": p.speed_at_zero,
            "crank_speed_min_rad_s": p.speed_range.0,
            "crank_speed_max_rad_s": p.speed_range.1,
            "mean_lift_N": p.mean_lift,
            "mean_thrust_N": p.mean_thrust,
            "mean_aero_power_W": p.mean_aero_power,
            "mean_chemical_power_W": p.mean_chemical_power,
            "mean_battery_current_A": p.mean_battery_current,
            "iterations": p.iterations,
        })),
        "monolithic": {
            "t_end_s": opts.t_end,
            "output_interval_s": opts.dt,
            "rtol": opts.rtol,
            "atol": sopts.atol,
            "accepted_steps": stats.accepted,
            "rejected_steps": stats.rejected,
            "rhs_evaluations": stats.evaluations,
            "wall_time_s": wall,
            "settled": settled_json,
            "final_crank_speed_rad_s": last[2],
            "final_state_of_charge": last[10],
            "battery_energy_J": e_batt,
            "battery_loss_J": last[17],
            "copper_loss_J": last[18],
            "friction_loss_J": last[19],
            "gear_loss_J": last[20],
            "shaft_work_J": last[21],
            "aero_work_J": last[22],
            "stored_energy_change_J": last[8] + last[9] - first[8] - first[9],
            "energy_residual_J": last[25],
            "energy_residual_relative": last[25] / e_batt,
            "max_abs_energy_residual_J": max_abs(25),
            "shaft_residual_J": last[26],
            "max_abs_shaft_residual_J": max_abs(26),
            "residual_definition": "battery_energy - (aero_work + battery_loss + copper_loss + friction_loss + gear_loss + (KE + PE)(t) - (KE + PE)(0)); shaft residual: shaft_work - (aero_work + stored change)",
        },
    });
    write_json(&out.join("drive.json"), &result)?;
    if opts.plots {
        plot(&rows, ss.frequency, &out.join("drive.png"))?;
    }
    Ok(result)
}

fn plot(rows: &[Vec<f64>], f_star: f64, path: &Path) -> Result<()> {
    let col = |j: usize| rows.iter().map(|r| (r[0], r[j])).collect::<Vec<_>>();
    // One point per revolution: 1 / its period, at its middle.
    let per_rev: Vec<(f64, f64)> = crossings(rows, 0.0)
        .windows(2)
        .map(|c| (0.5 * (c[0].0 + c[1].0), 1.0 / (c[1].0 - c[0].0)))
        .collect();
    let freq = Panel {
        title: "Spin-up from rest: crank (flapping) frequency".into(),
        x_label: "time t [s]".into(),
        y_label: "frequency [Hz]".into(),
        series: vec![
            Series::line("crank speed / 2 pi", col(3), PALETTE[0]).thin(),
            Series::line("1 / period of each revolution", per_rev, PALETTE[2]).with_markers(),
        ],
        lines: vec![RefLine {
            label: format!("constant-speed steady state f* = {f_star:.4} Hz"),
            value: f_star,
            vertical: false,
            color: PALETTE[1],
        }],
        headroom: 0.3,
        legend: Some(plotters::prelude::SeriesLabelPosition::LowerRight),
        ..Default::default()
    };
    let forces = Panel {
        title: "Lift and thrust".into(),
        x_label: "time t [s]".into(),
        y_label: "force [N]".into(),
        series: vec![
            Series::line("lift", col(5), PALETTE[0]).thin(),
            Series::line("thrust", col(6), PALETTE[1]).thin(),
        ],
        headroom: 0.25,
        ..Default::default()
    };
    let battery = Panel {
        title: "Battery".into(),
        x_label: "time t [s]".into(),
        y_label: "voltage [V], current [A]".into(),
        series: vec![
            Series::line("terminal voltage", col(11), PALETTE[0]),
            Series::line("open-circuit voltage", col(12), PALETTE[5]).dashed(),
            Series::line("battery current", col(13), PALETTE[1]).thin(),
        ],
        headroom: 0.3,
        ..Default::default()
    };
    let soc = Panel {
        title: "State of charge".into(),
        x_label: "time t [s]".into(),
        y_label: "SOC [%]".into(),
        series: vec![Series::line(
            "state of charge",
            rows.iter().map(|r| (r[0], 100.0 * r[10])).collect(),
            PALETTE[2],
        )],
        headroom: 0.2,
        ..Default::default()
    };
    let stored: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r[0], r[8] + r[9] - rows[0][8] - rows[0][9]))
        .collect();
    let losses: Vec<(f64, f64)> = rows
        .iter()
        .map(|r| (r[0], r[17] + r[18] + r[19] + r[20]))
        .collect();
    let budget = Panel {
        title: "Energy budget".into(),
        x_label: "time t [s]".into(),
        y_label: "energy [J]".into(),
        series: vec![
            Series::line("battery energy (int V_oc i_b)", col(16), PALETTE[0]),
            Series::line("aerodynamic work", col(22), PALETTE[1]),
            Series::line("motor + gear + battery losses", losses, PALETTE[2]),
            Series::line("gear loss", col(20), PALETTE[4]).thin(),
            Series::line("copper loss", col(18), PALETTE[3]).thin(),
            Series::line("stored mechanical energy change", stored, PALETTE[5]).dashed(),
        ],
        headroom: 0.1,
        legend: Some(plotters::prelude::SeriesLabelPosition::UpperLeft),
        ..Default::default()
    };
    save(path, &[freq, forces, battery, soc, budget], 1000, 340)
}
