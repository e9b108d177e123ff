//! `sweep`: cycle summaries over one named parameter or a grid of two (Figs. 15 and 16).

use std::path::Path;

use anyhow::Result;
use flapping_wing::model::cycle::CycleSummary;
use flapping_wing::model::Params;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde_json::{json, Value};

use crate::analysis::{self, paper};
use crate::output::{write_csv, write_json};
use crate::paths;
use crate::plot::{save, Mark, Panel, RefLine, Series, PALETTE};

/// One swept axis.
#[derive(Debug, Clone)]
pub struct Axis {
    /// Dotted parameter path.
    pub path: String,
    /// Values in SI units.
    pub values: Vec<f64>,
    /// Factor from SI to the unit shown in the plots and the `_shown` column.
    pub show_factor: f64,
    /// Label of the shown unit.
    pub show_label: String,
}

/// `n` evenly spaced values from `from` to `to` inclusive.
pub fn linspace(from: f64, to: f64, n: usize) -> Vec<f64> {
    match n {
        0 => vec![],
        1 => vec![from],
        _ => (0..n)
            .map(|i| from + (to - from) * i as f64 / (n - 1) as f64)
            .collect(),
    }
}

/// Summary columns written for every point.
pub const SUMMARY_COLUMNS: [&str; 9] = [
    "mean_lift_N",
    "mean_thrust_N",
    "propulsive_efficiency",
    "mean_aero_power_W",
    "mean_crank_power_W",
    "mean_load_Nm",
    "max_load_Nm",
    "min_load_Nm",
    "F_max_over_mean",
];

fn summary_row(s: &Option<CycleSummary>) -> Vec<f64> {
    match s {
        Some(s) => vec![
            s.mean_lift,
            s.mean_thrust,
            s.efficiency,
            s.mean_aero_power,
            s.mean_crank_power,
            s.mean_load,
            s.max_load,
            s.min_load,
            s.peak_to_mean,
        ],
        None => vec![f64::NAN; SUMMARY_COLUMNS.len()],
    }
}

/// One evaluated point: its coordinates, the summary (if valid) and the error (if not).
pub type Point = (Vec<f64>, Option<CycleSummary>, Option<String>);

/// Evaluates the cycle at every point of the grid (in parallel, with a progress bar when
/// `progress`); a point whose parameters are invalid gives `None` and its message.
pub fn evaluate(
    params: &Params,
    axes: &[Axis],
    samples: usize,
    progress: bool,
) -> Result<Vec<Point>> {
    for a in axes {
        paths::get(params, &a.path)?;
    }
    let mut points: Vec<Vec<f64>> = vec![vec![]];
    for a in axes {
        points = points
            .into_iter()
            .flat_map(|p| {
                a.values.iter().map(move |v| {
                    let mut q = p.clone();
                    q.push(*v);
                    q
                })
            })
            .collect();
    }
    let bar = if progress {
        let b = ProgressBar::new(points.len() as u64);
        b.set_style(
            ProgressStyle::with_template("{msg} [{bar:40}] {pos}/{len} ({eta} left)")
                .expect("valid template")
                .progress_chars("=> "),
        );
        b.set_message("sweep");
        b
    } else {
        ProgressBar::hidden()
    };
    let out = points
        .into_par_iter()
        .map(|pt| {
            let mut p = params.clone();
            let mut err = None;
            for (a, v) in axes.iter().zip(&pt) {
                match paths::set(&p, &a.path, *v) {
                    Ok(q) => p = q,
                    Err(e) => {
                        err = Some(format!("{e:#}"));
                        break;
                    }
                }
            }
            let s = if err.is_none() {
                match analysis::summary(&p, samples) {
                    Ok(s) => Some(s),
                    Err(e) => {
                        err = Some(format!("{e:#}"));
                        None
                    }
                }
            } else {
                None
            };
            bar.inc(1);
            (pt, s, err)
        })
        .collect();
    bar.finish_and_clear();
    Ok(out)
}

/// What to plot.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Figure {
    /// Paper Fig. 15: twist rate.
    Twist,
    /// Paper Fig. 16: flight speed, with the weight line.
    Speed,
    /// Any parameter.
    General,
}

