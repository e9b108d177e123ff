//! `flapping-design`: the paper's analyses from the command line.

#![forbid(unsafe_code)]
#![warn(missing_docs)]

use std::io::IsTerminal;
use std::path::PathBuf;

use anyhow::{bail, Result};
use clap::{Args, Parser, Subcommand};
use flapping_design::analysis::paper;
use flapping_design::cmd::{cycle, drive, optimize, simulate, sweep, trim};
use flapping_design::optim::Settings;
use flapping_design::paths;
use flapping_design::spring::Bounds;

/// Design tools for the flapping-wing vehicle of Madangopal, Khan and Agrawal (2005).
///
/// Every subcommand reads a parameter file (.json or .toml, the model's parameter struct;
/// missing fields and a missing file take the defaults) and writes CSV/JSON and PNG plots
/// into the output folder. Values are SI (m, kg, s, rad) unless a flag says otherwise.
#[derive(Parser, Debug)]
#[command(name = "flapping-design", version, about, long_about)]
struct Cli {
    #[command(subcommand)]
    command: Command,
}

#[derive(Args, Debug, Clone)]
struct Common {
    /// Parameter file (.json or .toml); the defaults when omitted.
    #[arg(long, short)]
    params: Option<PathBuf>,
    /// Output folder (created if missing).
    #[arg(long, short, default_value = "design-out")]
    out: PathBuf,
    /// Samples per crank revolution of the constant-speed cycle.
    #[arg(long, default_value_t = 360)]
    samples: usize,
    /// Write no PNG plots.
    #[arg(long)]
    no_plots: bool,
    /// No progress bar.
    #[arg(long, short)]
    quiet: bool,
}

#[derive(Args, Debug, Clone)]
struct Weight {
    /// Weight to balance [N]; default: the paper's 46 g times g of the parameters.
    #[arg(long, conflicts_with = "mass_kg")]
    weight_n: Option<f64>,
    /// Mass to carry [kg] (weight = mass times g of the parameters).
    #[arg(long)]
    mass_kg: Option<f64>,
}

impl Weight {
    fn newtons(&self, g: f64) -> f64 {
        self.weight_n
            .unwrap_or_else(|| self.mass_kg.unwrap_or(paper::MASS) * g)
    }
}

