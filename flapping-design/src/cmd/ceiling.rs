//! Part of `optimize`: the ceiling for any elastic element (linear programs over g(phi)), the
//! best torsion spring, and the two readings of the paper under which figures near its
//! 56.3 % appear. JSON under `ceiling`, `torsion` and `paper_readings`; plot `elastic_g.png`.

use std::f64::consts::PI;
use std::path::Path;
use std::time::Instant;

use anyhow::Result;
use flapping_wing::model::cycle::constant_speed_cycle;
use flapping_wing::model::dynamics::{LinkInertia, Reflected};
use flapping_wing::model::kinematics::Pose;
use flapping_wing::model::{Params, Vehicle};
use serde_json::{json, Value};

use crate::analysis::paper;
use crate::elastic::{
    best_torsion, ceiling, check, spring_free, tension_moment, Ceiling, ElasticProblem, Sharing,
    TorsionOptimum,
};
use crate::plot::{self, Panel, Series, PALETTE};
use crate::spring::{peak_to_mean, Bounds, SpringProblem};

/// Options of the elastic-element analyses.
#[derive(Debug, Clone)]
pub struct Options {
    /// Samples per revolution of the cost F (as `optimize`).
    pub samples: usize,
    /// Rows of the linear programs per sample: the programs bound the peak on
    /// `samples * refine` crank angles, so that g cannot exploit the gaps between samples.
    pub refine: usize,
    /// Knot counts (the last is reported as the ceiling).
    pub knots: Vec<usize>,
    /// Upper bound of the torsion stiffness [N m/rad].
    pub kt_max: f64,
    /// Cells per side of the (l0, r) grid for the paper readings.
    pub grid: usize,
    /// Write the plot.
    pub plots: bool,
}

fn reduction(f0: f64, f: f64) -> f64 {
    100.0 * (f0 - f) / f0
}

/// ((F0 - 1) - (F - 1)) / (F0 - 1): the reduction of the excess of the peak over the mean [%].
fn excess_reduction(f0: f64, f: f64) -> f64 {
    100.0 * (f0 - f) / (f0 - 1.0)
}

fn max_abs(c: &Ceiling) -> f64 {
    c.table
        .values
        .iter()
        .flatten()
        .fold(0.0, |a: f64, x| a.max(x.abs()))
}

/// Spring-free constant-speed load with the left wing an in-phase mirror of the right: the
/// crank plus twice the right side (links, gravity, aerodynamics), by the model's own
/// reflected-inertia and strip code on a pose whose left loop is the right one.
pub fn in_phase_base(params: &Params, samples: usize) -> Result<Vec<f64>> {
    let v = spring_free(params)?;
    let w = 2.0 * PI * v.params().drive.frequency;
    Ok((0..samples)
        .map(|k| {
            let t1 = 2.0 * PI * k as f64 / samples as f64;
            let (r, pose) = in_phase_reflected(&v, t1);
            let right = v.wings(t1, w, 0.0)[0];
            r.c * w * w + r.g - 2.0 * right.flap_moment * pose.flap_right.d1
        })
        .collect())
}

/// Reflected inertia and gravity of the in-phase mechanism (crank plus twice the right side)
/// at t1, with its pose.
pub fn in_phase_reflected(v: &Vehicle, t1: f64) -> (Reflected, Pose) {
    let inertia = LinkInertia::new(v.params());
    let mut link = *v.linkage();
    link.left = link.right;
    let (mut pose, _, _) = v.pose(t1);
    pose.left = pose.right;
    pose.psi_left = pose.psi_right;
    pose.psi_dir_left = pose.psi_dir_right;
    pose.flap_left = pose.flap_right;
    (inertia.reflected(&link, &pose), pose)
}

