//! `sweep`: cycle summaries over one named parameter or a grid of two (Figs. 15 and 16).

use std::io::IsTerminal;
use std::path::Path;

use anyhow::Result;
use flapping_wing::model::cycle::CycleSummary;
use flapping_wing::model::Params;
use indicatif::{ProgressBar, ProgressStyle};
use rayon::prelude::*;
use serde::Serialize;
use serde_json::{json, Value};

use super::{Common, Weight};
use crate::analysis::{self, paper};
use crate::output::{write_json, write_keyed_rows};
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

/// Command-line arguments of `sweep`: which sweep.
#[derive(clap::Args, Debug, Clone)]
pub struct Args {
    #[command(subcommand)]
    kind: Kind,
}

/// The sweeps.
#[derive(clap::Subcommand, Debug, Clone)]
enum Kind {
    /// Twist rate beta0 (paper Fig. 15); range in deg/m.
    Twist {
        #[command(flatten)]
        common: Common,
        #[command(flatten)]
        weight: Weight,
        /// First value [deg/m].
        #[arg(long, default_value_t = 0.0)]
        from: f64,
        /// Last value [deg/m].
        #[arg(long, default_value_t = 100.0)]
        to: f64,
        /// Number of values.
        #[arg(long, short, default_value_t = 51)]
        n: usize,
    },
    /// Flight speed U (paper Fig. 16); range in m/s.
    Speed {
        #[command(flatten)]
        common: Common,
        #[command(flatten)]
        weight: Weight,
        /// First value [m/s].
        #[arg(long, default_value_t = 2.0)]
        from: f64,
        /// Last value [m/s].
        #[arg(long, default_value_t = 12.0)]
        to: f64,
        /// Number of values.
        #[arg(long, short, default_value_t = 51)]
        n: usize,
    },
    /// Any named parameter (dotted path, e.g. drive.frequency), or a grid of two.
    Param {
        #[command(flatten)]
        common: Common,
        #[command(flatten)]
        weight: Weight,
        /// Parameter (dotted path into the parameter file).
        name: String,
        /// First value (SI, or deg with --deg).
        #[arg(long)]
        from: f64,
        /// Last value.
        #[arg(long)]
        to: f64,
        /// Number of values.
        #[arg(long, short, default_value_t = 21)]
        n: usize,
        /// Second parameter for a grid.
        #[arg(long, requires_all = ["from2", "to2"])]
        name2: Option<String>,
        /// First value of the second parameter.
        #[arg(long)]
        from2: Option<f64>,
        /// Last value of the second parameter.
        #[arg(long)]
        to2: Option<f64>,
        /// Number of values of the second parameter.
        #[arg(long, default_value_t = 5)]
        n2: usize,
        /// Values are in degrees (deg/m for a twist rate): for angle parameters.
        #[arg(long)]
        deg: bool,
    },
}

/// An axis of `n` values from `from` to `to`, given in degrees when `deg`.
fn axis(path: &str, from: f64, to: f64, n: usize, deg: bool) -> Axis {
    let f = if deg { 1f64.to_radians() } else { 1.0 };
    Axis {
        path: path.to_string(),
        values: linspace(from * f, to * f, n),
        show_factor: 1.0 / f,
        show_label: if deg { "deg".into() } else { "SI".into() },
    }
}

