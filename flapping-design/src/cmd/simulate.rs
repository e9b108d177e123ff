//! `simulate`: the torque-driven crank (docs/model.md §7) under a torque profile.

use std::f64::consts::PI;
use std::path::{Path, PathBuf};

use anyhow::{anyhow, bail, Result};
use flapping_wing::model::{Params, Vehicle};
use flapping_wing::solver::Options as SolverOptions;
use serde::Serialize;
use serde_json::{json, Value};

use super::Common;
use crate::grid::integrate_on_grid;
use crate::output::{read_csv, write_json, write_rows};
use crate::paths;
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

/// Command-line arguments of `simulate`.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    #[command(flatten)]
    common: Common,
    /// Constant motor torque [N m]; default: the mean load torque of the
    /// constant-speed cycle at the parameters' frequency.
    #[arg(long, conflicts_with = "torque_csv")]
    torque: Option<f64>,
    /// CSV with columns time_s, torque_Nm (piecewise linear, held beyond the ends).
    #[arg(long)]
    torque_csv: Option<PathBuf>,
    /// End time [s].
    #[arg(long, default_value_t = 2.0)]
    t_end: f64,
    /// Output interval [s].
    #[arg(long, default_value_t = 1e-3)]
    dt: f64,
    /// Initial crank angle [rad].
    #[arg(long, default_value_t = 0.0)]
    angle0: f64,
    /// Initial crank speed [rad/s]; default 2 pi f.
    #[arg(long)]
    speed0: Option<f64>,
    /// Relative tolerance of the integrator.
    #[arg(long, default_value_t = 1e-8)]
    rtol: f64,
}

impl Args {
    /// Loads the parameter file (and the torque table) and runs.
    pub fn run(self) -> Result<Value> {
        let c = &self.common;
        let p = paths::load(c.params.as_deref())?;
        let torque = match (self.torque, &self.torque_csv) {
            (Some(m), _) => Torque::Constant(m),
            (None, Some(f)) => Torque::from_csv(f)?,
            (None, None) => Torque::Constant(crate::analysis::summary(&p, c.samples)?.mean_load),
        };
        let opts = Options {
            torque,
            t_end: self.t_end,
            dt: self.dt,
            angle0: self.angle0,
            speed0: self.speed0,
            rtol: self.rtol,
            plots: !c.no_plots,
        };
        run(&p, &opts, &c.out)
    }
}

/// One row of `simulate.csv` (the serde names are the column names).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Row {
    /// Time [s].
    pub time_s: f64,
    /// Motor torque [N m].
    #[serde(rename = "torque_Nm")]
    pub torque_nm: f64,
    /// Crank angle [rad].
    pub crank_angle_rad: f64,
    /// Crank speed [rad/s].
    pub crank_speed_rad_s: f64,
    /// Crank acceleration [rad/s^2].
    pub crank_acceleration_rad_s2: f64,
    /// Flap angle right [deg].
    pub flap_angle_right_deg: f64,
    /// Flap angle left [deg].
    pub flap_angle_left_deg: f64,
    /// Lift [N].
    #[serde(rename = "lift_N")]
    pub lift_n: f64,
    /// Thrust [N].
    #[serde(rename = "thrust_N")]
    pub thrust_n: f64,
    /// Load inertia [N m].
    #[serde(rename = "load_inertia_Nm")]
    pub load_inertia_nm: f64,
    /// Load gravity [N m].
    #[serde(rename = "load_gravity_Nm")]
    pub load_gravity_nm: f64,
    /// Load aero [N m].
    #[serde(rename = "load_aero_Nm")]
    pub load_aero_nm: f64,
    /// Load spring [N m].
    #[serde(rename = "load_spring_Nm")]
    pub load_spring_nm: f64,
    /// Motor power at the crank [W].
    #[serde(rename = "crank_power_W")]
    pub crank_power_w: f64,
    /// Aero power [W].
    #[serde(rename = "aero_power_W")]
    pub aero_power_w: f64,
    /// Kinetic energy [J].
    #[serde(rename = "kinetic_energy_J")]
    pub kinetic_energy_j: f64,
    /// Potential energy [J].
    #[serde(rename = "potential_energy_J")]
    pub potential_energy_j: f64,
}