/// Runs the sweep, writes `sweep.csv`, `sweep.json` and a plot into `out`.
#[allow(clippy::too_many_arguments)]
pub fn run(
    params: &Params,
    axes: &[Axis],
    samples: usize,
    figure: Figure,
    weight: f64,
    plots: bool,
    progress: bool,
    out: &Path,
) -> Result<Value> {
    super::ensure_dir(out)?;
    let res = evaluate(params, axes, samples, progress)?;
    let mut header: Vec<String> = Vec::new();
    for a in axes {
        header.push(a.path.clone());
        header.push(format!("{}_{}", a.path, a.show_label.replace('/', "_per_")));
    }
    header.extend(SUMMARY_COLUMNS.iter().map(|s| s.to_string()));
    let rows: Vec<Vec<f64>> = res
        .iter()
        .map(|(pt, s, _)| {
            let mut r = Vec::new();
            for (a, v) in axes.iter().zip(pt) {
                r.push(*v);
                r.push(v * a.show_factor);
            }
            r.extend(summary_row(s));
            r
        })
        .collect();
    let h: Vec<&str> = header.iter().map(|s| s.as_str()).collect();
    write_csv(&out.join("sweep.csv"), &h, &rows)?;
    let errors: Vec<Value> = res
        .iter()
        .filter_map(|(pt, _, e)| e.as_ref().map(|e| json!({"point": pt, "error": e})))
        .collect();
    let mut info = json!({
        "axes": axes.iter().map(|a| json!({"parameter": a.path, "values_SI": a.values})).collect::<Vec<_>>(),
        "samples": samples,
        "points": rows.len(),
        "invalid_points": errors,
    });
    if axes.len() == 1 {
        info["findings"] = findings(&res, figure, weight, axes[0].show_factor);
    }
    write_json(&out.join("sweep.json"), &info)?;
    if plots {
        plot(&res, axes, figure, weight, out)?;
    }
    Ok(info)
}

/// Where the curves peak, and (speed sweeps) where the mean lift crosses the weight.
fn findings(res: &[Point], figure: Figure, weight: f64, show: f64) -> Value {
    let ok: Vec<(f64, &CycleSummary)> = res
        .iter()
        .filter_map(|(p, s, _)| s.as_ref().map(|s| (p[0], s)))
        .collect();
    let argmax = |f: &dyn Fn(&CycleSummary) -> f64| {
        ok.iter()
            .filter(|(_, s)| f(s).is_finite())
            .max_by(|a, b| f(a.1).total_cmp(&f(b.1)))
            .map(|(x, s)| json!({"at_SI": x, "at_shown": x * show, "value": f(s)}))
    };
    let mut v = json!({
        "max_mean_lift": argmax(&|s| s.mean_lift),
        "max_mean_thrust": argmax(&|s| s.mean_thrust),
        "max_efficiency": argmax(&|s| s.efficiency),
    });
    // Sign changes of (lift - weight), linearly interpolated.
    let mut crossings = Vec::new();
    for w in ok.windows(2) {
        let (a, b) = (w[0].1.mean_lift - weight, w[1].1.mean_lift - weight);
        if a == 0.0 || a * b < 0.0 {
            let x = w[0].0 + (w[1].0 - w[0].0) * a / (a - b);
            crossings.push(x);
        }
    }
    v["lift_equals_weight_at_shown"] =
        json!(crossings.iter().map(|x| x * show).collect::<Vec<_>>());
    v["lift_equals_weight_at_SI"] = json!(crossings);
    v["weight_N"] = json!(weight);
    if figure == Figure::Twist {
        v["cruise_conditions_hold_at_shown"] = json!(ok
            .iter()
            .filter(|(_, s)| s.mean_lift >= weight
                && s.mean_thrust > 0.0
                && s.efficiency > 0.0
                && s.efficiency < 1.0)
            .map(|(x, _)| *x * show)
            .collect::<Vec<_>>());
    }
    v
}

