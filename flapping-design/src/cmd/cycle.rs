//! `cycle`: the constant-speed cycle of the paper (Figs. 13, 14, 17, 18).

use std::path::Path;

use anyhow::Result;
use flapping_wing::model::cycle::constant_speed_cycle;
use flapping_wing::model::{Params, Vehicle};
use plotters::prelude::SeriesLabelPosition;
use serde::Serialize;
use serde_json::{json, Value};

use super::Common;
use crate::analysis::{self, paper};
use crate::output::{write_json, write_rows};
use crate::paths;
use crate::plot::{save, Panel, RefLine, Series, PALETTE};

/// Options of `cycle`.
#[derive(Debug, Clone)]
pub struct Options {
    /// Samples per revolution.
    pub samples: usize,
    /// Spring (ks [N/m], l0 [m], r [m]) for the "with springs" columns; `None` takes the
    /// parameter file's spring, or the paper's reported optimum if that has ks = 0.
    pub spring: Option<[f64; 3]>,
    /// Write PNG plots.
    pub plots: bool,
}

/// Command-line arguments of `cycle`.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    #[command(flatten)]
    common: Common,
    /// Spring "ks,l0,r" [N/m, m, m] for the with-spring columns; default: the file's
    /// spring, or the paper's reported optimum 375.1,0.05,0.1 if the file has none.
    #[arg(long, value_delimiter = ',')]
    spring: Option<Vec<f64>>,
}

impl Args {
    /// Loads the parameter file and runs.
    pub fn run(self) -> Result<Value> {
        let Args { common, spring } = self;
        if spring.as_ref().is_some_and(|s| s.len() != 3) {
            anyhow::bail!("--spring needs three values ks,l0,r; got {spring:?}");
        }
        let p = paths::load(common.params.as_deref())?;
        let opts = Options {
            samples: common.samples,
            spring: spring.map(|s| [s[0], s[1], s[2]]),
            plots: !common.no_plots,
        };
        run(&p, &opts, &common.out)
    }
}

/// One row of `cycle.csv`, at one crank angle: the vehicle without springs, except the
/// spring columns and those named `with_spring` (the serde names are the column names).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct Row {
    /// Crank angle [deg].
    pub crank_angle_deg: f64,
    /// Crank angle [rad].
    pub crank_angle_rad: f64,
    /// Coupler angle right [rad].
    pub coupler_angle_right_rad: f64,
    /// Rocker angle right [rad].
    pub rocker_angle_right_rad: f64,
    /// Coupler angle left [rad].
    pub coupler_angle_left_rad: f64,
    /// Rocker angle left [rad].
    pub rocker_angle_left_rad: f64,
    /// Flap angle right [deg].
    pub flap_angle_right_deg: f64,
    /// Flap angle left [deg].
    pub flap_angle_left_deg: f64,
    /// Lift right [N].
    #[serde(rename = "lift_right_N")]
    pub lift_right_n: f64,
    /// Lift left [N].
    #[serde(rename = "lift_left_N")]
    pub lift_left_n: f64,
    /// Lift [N].
    #[serde(rename = "lift_N")]
    pub lift_n: f64,
    /// Thrust right [N].
    #[serde(rename = "thrust_right_N")]
    pub thrust_right_n: f64,
    /// Thrust left [N].
    #[serde(rename = "thrust_left_N")]
    pub thrust_left_n: f64,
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
    /// Total load torque without springs [N m].
    #[serde(rename = "load_total_no_spring_Nm")]
    pub load_total_no_spring_nm: f64,
    /// Load spring right [N m].
    #[serde(rename = "load_spring_right_Nm")]
    pub load_spring_right_nm: f64,
    /// Load spring left [N m].
    #[serde(rename = "load_spring_left_Nm")]
    pub load_spring_left_nm: f64,
    /// Load spring [N m].
    #[serde(rename = "load_spring_Nm")]
    pub load_spring_nm: f64,
    /// Total load torque with springs [N m].
    #[serde(rename = "load_total_with_spring_Nm")]
    pub load_total_with_spring_nm: f64,
    /// Crank power no spring [W].
    #[serde(rename = "crank_power_no_spring_W")]
    pub crank_power_no_spring_w: f64,
    /// Crank power with spring [W].
    #[serde(rename = "crank_power_with_spring_W")]
    pub crank_power_with_spring_w: f64,
    /// Aero power [W].
    #[serde(rename = "aero_power_W")]
    pub aero_power_w: f64,
    /// Kinetic energy [J].
    #[serde(rename = "kinetic_energy_J")]
    pub kinetic_energy_j: f64,
    /// Potential energy no spring [J].
    #[serde(rename = "potential_energy_no_spring_J")]
    pub potential_energy_no_spring_j: f64,
    /// Potential energy with spring [J].
    #[serde(rename = "potential_energy_with_spring_J")]
    pub potential_energy_with_spring_j: f64,
    /// Spring length right [m].
    pub spring_length_right_m: f64,
    /// Spring length left [m].
    pub spring_length_left_m: f64,
    /// Spring force, right [N].
    #[serde(rename = "spring_force_right_N")]
    pub spring_force_right_n: f64,
}