fn torsion_json(
    params: &Params,
    t: &TorsionOptimum,
    samples: usize,
    f0: f64,
) -> Result<(Value, f64)> {
    let mut p = params.clone();
    p.spring.stiffness = 0.0;
    p.torsion.stiffness = t.kt;
    p.torsion.neutral_right = t.phi0[0];
    p.torsion.neutral_left = t.phi0[1];
    let v = Vehicle::new(p).map_err(|e| anyhow::anyhow!("{e}"))?;
    let f = constant_speed_cycle(&v, samples).summary.peak_to_mean;
    Ok((
        json!({
            "kt_N_m_per_rad": t.kt,
            "phi0_right_rad": t.phi0[0], "phi0_left_rad": t.phi0[1],
            "phi0_right_deg": t.phi0[0].to_degrees(), "phi0_left_deg": t.phi0[1].to_degrees(),
            "F_program": t.cost,
            "F_full_model": f,
            "reduction_percent_F": reduction(f0, f),
        }),
        f,
    ))
}

/// Runs the analyses. `tension` is the best tension spring (ks, l0, r) of `optimize` with
/// its F, for comparison and for the plot.
pub fn run(
    params: &Params,
    opts: &Options,
    bounds: Bounds,
    tension: ([f64; 3], f64),
    out: &Path,
) -> Result<Value> {
    let t0 = Instant::now();
    let rows = opts.samples * opts.refine.max(1);
    let lp = ElasticProblem::new(params, rows)?;
    let f0 = ElasticProblem::new(params, opts.samples)?.base_cost();
    let mut convergence = Vec::new();
    let mut last = None;
    for &n in &opts.knots {
        let t = Instant::now();
        let same = ceiling(&lp, n, Sharing::Same)?;
        let indep = ceiling(&lp, n, Sharing::Independent)?;
        let lp_time = t.elapsed().as_secs_f64();
        let (cs, ci) = (
            check(params, &same.table, opts.samples)?,
            check(params, &indep.table, opts.samples)?,
        );
        let dense = 4 * rows;
        let (ds, di) = (
            check(params, &same.table, dense)?,
            check(params, &indep.table, dense)?,
        );
        convergence.push(json!({
            "knots": n,
            "same_element_F": cs.cost,
            "same_element_F_program": same.cost,
            "same_element_F_dense": ds.cost,
            "same_element_max_abs_g_Nm": max_abs(&same),
            "independent_F": ci.cost,
            "independent_F_program": indep.cost,
            "independent_F_dense": di.cost,
            "independent_max_abs_g_Nm": max_abs(&indep),
            "mean_change_Nm": [cs.mean_change, ci.mean_change],
            "dense_samples": dense,
            "lp_time_s": lp_time,
        }));
        last = Some((same, indep, cs.cost, ci.cost));
    }
    let (same, indep, fs, fi) = last.ok_or_else(|| anyhow::anyhow!("no knot count given"))?;

    let ts = best_torsion(&lp, opts.kt_max, Sharing::Same)?;
    let ti = best_torsion(&lp, opts.kt_max, Sharing::Independent)?;
    let (ts_json, fts) = torsion_json(params, &ts, opts.samples, f0)?;
    let (ti_json, fti) = torsion_json(params, &ti, opts.samples, f0)?;

    // The paper's readings.
    let base_ip = in_phase_base(params, opts.samples)?;
    let f0_ip = peak_to_mean(&base_ip);
    let ip = SpringProblem::new(params, opts.samples, bounds)?.in_phase(base_ip.clone());
    let mean_ip = ip.base.iter().sum::<f64>() / ip.base.len() as f64;
    let (x_ip, f_ip) = ip.grid_search(opts.grid);
    let nr = SpringProblem::new(params, opts.samples, bounds)?.without_velocity_ratio();
    let (x_nr, f_nr) = nr.grid_search(opts.grid);
    let both = SpringProblem::new(params, opts.samples, bounds)?
        .without_velocity_ratio()
        .in_phase(base_ip);
    let (x_both, f_both) = both.grid_search(opts.grid);
    let mean = |m: &[f64]| m.iter().sum::<f64>() / m.len() as f64;
    let paper_points = |prob: &SpringProblem| -> Vec<Value> {
        paper::L0_READINGS
            .iter()
            .flat_map(|&l0| paper::R_READINGS.iter().map(move |&r| [paper::KS, l0, r]))
            .map(|x| json!({ "ks_l0_r": x, "F": prob.cost(x), "reduction_percent_F": reduction(peak_to_mean(&prob.base), prob.cost(x)) }))
            .collect()
    };
    let wall = t0.elapsed().as_secs_f64();

    if opts.plots {
        plot_g(
            params,
            &same,
            &indep,
            tension.0,
            &ts,
            &ti,
            &out.join("elastic_g.png"),
        )?;
    }
    let conservative = "An elastic element's energy depends on the flap angle only; phi returns to its start each revolution, so the cycle integral of g(phi) dphi is zero for every g and the mean load is unchanged. The rectangle rule on the samples is not exactly zero for a piecewise-linear g, so the programs impose the sampled mean as an equality; mean_change_Nm is what remains on the samples of the cost.";
    Ok(json!({
        "ceiling": {
            "same_element_F": fs,
            "same_element_reduction": reduction(f0, fs),
            "independent_F": fi,
            "independent_reduction": reduction(f0, fi),
            "knots": opts.knots,
            "F_before": f0,
            "reductions_are": "percent of F_before, (F0 - F)/F0",
            "lp_rows": rows,
            "convergence": convergence,
            "tension_spring_F": tension.1,
            "torsion_same_phi0_F": fts,
            "torsion_own_phi0_F": fti,
            "same_element_g": { "flap_rad": same.table.knots, "g_Nm": same.table.values[0] },
            "independent_g": { "flap_rad": indep.table.knots, "g_right_Nm": indep.table.values[0], "g_left_Nm": indep.table.values[1] },
            "conservative": conservative,
            "method": "minimise the peak of M0 + g_R(phi_R) dphi_R/dt1 + g_L(phi_L) dphi_L/dt1 over lp_rows crank angles (g piecewise linear on uniform knots over the flap range; same element: g_L = g_R), then among the optima the g of least sum |g| at the knots; F is checked through the model (spring-free load torque plus the central difference of the table's energy along the model's kinematics) on the cost's samples and on dense_samples",
            "solver": "good_lp + microlp (pure-Rust simplex)",
            "wall_time_s": wall,
        },
        "torsion": {
            "same_phi0": ts_json,
            "own_phi0": ti_json,
            "kt_max_N_m_per_rad": opts.kt_max,
            "method": "linear program in (kt, kt phi0_R, kt phi0_L) over lp_rows crank angles: the global optimum of the family; F_full_model from the vehicle with params.torsion set",
        },
        "paper_readings": {
            "needed_peak_fraction": 1.0 - paper::REDUCTION_PERCENT / 100.0,
            "needed_F": f0 * (1.0 - paper::REDUCTION_PERCENT / 100.0),
            "in_phase": {
                "F_before": f0_ip,
                "best_spring_ks_l0_r": x_ip,
                "best_F": f_ip,
                "reduction_percent_F": reduction(f0_ip, f_ip),
                "reduction_percent_excess_over_mean": excess_reduction(f0_ip, f_ip),
                "paper_optimum": paper_points(&ip),
                "mean_load_Nm": mean_ip,
                "reading": "the left wing an in-phase mirror of the right (load = crank + twice the right side), the paper's tension spring on both; best over a grid of (l0, r) cell centres in the box, exact in ks",
            },
            "without_velocity_ratio": {
                "F_before": f0,
                "best_spring_ks_l0_r": x_nr,
                "best_F": f_nr,
                "reduction_percent_F": reduction(f0, f_nr),
                "reduction_percent_excess_over_mean": excess_reduction(f0, f_nr),
                "mean_load_before_Nm": mean(&nr.base),
                "mean_load_after_Nm": mean(&nr.load(x_nr)),
                "paper_optimum": paper_points(&nr),
                "reading": "each spring's moment about its pivot, ks max(l - l0, 0) dl/dphi (flap angle tip up), added to the load torque without dphi/dt1; not conservative, the mean load changes; ks kept where the mean stays above 1 % of the spring-free mean",
            },
            "in_phase_without_velocity_ratio": {
                "F_before": f0_ip,
                "best_spring_ks_l0_r": x_both,
                "best_F": f_both,
                "reduction_percent_F": reduction(f0_ip, f_both),
                "reduction_percent_excess_over_mean": excess_reduction(f0_ip, f_both),
                "mean_load_after_Nm": mean(&both.load(x_both)),
                "paper_optimum": paper_points(&both),
                "reading": "both readings at once",
            },
        },
    }))
}

