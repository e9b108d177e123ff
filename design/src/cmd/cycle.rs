//! `cycle`: the constant-speed cycle of the paper (Figs. 13, 14, 17, 18).

use std::path::Path;

use anyhow::Result;
use flapping_wing::model::cycle::constant_speed_cycle;
use flapping_wing::model::{Params, Vehicle};
use plotters::prelude::SeriesLabelPosition;
use serde_json::{json, Value};

use crate::analysis::{self, paper};
use crate::output::{write_csv, write_json};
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

/// Column names of `cycle.csv`.
pub const COLUMNS: [&str; 31] = [
    "crank_angle_deg",
    "crank_angle_rad",
    "coupler_angle_right_rad",
    "rocker_angle_right_rad",
    "coupler_angle_left_rad",
    "rocker_angle_left_rad",
    "flap_angle_right_deg",
    "flap_angle_left_deg",
    "lift_right_N",
    "lift_left_N",
    "lift_N",
    "thrust_right_N",
    "thrust_left_N",
    "thrust_N",
    "load_inertia_Nm",
    "load_gravity_Nm",
    "load_aero_Nm",
    "load_total_no_spring_Nm",
    "load_spring_right_Nm",
    "load_spring_left_Nm",
    "load_spring_Nm",
    "load_total_with_spring_Nm",
    "crank_power_no_spring_W",
    "crank_power_with_spring_W",
    "aero_power_W",
    "kinetic_energy_J",
    "potential_energy_no_spring_J",
    "potential_energy_with_spring_J",
    "spring_length_right_m",
    "spring_length_left_m",
    "spring_force_right_N",
];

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
    let rows: Vec<Vec<f64>> = c0
        .samples
        .iter()
        .zip(&c1.samples)
        .map(|(a, b)| {
            let (_, _, springs) = v1.pose(a.crank_angle);
            vec![
                a.crank_angle.to_degrees(),
                a.crank_angle,
                a.coupler_angle_right,
                a.rocker_angle_right,
                a.coupler_angle_left,
                a.rocker_angle_left,
                a.flap_angle_right.to_degrees(),
                a.flap_angle_left.to_degrees(),
                a.lift_right,
                a.lift_left,
                a.lift,
                a.thrust_right,
                a.thrust_left,
                a.thrust,
                a.load.inertia,
                a.load.gravity,
                a.load.aero,
                a.load.total,
                -springs[0].torque,
                -springs[1].torque,
                b.load.spring,
                b.load.total,
                a.crank_power,
                b.crank_power,
                a.aero_power,
                a.kinetic_energy,
                a.potential_energy,
                b.potential_energy,
                springs[0].length,
                springs[1].length,
                springs[0].force,
            ]
        })
        .collect();
    write_csv(&out.join("cycle.csv"), &COLUMNS, &rows)?;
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

fn col(rows: &[Vec<f64>], name: &str) -> Vec<(f64, f64)> {
    let j = COLUMNS
        .iter()
        .position(|c| *c == name)
        .expect("known column");
    let mut pts: Vec<(f64, f64)> = rows.iter().map(|r| (r[0], r[j])).collect();
    // Close the cycle at 360 deg.
    if let Some(first) = rows.first() {
        pts.push((360.0, first[j]));
    }
    pts
}

fn plots(
    v: &Vehicle,
    rows: &[Vec<f64>],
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
        Series::line("aerodynamic", col(rows, "load_aero_Nm"), PALETTE[0]),
        Series::line("inertia", col(rows, "load_inertia_Nm"), PALETTE[1]),
        Series::line("gravity", col(rows, "load_gravity_Nm"), PALETTE[2]).thin(),
        Series::line(
            "total (no spring)",
            col(rows, "load_total_no_spring_Nm"),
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
        Series::line("total lift", col(rows, "lift_N"), PALETTE[0]),
        Series::line("total thrust", col(rows, "thrust_N"), PALETTE[1]),
        Series::line("lift, right wing", col(rows, "lift_right_N"), PALETTE[0])
            .thin()
            .dashed(),
        Series::line("lift, left wing", col(rows, "lift_left_N"), PALETTE[3])
            .thin()
            .dashed(),
        Series::line(
            "thrust, right wing",
            col(rows, "thrust_right_N"),
            PALETTE[1],
        )
        .thin()
        .dashed(),
        Series::line("thrust, left wing", col(rows, "thrust_left_N"), PALETTE[4])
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
        Series::line("both springs", col(rows, "load_spring_Nm"), PALETTE[2]),
        Series::line(
            "right spring",
            col(rows, "load_spring_right_Nm"),
            PALETTE[0],
        )
        .thin()
        .dashed(),
        Series::line("left spring", col(rows, "load_spring_left_Nm"), PALETTE[1])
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
            col(rows, "load_total_no_spring_Nm"),
            PALETTE[5],
        ),
        Series::line(
            format!("with springs (F = {:.3})", s1.peak_to_mean),
            col(rows, "load_total_with_spring_Nm"),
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

    let deg = |name: &str| {
        col(rows, name)
            .into_iter()
            .map(|(x, y)| (x, y.to_degrees()))
            .collect::<Vec<_>>()
    };
    let mut pa = base("Flap angles", "flap angle φ [deg]");
    pa.series = vec![
        Series::line(
            "right wing φR",
            col(rows, "flap_angle_right_deg"),
            PALETTE[0],
        ),
        Series::line("left wing φL", col(rows, "flap_angle_left_deg"), PALETTE[1]),
    ];
    let mut pl = base("Link angles", "link angle [deg]");
    pl.series = vec![
        Series::line(
            "coupler θ2 (right)",
            deg("coupler_angle_right_rad"),
            PALETTE[0],
        ),
        Series::line(
            "rocker θ3 (right)",
            deg("rocker_angle_right_rad"),
            PALETTE[2],
        ),
        Series::line(
            "coupler θ4 (left)",
            deg("coupler_angle_left_rad"),
            PALETTE[1],
        ),
        Series::line("rocker θ5 (left)", deg("rocker_angle_left_rad"), PALETTE[4]),
    ];
    pa.headroom = 0.3;
    pl.headroom = 0.45;
    save(&out.join("angles.png"), &[pa, pl], 1000, 480)?;
    Ok(())
}