/// Runs the cycle, writes `cycle.csv`, `summary.json` and the plots into `out`; returns the
/// summary.
pub fn run(params: &Params, opts: &Options, out: &Path) -> Result<Value> {
    super::ensure_dir(out)?;
    let mut p0 = params.clone();
    p0.spring.stiffness = 0.0;
    let mut p1 = params.clone();
    let source = if let Some(s) = opts.spring {
        (
            p1.spring.stiffness,
            p1.spring.free_length,
            p1.spring.attachment,
        ) = (s[0], s[1], s[2]);
        "command line (--spring)"
    } else if params.spring.stiffness > 0.0 {
        "parameter file"
    } else {
        (
            p1.spring.stiffness,
            p1.spring.free_length,
            p1.spring.attachment,
        ) = (paper::KS, paper::L0_READINGS[0], paper::R_READINGS[0]);
        "the paper's reported optimum (375.1 N/m, 0.05 m, 0.1 m), since the parameters have no spring"
    };
    let v0 = Vehicle::new(p0).map_err(|e| anyhow::anyhow!("{e}"))?;
    let v1 = Vehicle::new(p1.clone()).map_err(|e| anyhow::anyhow!("{e}"))?;
    let n = opts.samples.max(1);
    let c0 = constant_speed_cycle(&v0, n);
    let c1 = constant_speed_cycle(&v1, n);
    let rows: Vec<Row> = c0
        .samples
        .iter()
        .zip(&c1.samples)
        .map(|(a, b)| {
            let (_, _, springs) = v1.pose(a.crank_angle);
            Row {
                crank_angle_deg: a.crank_angle.to_degrees(),
                crank_angle_rad: a.crank_angle,
                coupler_angle_right_rad: a.coupler_angle_right,
                rocker_angle_right_rad: a.rocker_angle_right,
                coupler_angle_left_rad: a.coupler_angle_left,
                rocker_angle_left_rad: a.rocker_angle_left,
                flap_angle_right_deg: a.flap_angle_right.to_degrees(),
                flap_angle_left_deg: a.flap_angle_left.to_degrees(),
                lift_right_n: a.lift_right,
                lift_left_n: a.lift_left,
                lift_n: a.lift,
                thrust_right_n: a.thrust_right,
                thrust_left_n: a.thrust_left,
                thrust_n: a.thrust,
                load_inertia_nm: a.load.inertia,
                load_gravity_nm: a.load.gravity,
                load_aero_nm: a.load.aero,
                load_total_no_spring_nm: a.load.total,
                load_spring_right_nm: -springs[0].torque,
                load_spring_left_nm: -springs[1].torque,
                load_spring_nm: b.load.spring,
                load_total_with_spring_nm: b.load.total,
                crank_power_no_spring_w: a.crank_power,
                crank_power_with_spring_w: b.crank_power,
                aero_power_w: a.aero_power,
                kinetic_energy_j: a.kinetic_energy,
                potential_energy_no_spring_j: a.potential_energy,
                potential_energy_with_spring_j: b.potential_energy,
                spring_length_right_m: springs[0].length,
                spring_length_left_m: springs[1].length,
                spring_force_right_n: springs[0].force,
            }
        })
        .collect();
    write_rows(&out.join("cycle.csv"), &rows)?;
    let s1 = &p1.spring;
    let summary = json!({
        "samples": n,
        "no_spring": analysis::summary_json(&c0.summary),
        "with_spring": {
            "spring": { "stiffness_N_m": s1.stiffness, "free_length_m": s1.free_length, "attachment_m": s1.attachment },
            "source": source,
            "summary": analysis::summary_json(&c1.summary),
        },
        "reductions": analysis::reductions(&c0.summary, &c1.summary),
        "strokes": analysis::strokes_json(&v0),
        "paper": {
            "mean_lift_N": paper::MEAN_LIFT,
            "mean_thrust_N": paper::MEAN_THRUST,
            "reduction_percent": paper::REDUCTION_PERCENT,
        }
    });
    write_json(&out.join("summary.json"), &summary)?;
    if opts.plots {
        plots(&v0, &rows, &c0.summary, &c1.summary, s1, out)?;
    }
    Ok(summary)
}

