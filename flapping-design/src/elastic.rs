//! The ceiling for any elastic element on the wings, and the best torsion spring, as linear
//! programs over the constant-speed cycle samples.
//!
//! An elastic element on a wing stores an energy U(phi) that depends on the flap angle only.
//! At prescribed crank speed it does not change the motion and adds g(phi) dphi/dt1 to the
//! load torque, with g = dU/dphi. Over a revolution phi returns to its start, so the cycle
//! integral of g(phi) dphi vanishes for every g and the mean load is unchanged; the sampled
//! mean (the rectangle rule on the 360 samples) of a piecewise-linear g is not exactly zero,
//! so the programs impose it as an equality, and F = max/mean then falls only with the peak.
//! With g piecewise linear on knots (hat functions), "minimise the peak of
//! M0(t1_k) + g_R(phi_R,k) phi_R',k + g_L(phi_L,k) phi_L',k over the samples k" is a linear
//! program in the knot values and the peak. A torsion spring, g = kt (phi - phi0), is linear in
//! (kt, kt phi0), so its global optimum is a linear program too.
//!
//! Solver: good_lp over microlp, a pure-Rust simplex (no C library to build or ship).

use std::f64::consts::PI;

use anyhow::{anyhow, Result};
use flapping_wing::model::{Params, Vehicle};
use good_lp::{
    constraint, microlp, variable, variables, Expression, Solution, SolverModel, Variable,
};
use serde::Serialize;

/// The spring-free constant-speed cycle: load torque and both wings' flap angles and gains.
#[derive(Debug, Clone)]
pub struct ElasticProblem {
    /// Spring-free load torque M0 at each sample [N m].
    pub base: Vec<f64>,
    /// Flap angles (phi_R, phi_L) at each sample [rad].
    pub flap: Vec<[f64; 2]>,
    /// Gains (dphi_R/dt1, dphi_L/dt1) at each sample [-].
    pub gain: Vec<[f64; 2]>,
    /// Range of the flap angle over the cycle (both wings) [rad].
    pub range: (f64, f64),
}

/// The spring-free vehicle of `params` (tension and torsion springs removed).
pub fn spring_free(params: &Params) -> Result<Vehicle> {
    let mut p = params.clone();
    p.spring.stiffness = 0.0;
    p.torsion.stiffness = 0.0;
    Vehicle::new(p).map_err(|e| anyhow!("{e}"))
}

/// Flap angles and gains (right, left) of `v` at crank angle t1.
pub fn flap_at(v: &Vehicle, t1: f64) -> ([f64; 2], [f64; 2]) {
    let (pose, _, _) = v.pose(t1);
    (
        [pose.flap_right.value, pose.flap_left.value],
        [pose.flap_right.d1, pose.flap_left.d1],
    )
}

impl ElasticProblem {
    /// Samples the spring-free constant-speed cycle of `params` at n crank angles; the flap
    /// range is taken from 20 n samples so that the knots cover the motion between samples.
    pub fn new(params: &Params, samples: usize) -> Result<Self> {
        let v = spring_free(params)?;
        let w = 2.0 * PI * v.params().drive.frequency;
        let mut prob = Self {
            base: Vec::with_capacity(samples),
            flap: Vec::with_capacity(samples),
            gain: Vec::with_capacity(samples),
            range: (f64::INFINITY, f64::NEG_INFINITY),
        };
        for k in 0..samples {
            let t1 = 2.0 * PI * k as f64 / samples as f64;
            prob.base.push(v.snapshot(t1, w, 0.0).load.total);
            let (phi, d1) = flap_at(&v, t1);
            prob.flap.push(phi);
            prob.gain.push(d1);
        }
        let fine = 20 * samples.max(1);
        for k in 0..fine {
            let (phi, _) = flap_at(&v, 2.0 * PI * k as f64 / fine as f64);
            for x in phi {
                prob.range = (prob.range.0.min(x), prob.range.1.max(x));
            }
        }
        Ok(prob)
    }

