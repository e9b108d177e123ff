//! `trim`: the cruise condition of the paper (mean lift equals the weight, thrust positive,
//! propulsive efficiency in (0, 1)), solved for the flight speed or another parameter.

use std::path::Path;

use anyhow::{bail, Result};
use flapping_wing::model::cycle::CycleSummary;
use flapping_wing::model::Params;
use serde::Serialize;
use serde_json::{json, Value};

use crate::analysis;
use crate::output::{write_json, write_keyed_rows};
use crate::paths;
use crate::plot::{save, Mark, Panel, RefLine, Series, PALETTE};

use super::sweep::{evaluate, linspace, Axis};
use super::{Common, Weight};

/// Options of `trim`.
#[derive(Debug, Clone)]
pub struct Options {
    /// Parameter solved for.
    pub path: String,
    /// Search interval in SI units.
    pub from: f64,
    /// Search interval in SI units.
    pub to: f64,
    /// Scan points used to bracket the roots.
    pub scan: usize,
    /// Weight to balance [N].
    pub weight: f64,
    /// Samples per revolution.
    pub samples: usize,
    /// Factor and unit label for display.
    pub show: (f64, String),
    /// Write the plot.
    pub plots: bool,
}

/// Command-line arguments of `trim`.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    #[command(flatten)]
    common: Common,
    #[command(flatten)]
    weight: Weight,
    /// Parameter to solve for (dotted path).
    #[arg(long, default_value = "flight.speed")]
    param: String,
    /// Lower end of the search interval (SI, or deg with --deg).
    #[arg(long, default_value_t = 1.0)]
    from: f64,
    /// Upper end of the search interval.
    #[arg(long, default_value_t = 15.0)]
    to: f64,
    /// Points of the bracketing scan.
    #[arg(long, default_value_t = 29)]
    scan: usize,
    /// The interval is in degrees (deg/m for a twist rate).
    #[arg(long)]
    deg: bool,
}

impl Args {
    /// Loads the parameter file and runs.
    pub fn run(self) -> Result<Value> {
        let c = &self.common;
        let p = paths::load(c.params.as_deref())?;
        let f = if self.deg { 1f64.to_radians() } else { 1.0 };
        let unit = match (self.deg, self.param.as_str()) {
            (true, _) => "deg",
            (false, "flight.speed") => "m/s",
            _ => "SI",
        };
        let opts = Options {
            path: self.param.clone(),
            from: self.from * f,
            to: self.to * f,
            scan: self.scan,
            weight: self.weight.newtons(p.flight.gravity),
            samples: c.samples,
            show: (1.0 / f, unit.into()),
            plots: !c.no_plots,
        };
        run(&p, &opts, &c.out)
    }
}

/// The summary columns of a scan point in `trim_scan.csv`, after the parameter and its shown
/// value (the serde names are the column names).
#[derive(Debug, Clone, Copy, Default, PartialEq, Serialize)]
pub struct ScanRow {
    /// Mean lift [N].
    #[serde(rename = "mean_lift_N")]
    pub mean_lift_n: f64,
    /// Mean lift minus the weight [N].
    #[serde(rename = "lift_minus_weight_N")]
    pub lift_minus_weight_n: f64,
    /// Mean thrust [N].
    #[serde(rename = "mean_thrust_N")]
    pub mean_thrust_n: f64,
    /// Propulsive efficiency [-].
    pub propulsive_efficiency: f64,
    /// Mean aerodynamic power [W].
    #[serde(rename = "mean_aero_power_W")]
    pub mean_aero_power_w: f64,
}

fn margins(x: f64, s: &CycleSummary, weight: f64) -> Value {
    json!({
        "value_SI": x,
        "mean_lift_N": s.mean_lift,
        "lift_minus_weight_N": s.mean_lift - weight,
        "mean_thrust_N": s.mean_thrust,
        "thrust_margin_N": s.mean_thrust,
        "propulsive_efficiency": s.efficiency,
        "efficiency_margin": s.efficiency.min(1.0 - s.efficiency),
        "mean_aero_power_W": s.mean_aero_power,
        "F_max_over_mean": s.peak_to_mean,
        "cruise": s.mean_thrust > 0.0 && s.efficiency > 0.0 && s.efficiency < 1.0,
    })
}