/// Integrates and writes `simulate.csv`, `simulate.json` and `simulate.png`.
pub fn run(params: &Params, opts: &Options, out: &Path) -> Result<Value> {
    super::ensure_dir(out)?;
    super::check_time_grid(opts.dt, opts.t_end)?;
    let v = Vehicle::new(params.clone()).map_err(|e| anyhow!("{e}"))?;
    let w0 = opts.speed0.unwrap_or(2.0 * PI * params.drive.frequency);
    let steps = (opts.t_end / opts.dt).round().max(1.0) as usize;
    let sopts = SolverOptions {
        rtol: opts.rtol,
        atol: opts.rtol * 1e-2,
        ..SolverOptions::default()
    };
    let mut rows = Vec::with_capacity(steps + 1);
    let row = |t: f64, y: [f64; 2]| -> Result<Row> {
        let m = opts.torque.at(t);
        let s = v
            .snapshot_torque_driven(y[0], y[1], m)
            .map_err(|e| anyhow!("at t = {t} s: {e}"))?;
        Ok(Row {
            time_s: t,
            torque_nm: m,
            crank_angle_rad: s.crank_angle,
            crank_speed_rad_s: s.crank_speed,
            crank_acceleration_rad_s2: s.crank_acceleration,
            flap_angle_right_deg: s.flap_angle_right.to_degrees(),
            flap_angle_left_deg: s.flap_angle_left.to_degrees(),
            lift_n: s.lift,
            thrust_n: s.thrust,
            load_inertia_nm: s.load.inertia,
            load_gravity_nm: s.load.gravity,
            load_aero_nm: s.load.aero,
            load_spring_nm: s.load.spring,
            crank_power_w: m * s.crank_speed,
            aero_power_w: s.aero_power,
            kinetic_energy_j: s.kinetic_energy,
            potential_energy_j: s.potential_energy,
        })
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
    write_rows(&out.join("simulate.csv"), &rows)?;
    let last = rows.last().expect("at least one row");
    let result = json!({
        "t_end_s": opts.t_end,
        "output_interval_s": opts.dt,
        "final_crank_angle_rad": last.crank_angle_rad,
        "final_crank_speed_rad_s": last.crank_speed_rad_s,
        "revolutions": (last.crank_angle_rad - opts.angle0) / (2.0 * PI),
        "mean_lift_N": rows.iter().map(|r| r.lift_n).sum::<f64>() / rows.len() as f64,
        "mean_thrust_N": rows.iter().map(|r| r.thrust_n).sum::<f64>() / rows.len() as f64,
        "accepted_steps": stats.accepted,
        "rejected_steps": stats.rejected,
        "rhs_evaluations": stats.evaluations,
        "rtol": opts.rtol,
    });
    write_json(&out.join("simulate.json"), &result)?;
    if opts.plots {
        let col = |y: fn(&Row) -> f64| rows.iter().map(|r| (r.time_s, y(r))).collect::<Vec<_>>();
        let speed = Panel::against_time(
            "Torque-driven crank: speed",
            "crank speed [rad/s]",
            0.2,
            vec![Series::line(
                "crank speed",
                col(|r| r.crank_speed_rad_s),
                PALETTE[0],
            )],
        );
        let forces = Panel::against_time(
            "Lift and thrust",
            "force [N]",
            0.25,
            vec![
                Series::line("lift", col(|r| r.lift_n), PALETTE[0]),
                Series::line("thrust", col(|r| r.thrust_n), PALETTE[1]),
            ],
        );
        let torque = Panel::against_time(
            "Motor torque",
            "torque [N m]",
            0.2,
            vec![Series::line(
                "motor torque",
                col(|r| r.torque_nm),
                PALETTE[2],
            )],
        );
        save(
            &out.join("simulate.png"),
            &[speed, forces, torque],
            900,
            360,
        )?;
    }
    Ok(result)
}