    /// Mean of the spring-free load [N m].
    pub fn mean(&self) -> f64 {
        self.base.iter().sum::<f64>() / self.base.len() as f64
    }

    /// Spring-free F = max/mean.
    pub fn base_cost(&self) -> f64 {
        crate::spring::peak_to_mean(&self.base)
    }
}

/// Whether both wings carry the same element g (the paper's single spring design, mirrored)
/// or each its own.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Serialize)]
#[serde(rename_all = "snake_case")]
pub enum Sharing {
    /// One g on both wings: g_L = g_R.
    Same,
    /// Independent g_R and g_L.
    Independent,
}

/// A piecewise-linear elastic moment g(phi) = dU/dphi [N m] per wing on uniform knots: the
/// load torque it adds is g(phi) dphi/dt1. Extrapolated linearly outside the knots.
#[derive(Debug, Clone, PartialEq, Serialize)]
pub struct ElasticTable {
    /// Knot flap angles [rad], uniform.
    pub knots: Vec<f64>,
    /// g at the knots, right and left wing [N m].
    pub values: [Vec<f64>; 2],
}

impl ElasticTable {
    fn step(&self) -> f64 {
        (self.knots[self.knots.len() - 1] - self.knots[0]) / (self.knots.len() - 1) as f64
    }

    /// Interval j and position w in it (outside the knots: the end interval, w < 0 or > 1).
    fn locate(&self, phi: f64) -> (usize, f64) {
        let h = self.step();
        let s = (phi - self.knots[0]) / h;
        let j = (s.floor().max(0.0) as usize).min(self.knots.len() - 2);
        (j, s - j as f64)
    }

    /// g of wing `side` (0 right, 1 left) at flap angle phi [N m].
    pub fn moment(&self, side: usize, phi: f64) -> f64 {
        let (j, w) = self.locate(phi);
        let g = &self.values[side];
        (1.0 - w) * g[j] + w * g[j + 1]
    }

    /// U of wing `side` at phi: the integral of g from the first knot [J].
    pub fn energy(&self, side: usize, phi: f64) -> f64 {
        let (j, w) = self.locate(phi);
        let g = &self.values[side];
        let h = self.step();
        let full: f64 = (0..j).map(|i| 0.5 * h * (g[i] + g[i + 1])).sum();
        full + h * (g[j] * w + 0.5 * (g[j + 1] - g[j]) * w * w)
    }
}

/// The load-torque row of one sample: (knot index, coefficient) pairs per wing.
fn row(knots: &ElasticTable, phi: [f64; 2], gain: [f64; 2]) -> [[(usize, f64); 2]; 2] {
    [0, 1].map(|s| {
        let (j, w) = knots.locate(phi[s]);
        [(j, (1.0 - w) * gain[s]), (j + 1, w * gain[s])]
    })
}

/// The optimum of one ceiling program.
#[derive(Debug, Clone, Serialize)]
pub struct Ceiling {
    /// Sharing of the element.
    pub sharing: Sharing,
    /// Number of knots.
    pub knots: usize,
    /// The optimal g (among the optima, the one of least sum of |g| at the knots).
    pub table: ElasticTable,
    /// Peak load torque of the program [N m].
    pub peak: f64,
    /// F = peak / spring-free mean.
    pub cost: f64,
}