/// Scans the interval, refines every root of (mean lift - weight) by bisection with
/// secant (Illinois) steps to 1e-10 of the interval, and reports each with its margins.
pub fn run(params: &Params, opts: &Options, out: &Path) -> Result<Value> {
    super::ensure_dir(out)?;
    paths::get(params, &opts.path)?;
    let axis = Axis {
        path: opts.path.clone(),
        values: linspace(opts.from, opts.to, opts.scan.max(2)),
        show_factor: opts.show.0,
        show_label: opts.show.1.clone(),
    };
    let scan = evaluate(params, std::slice::from_ref(&axis), opts.samples, false)?;
    let ok: Vec<(f64, CycleSummary)> = scan
        .iter()
        .filter_map(|(p, s, _)| s.map(|s| (p[0], s)))
        .collect();
    if ok.len() < 2 {
        bail!(
            "fewer than two valid points when scanning `{}` over [{}, {}]",
            opts.path,
            opts.from,
            opts.to
        );
    }
    let f = |x: f64| -> Result<(f64, CycleSummary)> {
        let p = paths::set(params, &opts.path, x)?;
        let s = analysis::summary(&p, opts.samples)?;
        Ok((s.mean_lift - opts.weight, s))
    };
    let tol = 1e-10 * (opts.to - opts.from).abs().max(1e-300);
    let mut roots = Vec::new();
    let mut evaluations = ok.len();
    for w in ok.windows(2) {
        let (mut a, mut fa) = (w[0].0, w[0].1.mean_lift - opts.weight);
        let (mut b, mut fb) = (w[1].0, w[1].1.mean_lift - opts.weight);
        if fa == 0.0 {
            roots.push(margins(a, &w[0].1, opts.weight));
            continue;
        }
        if fa * fb >= 0.0 {
            continue;
        }
        let mut side = 0;
        let mut best = if fa.abs() < fb.abs() {
            (a, w[0].1)
        } else {
            (b, w[1].1)
        };
        for _ in 0..200 {
            if (b - a).abs() <= tol {
                break;
            }
            let mut x = (a * fb - b * fa) / (fb - fa);
            if !(x > a.min(b) && x < a.max(b)) {
                x = 0.5 * (a + b);
            }
            let (fx, s) = f(x)?;
            evaluations += 1;
            if fx.abs() <= (best.1.mean_lift - opts.weight).abs() {
                best = (x, s);
            }
            if fx == 0.0 {
                break;
            }
            if fx * fa < 0.0 {
                (b, fb) = (x, fx);
                if side == -1 {
                    fa *= 0.5;
                }
                side = -1;
            } else {
                (a, fa) = (x, fx);
                if side == 1 {
                    fb *= 0.5;
                }
                side = 1;
            }
        }
        let mut m = margins(best.0, &best.1, opts.weight);
        // Strips switching stall make the mean lift jump with the parameter: a root can be
        // a jump across the weight, reported with the final bracket.
        m["bracket_SI"] = json!([a.min(b), a.max(b)]);
        m["jump"] = json!((b - a).abs() <= tol && (best.1.mean_lift - opts.weight).abs() > 1e-9);
        roots.push(m);
    }
    let trim = roots
        .iter()
        .find(|r| r["cruise"].as_bool() == Some(true))
        .cloned();
    let scan: Vec<ScanRow> = ok
        .iter()
        .map(|(_, s)| ScanRow {
            mean_lift_n: s.mean_lift,
            lift_minus_weight_n: s.mean_lift - opts.weight,
            mean_thrust_n: s.mean_thrust,
            propulsive_efficiency: s.efficiency,
            mean_aero_power_w: s.mean_aero_power,
        })
        .collect();
    write_keyed_rows(
        &out.join("trim_scan.csv"),
        &[opts.path.clone(), format!("{}_shown", opts.path)],
        ok.iter().map(|(x, _)| vec![*x, x * opts.show.0]).zip(&scan),
    )?;
    let result = json!({
        "parameter": opts.path,
        "interval_SI": [opts.from, opts.to],
        "weight_N": opts.weight,
        "samples": opts.samples,
        "roots": roots,
        "trim": trim,
        "cycle_evaluations": evaluations,
    });
    write_json(&out.join("trim.json"), &result)?;
    if opts.plots {
        let xl = format!("{} [{}]", opts.path, opts.show.1);
        let pts = |f: &dyn Fn(&CycleSummary) -> f64| {
            ok.iter()
                .map(|(x, s)| (x * opts.show.0, f(s)))
                .collect::<Vec<_>>()
        };
        let mut lift = Panel {
            title: "Cruise trim: mean lift against the weight".into(),
            x_label: xl.clone(),
            y_label: "mean lift [N]".into(),
            series: vec![
                Series::line("mean lift", pts(&|s| s.mean_lift), PALETTE[0]).with_markers()
            ],
            lines: vec![RefLine {
                label: format!("weight {:.4} N", opts.weight),
                value: opts.weight,
                vertical: false,
                color: plotters::style::BLACK,
            }],
            headroom: 0.2,
            ..Default::default()
        };
        let mut margin = Panel {
            title:
                "Margins: thrust and propulsive efficiency (points outside [-0.5, 1.5] left out)"
                    .into(),
            y_range: Some((-0.5, 1.5)),
            x_label: xl,
            y_label: "thrust [N], efficiency [-]".into(),
            series: vec![
                Series::line(
                    "mean thrust [N]",
                    pts(&|s| s.mean_thrust)
                        .into_iter()
                        .filter(|q| (-0.5..=1.5).contains(&q.1))
                        .collect(),
                    PALETTE[1],
                )
                .with_markers(),
                Series::line(
                    "efficiency [-]",
                    pts(&|s| s.efficiency)
                        .into_iter()
                        .filter(|q| (-0.5..=1.5).contains(&q.1))
                        .collect(),
                    PALETTE[2],
                )
                .with_markers(),
            ],
            lines: vec![RefLine {
                label: "zero".into(),
                value: 0.0,
                vertical: false,
                color: plotters::style::RGBColor(150, 150, 150),
            }],
            headroom: 0.2,
            ..Default::default()
        };
        for r in &roots {
            let x = r["value_SI"].as_f64().unwrap_or(f64::NAN) * opts.show.0;
            lift.marks.push(Mark {
                label: format!("root {:.4} {}", x, opts.show.1),
                at: (x, r["mean_lift_N"].as_f64().unwrap_or(f64::NAN)),
            });
            margin.lines.push(RefLine {
                label: format!("root {:.4} {}", x, opts.show.1),
                value: x,
                vertical: true,
                color: plotters::style::BLACK,
            });
        }
        save(&out.join("trim.png"), &[lift, margin], 900, 420)?;
    }
    Ok(result)
}