impl Args {
    /// Builds the axes, loads the parameter file and runs.
    pub fn run(self) -> Result<Value> {
        let (common, weight, axes, fig) = match self.kind {
            Kind::Twist {
                common,
                weight,
                from,
                to,
                n,
            } => {
                let mut a = axis("aero.twist_rate", from, to, n, true);
                a.show_label = "deg/m".into();
                (common, weight, vec![a], Figure::Twist)
            }
            Kind::Speed {
                common,
                weight,
                from,
                to,
                n,
            } => {
                let mut a = axis("flight.speed", from, to, n, false);
                a.show_label = "m/s".into();
                (common, weight, vec![a], Figure::Speed)
            }
            Kind::Param {
                common,
                weight,
                name,
                from,
                to,
                n,
                name2,
                from2,
                to2,
                n2,
                deg,
            } => {
                let mut axes = vec![axis(&name, from, to, n, deg)];
                if let (Some(n2name), Some(f2), Some(t2)) = (name2, from2, to2) {
                    axes.push(axis(&n2name, f2, t2, n2, deg));
                }
                (common, weight, axes, Figure::General)
            }
        };
        let p = paths::load(common.params.as_deref())?;
        let progress = !common.quiet && std::io::stderr().is_terminal();
        run(
            &p,
            &axes,
            common.samples,
            fig,
            weight.newtons(p.flight.gravity),
            !common.no_plots,
            progress,
            &common.out,
        )
    }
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

/// The summary columns of a point in `sweep.csv` (NaN where the point is invalid; the serde
/// names are the column names).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct SummaryRow {
    /// Mean lift [N].
    #[serde(rename = "mean_lift_N")]
    pub mean_lift_n: f64,
    /// Mean thrust [N].
    #[serde(rename = "mean_thrust_N")]
    pub mean_thrust_n: f64,
    /// Propulsive efficiency [-].
    pub propulsive_efficiency: f64,
    /// Mean aerodynamic power [W].
    #[serde(rename = "mean_aero_power_W")]
    pub mean_aero_power_w: f64,
    /// Mean crank power [W].
    #[serde(rename = "mean_crank_power_W")]
    pub mean_crank_power_w: f64,
    /// Mean load torque [N m].
    #[serde(rename = "mean_load_Nm")]
    pub mean_load_nm: f64,
    /// Largest load torque [N m].
    #[serde(rename = "max_load_Nm")]
    pub max_load_nm: f64,
    /// Smallest load torque [N m].
    #[serde(rename = "min_load_Nm")]
    pub min_load_nm: f64,
    /// F = max / mean load torque [-].
    #[serde(rename = "F_max_over_mean")]
    pub f_max_over_mean: f64,
}

impl Default for SummaryRow {
    fn default() -> Self {
        Self::from(None)
    }
}

impl From<Option<&CycleSummary>> for SummaryRow {
    fn from(s: Option<&CycleSummary>) -> Self {
        match s {
            Some(s) => SummaryRow {
                mean_lift_n: s.mean_lift,
                mean_thrust_n: s.mean_thrust,
                propulsive_efficiency: s.efficiency,
                mean_aero_power_w: s.mean_aero_power,
                mean_crank_power_w: s.mean_crank_power,
                mean_load_nm: s.mean_load,
                max_load_nm: s.max_load,
                min_load_nm: s.min_load,
                f_max_over_mean: s.peak_to_mean,
            },
            None => SummaryRow {
                mean_lift_n: f64::NAN,
                mean_thrust_n: f64::NAN,
                propulsive_efficiency: f64::NAN,
                mean_aero_power_w: f64::NAN,
                mean_crank_power_w: f64::NAN,
                mean_load_nm: f64::NAN,
                max_load_nm: f64::NAN,
                min_load_nm: f64::NAN,
                f_max_over_mean: f64::NAN,
            },
        }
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
    let mut keys: Vec<String> = Vec::new();
    for a in axes {
        keys.push(a.path.clone());
        keys.push(format!("{}_{}", a.path, a.show_label.replace('/', "_per_")));
    }
    let summaries: Vec<SummaryRow> = res.iter().map(|(_, s, _)| s.as_ref().into()).collect();
    let coordinates = res.iter().map(|(pt, _, _)| {
        axes.iter()
            .zip(pt)
            .flat_map(|(a, v)| [*v, v * a.show_factor])
            .collect::<Vec<f64>>()
    });
    write_keyed_rows(&out.join("sweep.csv"), &keys, coordinates.zip(&summaries))?;
    let errors: Vec<Value> = res
        .iter()
        .filter_map(|(pt, _, e)| e.as_ref().map(|e| json!({"point": pt, "error": e})))
        .collect();
    let mut info = json!({
        "axes": axes.iter().map(|a| json!({"parameter": a.path, "values_SI": a.values})).collect::<Vec<_>>(),
        "samples": samples,
        "points": res.len(),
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