/// The points (crank angle [deg], column) of a column, the cycle closed at 360 deg.
fn col(rows: &[Row], y: impl Fn(&Row) -> f64) -> Vec<(f64, f64)> {
    let mut pts: Vec<(f64, f64)> = rows.iter().map(|r| (r.crank_angle_deg, y(r))).collect();
    if let Some(first) = rows.first() {
        pts.push((360.0, y(first)));
    }
    pts
}

fn plots(
    v: &Vehicle,
    rows: &[Row],
    s0: &flapping_wing::model::cycle::CycleSummary,
    s1: &flapping_wing::model::cycle::CycleSummary,
    spring: &flapping_wing::model::params::Spring,
    out: &Path,
) -> Result<()> {
    let spans = analysis::downstroke_spans(v);
    let base = |title: &str, y: &str| Panel {
        title: title.to_string(),
        x_label: "crank angle θ1 [deg]".to_string(),
        y_label: y.to_string(),
        spans: spans.clone(),
        x_range: Some((0.0, 360.0)),
        ..Default::default()
    };
    let mut p13 = base(
        "Aerodynamic and inertia load torques at the crank (cf. paper Fig. 13)",
        "load torque [N m]",
    );
    p13.series = vec![
        Series::line("aerodynamic", col(rows, |r| r.load_aero_nm), PALETTE[0]),
        Series::line("inertia", col(rows, |r| r.load_inertia_nm), PALETTE[1]),
        Series::line("gravity", col(rows, |r| r.load_gravity_nm), PALETTE[2]).thin(),
        Series::line(
            "total (no spring)",
            col(rows, |r| r.load_total_no_spring_nm),
            PALETTE[5],
        )
        .dashed(),
    ];
    p13.headroom = 0.3;
    save(&out.join("fig13_moments.png"), &[p13], 1000, 560)?;

    let mut p14 = base(
        "Lift and thrust over a cycle (cf. paper Fig. 14)",
        "force [N]",
    );
    p14.series = vec![
        Series::line("total lift", col(rows, |r| r.lift_n), PALETTE[0]),
        Series::line("total thrust", col(rows, |r| r.thrust_n), PALETTE[1]),
        Series::line(
            "lift, right wing",
            col(rows, |r| r.lift_right_n),
            PALETTE[0],
        )
        .thin()
        .dashed(),
        Series::line("lift, left wing", col(rows, |r| r.lift_left_n), PALETTE[3])
            .thin()
            .dashed(),
        Series::line(
            "thrust, right wing",
            col(rows, |r| r.thrust_right_n),
            PALETTE[1],
        )
        .thin()
        .dashed(),
        Series::line(
            "thrust, left wing",
            col(rows, |r| r.thrust_left_n),
            PALETTE[4],
        )
        .thin()
        .dashed(),
    ];
    p14.lines = vec![
        RefLine {
            label: format!(
                "paper mean lift {} N (ours {:.4} N)",
                paper::MEAN_LIFT,
                s0.mean_lift
            ),
            value: paper::MEAN_LIFT,
            vertical: false,
            color: plotters::style::BLACK,
        },
        RefLine {
            label: format!(
                "paper mean thrust {} N (ours {:.4} N)",
                paper::MEAN_THRUST,
                s0.mean_thrust
            ),
            value: paper::MEAN_THRUST,
            vertical: false,
            color: plotters::style::RGBColor(120, 120, 120),
        },
    ];
    p14.legend = Some(SeriesLabelPosition::UpperMiddle);
    p14.headroom = 0.55;
    save(&out.join("fig14_lift_thrust.png"), &[p14], 1000, 620)?;

    let spring_label = format!(
        "ks = {:.1} N/m, l0 = {:.3} m, r = {:.3} m",
        spring.stiffness, spring.free_length, spring.attachment
    );
    let mut p17 = base(
        &format!("Spring load torque at the crank (cf. paper Fig. 17): {spring_label}"),
        "load torque [N m]",
    );
    p17.series = vec![
        Series::line("both springs", col(rows, |r| r.load_spring_nm), PALETTE[2]),
        Series::line(
            "right spring",
            col(rows, |r| r.load_spring_right_nm),
            PALETTE[0],
        )
        .thin()
        .dashed(),
        Series::line(
            "left spring",
            col(rows, |r| r.load_spring_left_nm),
            PALETTE[1],
        )
        .thin()
        .dashed(),
    ];
    p17.headroom = 0.35;
    save(&out.join("fig17_spring_torque.png"), &[p17], 1000, 560)?;

    let mut p18 = base(
        "Load torque with and without springs (cf. paper Fig. 18)",
        "load torque [N m]",
    );
    p18.series = vec![
        Series::line(
            format!("without springs (F = {:.3})", s0.peak_to_mean),
            col(rows, |r| r.load_total_no_spring_nm),
            PALETTE[5],
        ),
        Series::line(
            format!("with springs (F = {:.3})", s1.peak_to_mean),
            col(rows, |r| r.load_total_with_spring_nm),
            PALETTE[2],
        ),
    ];
    p18.headroom = 0.3;
    p18.lines = vec![RefLine {
        label: format!("mean {:.4} N m", s0.mean_load),
        value: s0.mean_load,
        vertical: false,
        color: plotters::style::BLACK,
    }];
    save(&out.join("fig18_load_torque.png"), &[p18], 1000, 560)?;

    let deg = |y: fn(&Row) -> f64| col(rows, |r| y(r).to_degrees());
    let mut pa = base("Flap angles", "flap angle φ [deg]");
    pa.series = vec![
        Series::line(
            "right wing φR",
            col(rows, |r| r.flap_angle_right_deg),
            PALETTE[0],
        ),
        Series::line(
            "left wing φL",
            col(rows, |r| r.flap_angle_left_deg),
            PALETTE[1],
        ),
    ];
    let mut pl = base("Link angles", "link angle [deg]");
    pl.series = vec![
        Series::line(
            "coupler θ2 (right)",
            deg(|r| r.coupler_angle_right_rad),
            PALETTE[0],
        ),
        Series::line(
            "rocker θ3 (right)",
            deg(|r| r.rocker_angle_right_rad),
            PALETTE[2],
        ),
        Series::line(
            "coupler θ4 (left)",
            deg(|r| r.coupler_angle_left_rad),
            PALETTE[1],
        ),
        Series::line(
            "rocker θ5 (left)",
            deg(|r| r.rocker_angle_left_rad),
            PALETTE[4],
        ),
    ];
    pa.headroom = 0.3;
    pl.headroom = 0.45;
    save(&out.join("angles.png"), &[pa, pl], 1000, 480)?;
    Ok(())
}