fn plot(res: &[Point], axes: &[Axis], figure: Figure, weight: f64, out: &Path) -> Result<()> {
    let a = &axes[0];
    let xl = format!("{} [{}]", a.path, a.show_label);
    let x_label = match figure {
        Figure::Twist => format!("twist rate β0 [{}]", a.show_label),
        Figure::Speed => format!("flight speed U [{}]", a.show_label),
        Figure::General => xl,
    };
    let groups: Vec<(Option<f64>, Vec<&Point>)> = if axes.len() == 2 {
        axes[1]
            .values
            .iter()
            .map(|v2| (Some(*v2), res.iter().filter(|r| r.0[1] == *v2).collect()))
            .collect()
    } else {
        vec![(None, res.iter().collect())]
    };
    let mk = |title: &str, y: &str, f: &dyn Fn(&CycleSummary) -> f64| {
        let series = groups
            .iter()
            .take(PALETTE.len())
            .enumerate()
            .map(|(i, (v2, pts))| {
                let label = match v2 {
                    Some(v) => format!(
                        "{} = {:.4} {}",
                        axes[1].path,
                        v * axes[1].show_factor,
                        axes[1].show_label
                    ),
                    None => String::new(),
                };
                let p: Vec<(f64, f64)> = pts
                    .iter()
                    .filter_map(|(pt, s, _)| s.as_ref().map(|s| (pt[0] * a.show_factor, f(s))))
                    .collect();
                Series::line(label, p, PALETTE[i]).with_markers()
            })
            .collect();
        Panel {
            title: title.to_string(),
            x_label: x_label.clone(),
            y_label: y.to_string(),
            series,
            headroom: 0.2,
            ..Default::default()
        }
    };
    let mut lift = mk("Mean lift", "mean lift [N]", &|s| s.mean_lift);
    let mut thrust = mk("Mean thrust", "mean thrust [N]", &|s| s.mean_thrust);
    let mut eff = mk(
        "Propulsive efficiency (points outside [-0.5, 1.5] left out)",
        "efficiency [-]",
        &|s| s.efficiency,
    );
    eff.y_range = Some((-0.5, 1.5));
    let clipped: Vec<Series> = eff
        .series
        .iter()
        .map(|s| {
            let mut s = s.clone();
            s.points.retain(|q| (-0.5..=1.5).contains(&q.1));
            s
        })
        .collect();
    eff.title = if res
        .iter()
        .any(|r| r.1.is_some_and(|s| !(-0.5..=1.5).contains(&s.efficiency)))
    {
        eff.series = clipped;
        eff.title
    } else {
        eff.y_range = None;
        "Propulsive efficiency".into()
    };
    let black = plotters::style::BLACK;
    match figure {
        Figure::Twist => {
            let x = paper::TWIST_DEG_PER_M;
            lift.title = "Selection of β0 (cf. paper Fig. 15): mean lift".into();
            for p in [&mut lift, &mut thrust, &mut eff] {
                p.lines.push(RefLine {
                    label: "paper's choice β0 = 52.49 deg/m (16 deg/ft)".into(),
                    value: x,
                    vertical: true,
                    color: black,
                });
            }
            lift.marks.push(Mark {
                label: "paper: 0.4568 N at its β0".into(),
                at: (x, paper::MEAN_LIFT),
            });
            thrust.marks.push(Mark {
                label: "paper: 0.0675 N at its β0".into(),
                at: (x, paper::MEAN_THRUST),
            });
        }
        Figure::Speed => {
            lift.title = "Flight speed for cruise (cf. paper Fig. 16): mean lift".into();
            lift.lines.push(RefLine {
                label: format!("weight {:.4} N", weight),
                value: weight,
                vertical: false,
                color: black,
            });
            for p in [&mut lift, &mut thrust, &mut eff] {
                p.lines.push(RefLine {
                    label: "paper U = 5 m/s".into(),
                    value: paper::SPEED,
                    vertical: true,
                    color: plotters::style::RGBColor(120, 120, 120),
                });
            }
            lift.marks.push(Mark {
                label: "paper: 0.4568 N at 5 m/s".into(),
                at: (paper::SPEED, paper::MEAN_LIFT),
            });
            thrust.marks.push(Mark {
                label: "paper: 0.0675 N at 5 m/s".into(),
                at: (paper::SPEED, paper::MEAN_THRUST),
            });
        }
        Figure::General => {}
    }
    eff.lines.push(RefLine {
        label: "efficiency bounds 0 and 1".into(),
        value: 0.0,
        vertical: false,
        color: plotters::style::RGBColor(160, 160, 160),
    });
    thrust.lines.push(RefLine {
        label: "zero thrust".into(),
        value: 0.0,
        vertical: false,
        color: plotters::style::RGBColor(160, 160, 160),
    });
    let name = match figure {
        Figure::Twist => "fig15_twist_sweep.png",
        Figure::Speed => "fig16_speed_sweep.png",
        Figure::General => "sweep.png",
    };
    save(&out.join(name), &[lift, thrust, eff], 900, 400)
}