/// Lowest peak of M0 + elastic load over the samples, for g piecewise linear on `knots`
/// uniform knots spanning the flap range, with the sampled mean unchanged. A second program
/// picks, among the optima (peak within 1e-9 relative), the g of least sum of |g| at the
/// knots, so that g is defined where dphi/dt1 leaves it free (the stroke ends).
pub fn ceiling(prob: &ElasticProblem, knots: usize, sharing: Sharing) -> Result<Ceiling> {
    if knots < 2 {
        return Err(anyhow!("at least 2 knots, got {knots}"));
    }
    let (lo, hi) = prob.range;
    let grid: Vec<f64> = (0..knots)
        .map(|i| lo + (hi - lo) * i as f64 / (knots - 1) as f64)
        .collect();
    let frame = ElasticTable {
        knots: grid.clone(),
        values: [vec![0.0; knots], vec![0.0; knots]],
    };
    let rows: Vec<_> = prob
        .flap
        .iter()
        .zip(&prob.gain)
        .map(|(phi, gain)| row(&frame, *phi, *gain))
        .collect();
    let solve = |peak_cap: Option<f64>| -> Result<(f64, [Vec<f64>; 2])> {
        let mut vars = variables!();
        let t = vars.add(variable());
        let g_r: Vec<Variable> = (0..knots).map(|_| vars.add(variable())).collect();
        let g_l: Vec<Variable> = match sharing {
            Sharing::Same => g_r.clone(),
            Sharing::Independent => (0..knots).map(|_| vars.add(variable())).collect(),
        };
        let abs: Vec<Variable> = match peak_cap {
            Some(_) => (0..g_r.len() + if sharing == Sharing::Same { 0 } else { knots })
                .map(|_| vars.add(variable().min(0.0)))
                .collect(),
            None => Vec::new(),
        };
        let objective: Expression = match peak_cap {
            None => t.into(),
            Some(_) => abs.iter().map(|&a| Expression::from(a)).sum(),
        };
        let g = [&g_r, &g_l];
        let mut model = vars.minimise(objective).using(microlp);
        let mut total = Expression::from(0.0);
        for (k, r) in rows.iter().enumerate() {
            let mut e = Expression::from(prob.base[k]);
            for (s, side) in r.iter().enumerate() {
                for &(j, c) in side {
                    e.add_mul(c, g[s][j]);
                    total.add_mul(c, g[s][j]);
                }
            }
            model = model.with(constraint!(e <= t));
        }
        model = model.with(constraint!(total == 0.0));
        if let Some(cap) = peak_cap {
            model = model.with(constraint!(t <= cap));
            let all: Vec<Variable> = match sharing {
                Sharing::Same => g_r.clone(),
                Sharing::Independent => g_r.iter().chain(&g_l).copied().collect(),
            };
            for (a, v) in abs.iter().zip(all) {
                model = model.with(constraint!(*a >= v));
                model = model.with(constraint!(*a >= -v));
            }
        }
        let sol = model
            .solve()
            .map_err(|e| anyhow!("ceiling LP ({knots} knots, {sharing:?}): {e}"))?;
        let values = [
            g_r.iter().map(|&v| sol.value(v)).collect(),
            g_l.iter().map(|&v| sol.value(v)).collect(),
        ];
        Ok((sol.value(t), values))
    };
    let (peak, _) = solve(None)?;
    let (_, values) = solve(Some(peak + 1e-9 * peak.abs()))?;
    let table = ElasticTable {
        knots: grid,
        values,
    };
    Ok(Ceiling {
        sharing,
        knots,
        peak,
        cost: peak / prob.mean(),
        table,
    })
}

/// Check of an elastic table through the model: the spring-free load torque of the vehicle
/// at n samples plus the elastic load as the central difference (step 1e-6 rad) of the
/// table's energy U_R(phi_R(t1)) + U_L(phi_L(t1)) along the model's kinematics, which uses
/// neither the LP's rows nor dphi/dt1.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct Check {
    /// Samples.
    pub samples: usize,
    /// F = max/mean of the load with the element.
    pub cost: f64,
    /// Mean load with the element minus without [N m].
    pub mean_change: f64,
}

