//! `drive`: the vehicle driven by the battery, DC motor and gearbox of the `dc-motor-drive`
//! crate. Two things, for the same motor curve:
//!
//! - the library's **steady state** ([`steady`]): the crank frequency f* at which the
//!   constant-speed cycle's mean load torque equals the motor's crank torque at w = 2 pi f*
//!   (Brent on a bracket), and, as a refinement, the **periodic orbit** ([`shooting`]) of the
//!   torque-driven crank under the motor curve at the same (frozen) state of charge, found
//!   by shooting over one revolution;
//! - the **monolithic coupled reference** ([`monolithic`]): one ODE for crank, state of
//!   charge and every energy integral, from rest, with the vehicle's drive inertia set to
//!   the motor's reflected inertia, its energy balance, and the settled values by
//!   [`crossings`].

pub mod crossings;
pub mod monolithic;
mod plot;
pub mod shooting;
pub mod steady;

use std::f64::consts::PI;
use std::path::{Path, PathBuf};
use std::time::Instant;

use anyhow::{anyhow, bail, Context, Result};
use dc_motor_drive::DriveParams;
use flapping_wing::model::{Params, Vehicle};
use flapping_wing::solver::Options as SolverOptions;
use serde_json::{json, Value};

use super::Common;
use crate::analysis::summary_json;
use crate::output::{write_json, write_rows};
use crate::paths;

pub use crate::roots::brent;
pub use crossings::{crossings, settled, Settled};
pub use monolithic::Row;
pub use shooting::{periodic_orbit, Periodic};
pub use steady::{steady_state, SteadyState};

/// Default throttle: the motor crate's throttle for 22 rad/s (3.5 Hz) at the constant-speed
/// mean load on a fresh battery (`dc-motor-drive/README.md`).
pub const DEFAULT_THROTTLE: f64 = 0.843;

/// Command-line arguments of `drive`.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    #[command(flatten)]
    common: Common,
    /// Motor parameter file (JSON, `DriveParams` of dc-motor-drive with every field);
    /// the defaults (FAULHABER 1524 T 003 SR, 45:1, 1S 240 mAh) when omitted.
    #[arg(long)]
    motor: Option<PathBuf>,
    /// Throttle (PWM duty) [-]; default: 22 rad/s at the mean load on a fresh battery.
    #[arg(long, default_value_t = DEFAULT_THROTTLE)]
    throttle: f64,
    /// Initial state of charge; default: the motor file's battery.initial_soc.
    #[arg(long)]
    soc: Option<f64>,
    /// End time [s].
    #[arg(long, default_value_t = 5.0)]
    t_end: f64,
    /// Output interval [s].
    #[arg(long, default_value_t = 1e-3)]
    dt: f64,
    /// Relative tolerance of the integrator (absolute: 1e-2 of it).
    #[arg(long, default_value_t = 1e-10)]
    rtol: f64,
    /// Final window for the settled frequency, lift and thrust [s].
    #[arg(long, default_value_t = 1.0)]
    window: f64,
    /// Skip the periodic-orbit (shooting) refinement.
    #[arg(long)]
    no_periodic: bool,
}

impl Args {
    /// Loads the parameter and motor files and runs.
    pub fn run(self) -> Result<Value> {
        let c = &self.common;
        let p = paths::load(c.params.as_deref())?;
        let m = load_motor(self.motor.as_deref())?;
        let opts = Options {
            throttle: self.throttle,
            soc0: self.soc,
            t_end: self.t_end,
            dt: self.dt,
            rtol: self.rtol,
            samples: c.samples,
            window: self.window,
            periodic: !self.no_periodic,
            plots: !c.no_plots,
        };
        run(&p, &m, &opts, &c.out)
    }
}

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

/// Runs everything and writes `drive.csv`, `drive.json` and `drive.png` into `out`.
pub fn run(params: &Params, motor: &DriveParams, opts: &Options, out: &Path) -> Result<Value> {
    super::ensure_dir(out)?;
    super::check_time_grid(opts.dt, opts.t_end)?;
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
    let clock = Instant::now();
    let (rows, stats) = monolithic::run_from_rest(
        &v,
        motor,
        opts.throttle,
        soc0,
        (opts.dt, steps, opts.t_end),
        &sopts,
    )?;
    let wall = clock.elapsed().as_secs_f64();
    write_rows(&out.join("drive.csv"), &rows)?;

    let last = rows.last().expect("rows");
    let first = &rows[0];
    let st = settled(&rows, opts.window.min(opts.t_end));
    let max_abs = |y: fn(&Row) -> f64| rows.iter().map(|r| y(r).abs()).fold(0.0, f64::max);
    let e_batt = last.battery_energy_j;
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
            "final_crank_speed_rad_s": last.crank_speed_rad_s,
            "final_state_of_charge": last.state_of_charge,
            "battery_energy_J": e_batt,
            "battery_loss_J": last.battery_loss_j,
            "copper_loss_J": last.copper_loss_j,
            "friction_loss_J": last.friction_loss_j,
            "gear_loss_J": last.gear_loss_j,
            "shaft_work_J": last.shaft_work_j,
            "aero_work_J": last.aero_work_j,
            "stored_energy_change_J": last.kinetic_energy_j + last.potential_energy_j
                - first.kinetic_energy_j - first.potential_energy_j,
            "energy_residual_J": last.energy_residual_j,
            "energy_residual_relative": last.energy_residual_j / e_batt,
            "max_abs_energy_residual_J": max_abs(|r| r.energy_residual_j),
            "shaft_residual_J": last.shaft_residual_j,
            "max_abs_shaft_residual_J": max_abs(|r| r.shaft_residual_j),
            "residual_definition": "battery_energy - (aero_work + battery_loss + copper_loss + friction_loss + gear_loss + (KE + PE)(t) - (KE + PE)(0)); shaft residual: shaft_work - (aero_work + stored change)",
        },
    });
    write_json(&out.join("drive.json"), &result)?;
    if opts.plots {
        plot::plot(&rows, ss.frequency, &out.join("drive.png"))?;
    }
    Ok(result)
}