#[allow(clippy::too_many_arguments)]
fn plot_g(
    params: &Params,
    same: &Ceiling,
    indep: &Ceiling,
    tension: [f64; 3],
    ts: &TorsionOptimum,
    ti: &TorsionOptimum,
    path: &Path,
) -> Result<()> {
    let knots = &same.table.knots;
    let (lo, hi) = (knots[0], knots[knots.len() - 1]);
    let fine: Vec<f64> = (0..=200)
        .map(|i| lo + (hi - lo) * i as f64 / 200.0)
        .collect();
    let curve = |f: &dyn Fn(f64) -> f64| -> Vec<(f64, f64)> {
        fine.iter().map(|&x| (x.to_degrees(), f(x))).collect()
    };
    let torsion = |t: &TorsionOptimum, s: usize| {
        let (k, p0) = (t.kt, t.phi0[s]);
        move |x: f64| k * (x - p0)
    };
    let p1 = Panel {
        title: format!(
            "One element on both wings: the ceiling (F = {:.4}) and the springs",
            same.cost
        ),
        x_label: "flap angle φ [deg]".into(),
        y_label: "elastic moment g = dU/dφ [N m]".into(),
        series: vec![
            Series::line(
                format!("ceiling g, {} knots", same.knots),
                curve(&|x| same.table.moment(0, x)),
                PALETTE[0],
            ),
            Series::line(
                format!(
                    "best tension spring ks = {:.1} N/m, l0 = {:.3} m, r = {:.4} m",
                    tension[0], tension[1], tension[2]
                ),
                curve(&|x| tension_moment(params, tension, x)),
                PALETTE[1],
            ),
            Series::line(
                format!(
                    "best torsion spring kt = {:.4} N m/rad, φ0 = {:.1} deg",
                    ts.kt,
                    ts.phi0[0].to_degrees()
                ),
                curve(&torsion(ts, 0)),
                PALETTE[2],
            )
            .dashed(),
        ],
        ..Default::default()
    };
    let p2 = Panel {
        title: format!(
            "Independent elements on the two wings: the ceiling (F = {:.4})",
            indep.cost
        ),
        x_label: "flap angle φ [deg]".into(),
        y_label: "elastic moment g [N m]".into(),
        series: vec![
            Series::line(
                "ceiling g_R",
                curve(&|x| indep.table.moment(0, x)),
                PALETTE[0],
            ),
            Series::line(
                "ceiling g_L",
                curve(&|x| indep.table.moment(1, x)),
                PALETTE[1],
            ),
            Series::line(
                "best torsion spring, right",
                curve(&torsion(ti, 0)),
                PALETTE[2],
            )
            .dashed(),
            Series::line(
                "best torsion spring, left",
                curve(&torsion(ti, 1)),
                PALETTE[3],
            )
            .dashed(),
        ],
        ..Default::default()
    };
    plot::save(path, &[p1, p2], 1000, 420)
}