/// Evaluates `table` on the constant-speed cycle of `params` at n samples.
pub fn check(params: &Params, table: &ElasticTable, samples: usize) -> Result<Check> {
    let v = spring_free(params)?;
    let w = 2.0 * PI * v.params().drive.frequency;
    let energy = |t1: f64| {
        let (phi, _) = flap_at(&v, t1);
        table.energy(0, phi[0]) + table.energy(1, phi[1])
    };
    let h = 1e-6;
    let (mut with, mut without) = (Vec::new(), Vec::new());
    for k in 0..samples {
        let t1 = 2.0 * PI * k as f64 / samples as f64;
        let m0 = v.snapshot(t1, w, 0.0).load.total;
        without.push(m0);
        with.push(m0 + (energy(t1 + h) - energy(t1 - h)) / (2.0 * h));
    }
    let mean = |m: &[f64]| m.iter().sum::<f64>() / m.len() as f64;
    Ok(Check {
        samples,
        cost: crate::spring::peak_to_mean(&with),
        mean_change: mean(&with) - mean(&without),
    })
}

/// The optimal torsion spring: stiffness and neutral angles.
#[derive(Debug, Clone, Copy, Serialize)]
pub struct TorsionOptimum {
    /// Sharing of the neutral angle: `same` is one phi0 on both wings.
    pub sharing: Sharing,
    /// Stiffness kt [N m/rad].
    pub kt: f64,
    /// Neutral angles (right, left) [rad].
    pub phi0: [f64; 2],
    /// Peak load torque of the program [N m].
    pub peak: f64,
    /// F of the program (peak over its sampled mean).
    pub cost: f64,
}

/// The torsion spring (kt in [0, kt_max], phi0 free, one per wing or shared) of least peak
/// load over the samples: load_k = M0_k + kt a_k - c_R phi_R',k - c_L phi_L',k with
/// a_k = phi_R phi_R' + phi_L phi_L' and c = kt phi0, a linear program in (kt, c_R, c_L).
pub fn best_torsion(
    prob: &ElasticProblem,
    kt_max: f64,
    sharing: Sharing,
) -> Result<TorsionOptimum> {
    let mut vars = variables!();
    let t = vars.add(variable());
    let kt = vars.add(variable().min(0.0).max(kt_max));
    let c_r = vars.add(variable());
    let c_l = match sharing {
        Sharing::Same => c_r,
        Sharing::Independent => vars.add(variable()),
    };
    let mut model = vars.minimise(t).using(microlp);
    let mut sums = [0.0; 3];
    for k in 0..prob.base.len() {
        let (phi, d) = (prob.flap[k], prob.gain[k]);
        let a = phi[0] * d[0] + phi[1] * d[1];
        sums[0] += a;
        sums[1] += d[0];
        sums[2] += d[1];
        let mut e = Expression::from(prob.base[k]);
        e.add_mul(a, kt);
        e.add_mul(-d[0], c_r);
        e.add_mul(-d[1], c_l);
        model = model.with(constraint!(e <= t));
    }
    let sol = model
        .solve()
        .map_err(|e| anyhow!("torsion LP ({sharing:?}): {e}"))?;
    let (k, cr, cl) = (sol.value(kt), sol.value(c_r), sol.value(c_l));
    let n = prob.base.len() as f64;
    let mean = prob.mean() + (k * sums[0] - cr * sums[1] - cl * sums[2]) / n;
    let phi0 = if k > 0.0 {
        [cr / k, cl / k]
    } else {
        [0.0, 0.0]
    };
    Ok(TorsionOptimum {
        sharing,
        kt: k,
        phi0,
        peak: sol.value(t),
        cost: sol.value(t) / mean,
    })
}

/// g(phi) = ks max(l - l0, 0) dl/dphi of the right wing's tension spring (ks, l0, r): the
/// tension spring as an elastic element of the flap angle (the left wing's is the same
/// function of phi_L by the mirror symmetry of the pivots).
pub fn tension_moment(params: &Params, x: [f64; 3], phi: f64) -> f64 {
    let g = &params.geometry;
    let (cx, cy) = (g.pivot_x, g.pivot_y);
    let (s, c) = libm::sincos(phi);
    let (ce, cp) = (cx * c + cy * s, -cx * s + cy * c);
    let l = (cx * cx + cy * cy + 2.0 * x[2] * ce + x[2] * x[2]).sqrt();
    x[0] * (l - x[1]).max(0.0) * x[2] * cp / l
}