#[derive(Subcommand, Debug)]
enum Command {
    /// The constant-speed cycle (paper Figs. 13, 14, 17, 18): angles, lift and thrust per
    /// wing, every load-torque component with and without springs, and the summary.
    Cycle {
        #[command(flatten)]
        common: Common,
        /// Spring "ks,l0,r" [N/m, m, m] for the with-spring columns; default: the file's
        /// spring, or the paper's reported optimum 375.1,0.05,0.1 if the file has none.
        #[arg(long, value_delimiter = ',')]
        spring: Option<Vec<f64>>,
    },
    /// Cycle summaries over a parameter range (paper Figs. 15 and 16, or any parameter).
    Sweep {
        #[command(subcommand)]
        kind: SweepKind,
    },
    /// Cruise trim: solve mean lift = weight for the flight speed (or another parameter)
    /// and report the thrust and efficiency margins.
    Trim {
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
    },
    /// The spring design problem (docs/model.md §8): minimise F = max/mean load torque over
    /// (ks, l0, r) in the paper's box, with several Nelder-Mead starts and a proven bound.
    Optimize {
        #[command(flatten)]
        common: Common,
        /// Lower bounds "ks,l0,r".
        #[arg(long, value_delimiter = ',', default_values_t = [0.0, 0.01, 0.025])]
        lower: Vec<f64>,
        /// Upper bounds "ks,l0,r".
        #[arg(long, value_delimiter = ',', default_values_t = [500.0, 0.1, 0.2])]
        upper: Vec<f64>,
        /// Number of starts (the paper's (100, 0.04, 0.04) first, then Halton points).
        #[arg(long, default_value_t = 8)]
        starts: usize,
        /// Nelder-Mead iterations per run.
        #[arg(long, default_value_t = 1000)]
        max_iters: u64,
        /// Skip the branch-and-bound lower bound.
        #[arg(long)]
        no_bound: bool,
        /// Gap target of the bound (in F).
        #[arg(long, default_value_t = 1e-3)]
        bound_gap: f64,
        /// Most branch-and-bound cells.
        #[arg(long, default_value_t = 400_000)]
        bound_cells: usize,
        /// Knot counts of the ceiling for any elastic element (each >= 2; the last is reported).
        #[arg(long, value_delimiter = ',', default_values_t = [31, 61, 121])]
        ceiling_knots: Vec<usize>,
        /// Skip the elastic-element ceiling, the torsion spring and the paper readings.
        #[arg(long)]
        no_ceiling: bool,
        /// Rows of the ceiling programs per sample of the cost.
        #[arg(long, default_value_t = 10)]
        ceiling_refine: usize,
    },
    /// The torque-driven crank under a motor torque profile (constant or from a CSV).
    Simulate {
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
    },
    /// The vehicle driven by the battery, DC motor and gearbox of `dc-motor-drive`: the
    /// constant-speed steady state for the motor curve, the periodic orbit, and the
    /// monolithic coupled run from rest with its energy balance.
    Drive {
        #[command(flatten)]
        common: Common,
        /// Motor parameter file (JSON, `DriveParams` of dc-motor-drive with every field);
        /// the defaults (FAULHABER 1524 T 003 SR, 45:1, 1S 240 mAh) when omitted.
        #[arg(long)]
        motor: Option<PathBuf>,
        /// Throttle (PWM duty) [-]; default: 22 rad/s at the mean load on a fresh battery.
        #[arg(long, default_value_t = drive::DEFAULT_THROTTLE)]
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
    },
}

