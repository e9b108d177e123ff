//! `simulate`: the torque-driven crank (docs/model.md §7) under a torque profile.

use std::f64::consts::PI;
use std::path::Path;

use crate::grid::integrate_on_grid;
use anyhow::{anyhow, bail, Result};
use flapping_wing::model::{Params, Vehicle};
use flapping_wing::solver::Options as SolverOptions;
use serde_json::{json, Value};

use crate::output::{read_csv, write_csv, write_json};
use crate::plot::{save, Panel, Series, PALETTE};

/// Motor torque against time.
#[derive(Debug, Clone)]
pub enum Torque {
    /// Constant [N m].
    Constant(f64),
    /// Piecewise linear through (t [s], torque [N m]), held beyond the ends.
    Table(Vec<(f64, f64)>),
}

impl Torque {
    /// Reads a CSV with columns `time_s` and `torque_Nm` (or the first two columns).
    pub fn from_csv(path: &Path) -> Result<Self> {
        let t = read_csv(path)?;
        let (i, j) = match (t.column("time_s"), t.column("torque_Nm")) {
            (Some(i), Some(j)) => (i, j),
            _ if t.header.len() >= 2 => (0, 1),
            _ => bail!("{}: need columns time_s and torque_Nm", path.display()),
        };
        let pts: Vec<(f64, f64)> = t.rows.iter().map(|r| (r[i], r[j])).collect();
        if pts.is_empty() {
            bail!("{}: no data rows", path.display());
        }
        if pts
            .windows(2)
            .any(|w| w[1].0.partial_cmp(&w[0].0) != Some(std::cmp::Ordering::Greater))
        {
            bail!("{}: times must increase strictly", path.display());
        }
        Ok(Torque::Table(pts))
    }

    /// Torque at time t.
    pub fn at(&self, t: f64) -> f64 {
        match self {
            Torque::Constant(c) => *c,
            Torque::Table(p) => {
                if t <= p[0].0 {
                    return p[0].1;
                }
                let k = p.partition_point(|q| q.0 <= t);
                if k >= p.len() {
                    return p[p.len() - 1].1;
                }
                let (a, b) = (p[k - 1], p[k]);
                a.1 + (b.1 - a.1) * (t - a.0) / (b.0 - a.0)
            }
        }
    }
}

/// Options of `simulate`.
#[derive(Debug, Clone)]
pub struct Options {
    /// Torque profile.
    pub torque: Torque,
    /// End time [s].
    pub t_end: f64,
    /// Output interval [s].
    pub dt: f64,
    /// Initial crank angle [rad].
    pub angle0: f64,
    /// Initial crank speed [rad/s]; `None` is 2 pi f.
    pub speed0: Option<f64>,
    /// Relative tolerance.
    pub rtol: f64,
    /// Write the plot.
    pub plots: bool,
}

/// Column names of `simulate.csv`.
pub const COLUMNS: [&str; 17] = [
    "time_s",
    "torque_Nm",
    "crank_angle_rad",
    "crank_speed_rad_s",
    "crank_acceleration_rad_s2",
    "flap_angle_right_deg",
    "flap_angle_left_deg",
    "lift_N",
    "thrust_N",
    "load_inertia_Nm",
    "load_gravity_Nm",
    "load_aero_Nm",
    "load_spring_Nm",
    "crank_power_W",
    "aero_power_W",
    "kinetic_energy_J",
    "potential_energy_J",
];

/// Integrates and writes `simulate.csv`, `simulate.json` and `simulate.png`.
pub fn run(params: &Params, opts: &Options, out: &Path) -> Result<Value> {
    super::ensure_dir(out)?;
    if !(opts.dt > 0.0 && opts.t_end > 0.0 && opts.t_end.is_finite()) {
        bail!(
            "need dt > 0 and t_end > 0, got dt = {}, t_end = {}",
            opts.dt,
            opts.t_end
        );
    }
    let v = Vehicle::new(params.clone()).map_err(|e| anyhow!("{e}"))?;
    let w0 = opts.speed0.unwrap_or(2.0 * PI * params.drive.frequency);
    let steps = (opts.t_end / opts.dt).round().max(1.0) as usize;
    let sopts = SolverOptions {
        rtol: opts.rtol,
        atol: opts.rtol * 1e-2,
        ..SolverOptions::default()
    };
    let mut rows = Vec::with_capacity(steps + 1);
    let row = |t: f64, y: [f64; 2]| -> Result<Vec<f64>> {
        let m = opts.torque.at(t);
        let s = v
            .snapshot_torque_driven(y[0], y[1], m)
            .map_err(|e| anyhow!("at t = {t} s: {e}"))?;
        Ok(vec![
            t,
            m,
            s.crank_angle,
            s.crank_speed,
            s.crank_acceleration,
            s.flap_angle_right.to_degrees(),
            s.flap_angle_left.to_degrees(),
            s.lift,
            s.thrust,
            s.load.inertia,
            s.load.gravity,
            s.load.aero,
            s.load.spring,
            m * s.crank_speed,
            s.aero_power,
            s.kinetic_energy,
            s.potential_energy,
        ])
    };
    let (_, stats) = integrate_on_grid(
        |t, y: &[f64; 2]| {
            v.crank_acceleration(y[0], y[1], opts.torque.at(t))
                .map(|a| [y[1], a])
        },
        [opts.angle0, w0],
        (opts.dt, steps, opts.t_end),
        &sopts,
        |t, y| {
            rows.push(row(t, *y)?);
            Ok(())
        },
    )?;
    write_csv(&out.join("simulate.csv"), &COLUMNS, &rows)?;
    let last = rows.last().expect("at least one row");
    let result = json!({
        "t_end_s": opts.t_end,
        "output_interval_s": opts.dt,
        "final_crank_angle_rad": last[2],
        "final_crank_speed_rad_s": last[3],
        "revolutions": (last[2] - opts.angle0) / (2.0 * PI),
        "mean_lift_N": rows.iter().map(|r| r[7]).sum::<f64>() / rows.len() as f64,
        "mean_thrust_N": rows.iter().map(|r| r[8]).sum::<f64>() / rows.len() as f64,
        "accepted_steps": stats.accepted,
        "rejected_steps": stats.rejected,
        "rhs_evaluations": stats.evaluations,
        "rtol": opts.rtol,
    });
    write_json(&out.join("simulate.json"), &result)?;
    if opts.plots {
        let col = |j: usize| rows.iter().map(|r| (r[0], r[j])).collect::<Vec<_>>();
        let speed = Panel {
            title: "Torque-driven crank: speed".into(),
            x_label: "time t [s]".into(),
            y_label: "crank speed [rad/s]".into(),
            series: vec![Series::line("crank speed", col(3), PALETTE[0])],
            headroom: 0.2,
            ..Default::default()
        };
        let forces = Panel {
            title: "Lift and thrust".into(),
            x_label: "time t [s]".into(),
            y_label: "force [N]".into(),
            series: vec![
                Series::line("lift", col(7), PALETTE[0]),
                Series::line("thrust", col(8), PALETTE[1]),
            ],
            headroom: 0.25,
            ..Default::default()
        };
        let torque = Panel {
            title: "Motor torque".into(),
            x_label: "time t [s]".into(),
            y_label: "torque [N m]".into(),
            series: vec![Series::line("motor torque", col(1), PALETTE[2])],
            headroom: 0.2,
            ..Default::default()
        };
        save(
            &out.join("simulate.png"),
            &[speed, forces, torque],
            900,
            360,
        )?;
    }
    Ok(result)
}