#[derive(Subcommand, Debug)]
enum SweepKind {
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

fn axis(path: &str, from: f64, to: f64, n: usize, deg: bool) -> sweep::Axis {
    let f = if deg { 1f64.to_radians() } else { 1.0 };
    sweep::Axis {
        path: path.to_string(),
        values: sweep::linspace(from * f, to * f, n),
        show_factor: 1.0 / f,
        show_label: if deg { "deg".into() } else { "SI".into() },
    }
}

fn print(v: &serde_json::Value) {
    println!("{}", serde_json::to_string_pretty(v).expect("JSON"));
}

fn run() -> Result<()> {
    let cli = Cli::parse();
    match cli.command {
        Command::Cycle { common, spring } => {
            if spring.as_ref().is_some_and(|s| s.len() != 3) {
                bail!("--spring needs three values ks,l0,r; got {spring:?}");
            }
            let p = paths::load(common.params.as_deref())?;
            let s = cycle::run(
                &p,
                &cycle::Options {
                    samples: common.samples,
                    spring: spring.map(|s| [s[0], s[1], s[2]]),
                    plots: !common.no_plots,
                },
                &common.out,
            )?;
            print(&s);
        }
        Command::Sweep { kind } => {
            let (common, weight, axes, fig) = match kind {
                SweepKind::Twist {
                    common,
                    weight,
                    from,
                    to,
                    n,
                } => {
                    let mut a = axis("aero.twist_rate", from, to, n, true);
                    a.show_label = "deg/m".into();
                    (common, weight, vec![a], sweep::Figure::Twist)
                }
                SweepKind::Speed {
                    common,
                    weight,
                    from,
                    to,
                    n,
                } => {
                    let mut a = axis("flight.speed", from, to, n, false);
                    a.show_label = "m/s".into();
                    (common, weight, vec![a], sweep::Figure::Speed)
                }
                SweepKind::Param {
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
                    (common, weight, axes, sweep::Figure::General)
                }
            };
            let p = paths::load(common.params.as_deref())?;
            let progress = !common.quiet && std::io::stderr().is_terminal();
            let s = sweep::run(
                &p,
                &axes,
                common.samples,
                fig,
                weight.newtons(p.flight.gravity),
                !common.no_plots,
                progress,
                &common.out,
            )?;
            print(&s);
        }
        Command::Trim {
            common,
            weight,
            param,
            from,
            to,
            scan,
            deg,
        } => {
            let p = paths::load(common.params.as_deref())?;
            let f = if deg { 1f64.to_radians() } else { 1.0 };
            let s = trim::run(
                &p,
                &trim::Options {
                    path: param.clone(),
                    from: from * f,
                    to: to * f,
                    scan,
                    weight: weight.newtons(p.flight.gravity),
                    samples: common.samples,
                    show: (
                        1.0 / f,
                        match (deg, param.as_str()) {
                            (true, _) => "deg".into(),
                            (false, "flight.speed") => "m/s".into(),
                            _ => "SI".into(),
                        },
                    ),
                    plots: !common.no_plots,
                },
                &common.out,
            )?;
            print(&s);
        }
        Command::Optimize {
            common,
            lower,
            upper,
            starts,
            max_iters,
            no_bound,
            bound_gap,
            bound_cells,
            ceiling_knots,
            ceiling_refine,
            no_ceiling,
        } => {
            if lower.len() != 3 || upper.len() != 3 {
                bail!("--lower and --upper need three values ks,l0,r each");
            }
            let p = paths::load(common.params.as_deref())?;
            let bounds = Bounds {
                lower: [lower[0], lower[1], lower[2]],
                upper: [upper[0], upper[1], upper[2]],
            };
            if (0..3).any(|i| {
                bounds.lower[i]
                    .partial_cmp(&bounds.upper[i])
                    .is_none_or(|o| o == std::cmp::Ordering::Greater)
            }) || bounds.lower[0] < 0.0
            {
                bail!("bounds need 0 <= ks_lo and lower <= upper, got {lower:?} .. {upper:?}");
            }
            let s = optimize::run(
                &p,
                &optimize::Options {
                    samples: common.samples,
                    bounds,
                    starts: starts.max(1),
                    settings: Settings {
                        max_iters,
                        ..Settings::default()
                    },
                    bound: !no_bound,
                    bound_grid: 8,
                    bound_gap,
                    bound_cells,
                    plots: !common.no_plots,
                    ceiling_knots: if no_ceiling {
                        Vec::new()
                    } else {
                        ceiling_knots
                    },
                    ceiling_refine,
                },
                &common.out,
            )?;
            print(&s);
        }
        Command::Simulate {
            common,
            torque,
            torque_csv,
            t_end,
            dt,
            angle0,
            speed0,
            rtol,
        } => {
            let p = paths::load(common.params.as_deref())?;
            let torque = match (torque, torque_csv) {
                (Some(c), _) => simulate::Torque::Constant(c),
                (None, Some(f)) => simulate::Torque::from_csv(&f)?,
                (None, None) => simulate::Torque::Constant(
                    flapping_design::analysis::summary(&p, common.samples)?.mean_load,
                ),
            };
            let s = simulate::run(
                &p,
                &simulate::Options {
                    torque,
                    t_end,
                    dt,
                    angle0,
                    speed0,
                    rtol,
                    plots: !common.no_plots,
                },
                &common.out,
            )?;
            print(&s);
        }
        Command::Drive {
            common,
            motor,
            throttle,
            soc,
            t_end,
            dt,
            rtol,
            window,
            no_periodic,
        } => {
            let p = paths::load(common.params.as_deref())?;
            let m = drive::load_motor(motor.as_deref())?;
            let s = drive::run(
                &p,
                &m,
                &drive::Options {
                    throttle,
                    soc0: soc,
                    t_end,
                    dt,
                    rtol,
                    samples: common.samples,
                    window,
                    periodic: !no_periodic,
                    plots: !common.no_plots,
                },
                &common.out,
            )?;
            print(&s);
        }
    }
    Ok(())
}

fn main() {
    if let Err(e) = run() {
        eprintln!("flapping-design: error: {e:#}");
        std::process::exit(1);
    }
}
