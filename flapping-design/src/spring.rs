//! The spring design problem of docs/model.md §8 (paper section 4, eq. 42).
//!
//! At prescribed crank speed the spring does not change the motion, so the load torque is
//! `M_k = b_k + ks * u_k(l0, r)`: the spring-free load `b_k` plus `ks` times the load of a
//! unit-stiffness spring, `u_k = sum over sides of max(l - l0, 0) * dl/dt1` (docs/model.md §5).
//! The cost is `F = max_k M_k / mean_k M_k` over the cycle samples.
//!
//! For fixed `(l0, r)`, `F(ks)` is a piecewise-linear convex function over an affine one: it is
//! quasi-convex in `ks`, and [`SpringProblem::best_stiffness`] minimises it exactly (to
//! rounding) by bisection on the level. [`SpringProblem::branch_and_bound`] covers the
//! `(l0, r)` box with cells, bounds the change of every `u_k` over a cell analytically, and
//! so proves a lower bound on `F` over the whole box.

use std::collections::BinaryHeap;
use std::f64::consts::PI;

use flapping_wing::model::{Params, Vehicle};
use serde::Serialize;

/// Box of the design variables (ks [N/m], l0 [m], r [m]).
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct Bounds {
    /// Lower bounds (ks, l0, r).
    pub lower: [f64; 3],
    /// Upper bounds (ks, l0, r).
    pub upper: [f64; 3],
}

impl Bounds {
    /// Paper Table 3 as docs/model.md §8 reads it: ks in [0, 500] N/m, l0 in [0.01, 0.1] m,
    /// r in [0.025, 0.2] m.
    pub fn paper() -> Self {
        Self {
            lower: [0.0, 0.01, 0.025],
            upper: [500.0, 0.1, 0.2],
        }
    }
}

/// Paper Table 3 starting point (ks, l0, r).
pub const PAPER_START: [f64; 3] = [100.0, 0.04, 0.04];

/// Geometry of one side at one sample: pivot C, wing angle psi and dpsi/dt1.
#[derive(Debug, Clone, Copy)]
struct Side {
    /// C . e(psi)
    ce: f64,
    /// C . e_perp(psi)
    cp: f64,
    /// |C|^2
    c2: f64,
    dpsi: f64,
}

impl Side {
    /// Spring length l and dl/dt1 for attachment r.
    fn length(&self, r: f64) -> (f64, f64) {
        let l = (self.c2 + 2.0 * r * self.ce + r * r).sqrt();
        (l, r * self.dpsi * self.cp / l)
    }

    /// Load torque of a unit-stiffness spring [N m per N/m].
    fn unit_load(&self, l0: f64, r: f64) -> f64 {
        let (l, dl) = self.length(r);
        (l - l0).max(0.0) * dl
    }

    /// Smallest and largest spring length over r in [ra, rb] (l^2 is convex in r).
    fn length_range(&self, ra: f64, rb: f64) -> (f64, f64) {
        let l2 = |r: f64| self.c2 + 2.0 * r * self.ce + r * r;
        let rstar = (-self.ce).clamp(ra, rb);
        (l2(rstar).max(0.0).sqrt(), l2(ra).max(l2(rb)).sqrt())
    }

    /// Bound on |u(l0, r) - u(l0c, rc)| over the cell [l0a, l0b] x [ra, rb] with centre
    /// (l0c, rc), from bounds on the partial derivatives over the cell.
    fn variation(&self, l0a: f64, l0b: f64, ra: f64, rb: f64) -> f64 {
        let (lmin, lmax) = self.length_range(ra, rb);
        if lmin <= 0.0 {
            return f64::INFINITY;
        }
        let pw = (self.dpsi * self.cp).abs();
        // |dl/dt1| = r |psi' C.e_perp| / l
        let dl_max = rb * pw / lmin;
        // d(dl/dt1)/dr = psi' C.e_perp (1/l - r (C.e + r)/l^3), |C.e + r| <= l
        let ddl_dr = pw * (1.0 / lmin + rb / (lmin * lmin));
        let stretch_max = (lmax - l0a).max(0.0);
        // du/dl0 = -[l > l0] dl/dt1; du/dr = [l > l0] (dl/dr) dl/dt1 + (l - l0)+ d(dl/dt1)/dr
        let du_dl0 = dl_max;
        let du_dr = dl_max + stretch_max * ddl_dr;
        0.5 * (l0b - l0a) * du_dl0 + 0.5 * (rb - ra) * du_dr
    }
}

/// The spring design problem sampled at n crank angles of the constant-speed cycle.
#[derive(Debug, Clone)]
pub struct SpringProblem {
    /// Spring-free load torque at each sample [N m].
    pub base: Vec<f64>,
    sides: Vec<[Side; 2]>,
    /// Box of the design variables.
    pub bounds: Bounds,
}

/// Result of the exact one-dimensional minimisation over ks.
#[derive(Debug, Clone, Copy, PartialEq, Serialize)]
pub struct StiffnessOptimum {
    /// Optimal stiffness [N/m].
    pub ks: f64,
    /// Cost at that stiffness.
    pub cost: f64,
}

/// Outcome of the branch and bound over (l0, r).
#[derive(Debug, Clone, Serialize)]
pub struct BoundResult {
    /// Best design found (ks, l0, r).
    pub best: [f64; 3],
    /// Its cost F.
    pub best_cost: f64,
    /// Proven lower bound on F over the whole box.
    pub lower_bound: f64,
    /// Cells evaluated.
    pub cells: usize,
    /// Whether the gap target was met (else the cell budget ran out).
    pub converged: bool,
}

impl SpringProblem {
    /// Samples the constant-speed cycle of `params` (springs removed) at n crank angles.
    pub fn new(params: &Params, samples: usize, bounds: Bounds) -> anyhow::Result<Self> {
        let mut p = params.clone();
        p.spring.stiffness = 0.0;
        let v = Vehicle::new(p).map_err(|e| anyhow::anyhow!("{e}"))?;
        let w = 2.0 * PI * v.params().drive.frequency;
        let link = v.linkage();
        let (cr, cl) = (link.right.pivot, link.left.pivot);
        let mut base = Vec::with_capacity(samples);
        let mut sides = Vec::with_capacity(samples);
        for k in 0..samples {
            let t1 = 2.0 * PI * k as f64 / samples as f64;
            base.push(v.snapshot(t1, w, 0.0).load.total);
            let (pose, _, _) = v.pose(t1);
            let side = |c: flapping_wing::model::kinematics::Angle, px: f64, py: f64| {
                let (s, co) = libm::sincos(c.value);
                Side {
                    ce: px * co + py * s,
                    cp: -px * s + py * co,
                    c2: px * px + py * py,
                    dpsi: c.d1,
                }
            };
            sides.push([
                side(pose.psi_right, cr.x, cr.y),
                side(pose.psi_left, cl.x, cl.y),
            ]);
        }
        Ok(Self {
            base,
            sides,
            bounds,
        })
    }

    /// A synthetic problem for tests: the given spring-free load and geometry of `params`.
    pub fn with_base(mut self, base: Vec<f64>) -> Self {
        assert_eq!(base.len(), self.base.len());
        self.base = base;
        self
    }

    /// The paper reading "both wings in phase": the left wing an in-phase mirror of the right
    /// (its spring the right one's), with the spring-free load `base` of that motion.
    pub fn in_phase(mut self, base: Vec<f64>) -> Self {
        assert_eq!(base.len(), self.base.len());
        for s in &mut self.sides {
            s[1] = s[0];
        }
        self.base = base;
        self
    }

    /// The paper reading "spring moment added without the velocity ratio": each spring's
    /// moment about its pivot, max(l - l0, 0) dl/dphi with phi the flap angle (tip up), is
    /// added to the crank torque in place of max(l - l0, 0) dl/dt1. Not conservative.
    pub fn without_velocity_ratio(mut self) -> Self {
        for s in &mut self.sides {
            // dphi_R = dpsi_R, dphi_L = -dpsi_L.
            s[0].dpsi = 1.0;
            s[1].dpsi = -1.0;
        }
        self
    }

    /// Best design on an n x n grid of cell centres in the (l0, r) box, exact in ks; ks is
    /// kept where the mean load stays above 1 % of the spring-free mean (F is meaningless
    /// as the mean falls to zero). Returns ((ks, l0, r), F).
    pub fn grid_search(&self, n: usize) -> ([f64; 3], f64) {
        let b = self.bounds;
        let nn = self.samples() as f64;
        let m0 = self.base.iter().sum::<f64>() / nn;
        let zero = vec![0.0; self.samples()];
        let mut best = ([0.0; 3], f64::INFINITY);
        for i in 0..n {
            for j in 0..n {
                let l0 = b.lower[1] + (b.upper[1] - b.lower[1]) * (i as f64 + 0.5) / n as f64;
                let r = b.lower[2] + (b.upper[2] - b.lower[2]) * (j as f64 + 0.5) / n as f64;
                let u = self.unit_load(l0, r);
                let m1 = u.iter().sum::<f64>() / nn;
                let mut khi = b.upper[0];
                if m1 < 0.0 {
                    khi = khi.min(0.99 * m0 / -m1);
                }
                let klo = b.lower[0].min(khi);
                let (ks, _) = min_ratio(&self.base, &u, &zero, m0, m1, 0.0, klo, khi);
                let f = self.cost([ks, l0, r]);
                if f < best.1 {
                    best = ([ks, l0, r], f);
                }
            }
        }
        best
    }

    /// Number of samples.
    pub fn samples(&self) -> usize {
        self.base.len()
    }

    /// Load torque of a unit-stiffness spring pair at each sample [N m per N/m].
    pub fn unit_load(&self, l0: f64, r: f64) -> Vec<f64> {
        self.sides
            .iter()
            .map(|s| s[0].unit_load(l0, r) + s[1].unit_load(l0, r))
            .collect()
    }

    /// Load torque with the spring (ks, l0, r) at each sample [N m].
    pub fn load(&self, x: [f64; 3]) -> Vec<f64> {
        self.unit_load(x[1], x[2])
            .iter()
            .zip(&self.base)
            .map(|(u, b)| b + x[0] * u)
            .collect()
    }

    /// The cost F = max / mean of the load torque with the spring (ks, l0, r).
    pub fn cost(&self, x: [f64; 3]) -> f64 {
        peak_to_mean(&self.load(x))
    }

    /// Minimises F over ks in the bounds for fixed (l0, r), exactly up to rounding.
    pub fn best_stiffness(&self, l0: f64, r: f64) -> StiffnessOptimum {
        let u = self.unit_load(l0, r);
        let n = self.samples() as f64;
        let m0 = self.base.iter().sum::<f64>() / n;
        let m1 = u.iter().sum::<f64>() / n;
        let zero = vec![0.0; u.len()];
        let (ks, cost) = min_ratio(
            &self.base,
            &u,
            &zero,
            m0,
            m1,
            0.0,
            self.bounds.lower[0],
            self.bounds.upper[0],
        );
        let actual = self.cost([ks, l0, r]);
        StiffnessOptimum {
            ks,
            cost: actual.min(cost.max(actual)),
        }
    }

    /// Lower bound on F over ks in the bounds and (l0, r) in the cell.
    fn cell_bound(&self, l0a: f64, l0b: f64, ra: f64, rb: f64) -> (f64, StiffnessOptimum) {
        let (l0c, rc) = (0.5 * (l0a + l0b), 0.5 * (ra + rb));
        let u = self.unit_load(l0c, rc);
        let d: Vec<f64> = self
            .sides
            .iter()
            .map(|s| s[0].variation(l0a, l0b, ra, rb) + s[1].variation(l0a, l0b, ra, rb))
            .collect();
        let n = self.samples() as f64;
        let m0 = self.base.iter().sum::<f64>() / n;
        let m1 = u.iter().sum::<f64>() / n;
        let dm = d.iter().sum::<f64>() / n;
        let centre = self.best_stiffness(l0c, rc);
        let (klo, khi) = (self.bounds.lower[0], self.bounds.upper[0]);
        // The true mean must stay positive over the cell for F to be a ratio of positives.
        let mean_floor = m0 - klo.max(khi) * (m1.abs() + dm);
        if mean_floor.is_nan() || mean_floor <= 0.0 || d.iter().any(|v| !v.is_finite()) {
            return (1.0, centre);
        }
        let (_, lb) = min_ratio(&self.base, &u, &d, m0, m1, dm, klo, khi);
        (lb.min(centre.cost), centre)
    }

    /// Branch and bound over (l0, r), with the exact ks minimisation in every cell, until
    /// the best design is within `gap` of the proven lower bound or `max_cells` cells
    /// have been evaluated. `initial` cells per side start the search.
    pub fn branch_and_bound(&self, initial: usize, gap: f64, max_cells: usize) -> BoundResult {
        let b = self.bounds;
        let mut heap = BinaryHeap::new();
        let mut best = (f64::INFINITY, [0.0; 3]);
        let mut cells = 0usize;
        let push = |heap: &mut BinaryHeap<Cell>, c: [f64; 4], best: &mut (f64, [f64; 3])| {
            let (lb, centre) = self.cell_bound(c[0], c[1], c[2], c[3]);
            if centre.cost < best.0 {
                *best = (
                    centre.cost,
                    [centre.ks, 0.5 * (c[0] + c[1]), 0.5 * (c[2] + c[3])],
                );
            }
            heap.push(Cell { lb, c });
        };
        let m = initial.max(1);
        let (h0, h1) = (
            (b.upper[1] - b.lower[1]) / m as f64,
            (b.upper[2] - b.lower[2]) / m as f64,
        );
        for i in 0..m {
            for j in 0..m {
                let c = [
                    b.lower[1] + i as f64 * h0,
                    b.lower[1] + (i + 1) as f64 * h0,
                    b.lower[2] + j as f64 * h1,
                    b.lower[2] + (j + 1) as f64 * h1,
                ];
                push(&mut heap, c, &mut best);
                cells += 1;
            }
        }
        let mut converged = false;
        let mut lower_bound = 1.0;
        while let Some(cell) = heap.pop() {
            lower_bound = cell.lb;
            if cell.lb >= best.0 - gap {
                converged = true;
                break;
            }
            if cells + 4 > max_cells {
                break;
            }
            let c = cell.c;
            let (lm, rm) = (0.5 * (c[0] + c[1]), 0.5 * (c[2] + c[3]));
            for q in [
                [c[0], lm, c[2], rm],
                [lm, c[1], c[2], rm],
                [c[0], lm, rm, c[3]],
                [lm, c[1], rm, c[3]],
            ] {
                push(&mut heap, q, &mut best);
                cells += 1;
            }
        }
        BoundResult {
            best: best.1,
            best_cost: best.0,
            lower_bound: lower_bound.min(best.0),
            cells,
            converged,
        }
    }
}

#[derive(Debug, Clone, Copy)]
struct Cell {
    lb: f64,
    c: [f64; 4],
}

impl PartialEq for Cell {
    fn eq(&self, o: &Self) -> bool {
        self.lb == o.lb
    }
}
impl Eq for Cell {}
impl PartialOrd for Cell {
    fn partial_cmp(&self, o: &Self) -> Option<std::cmp::Ordering> {
        Some(self.cmp(o))
    }
}
impl Ord for Cell {
    // Min-heap on the lower bound.
    fn cmp(&self, o: &Self) -> std::cmp::Ordering {
        o.lb.total_cmp(&self.lb)
    }
}

/// max / mean of a sequence.
pub fn peak_to_mean(m: &[f64]) -> f64 {
    let max = m.iter().copied().fold(f64::NEG_INFINITY, f64::max);
    max / (m.iter().sum::<f64>() / m.len() as f64)
}

/// Minimises phi(k) = max(1, max_i(a_i + k (c_i - d_i)) / (m0 + k (m1 + dm))) over
/// k in [klo, khi] by bisection on the level t: {phi <= t} is an interval of k, the
/// intersection of one half-line per sample. Returns (k, phi(k)). Requires the denominator
/// positive on [klo, khi].
#[allow(clippy::too_many_arguments)]
fn min_ratio(
    a: &[f64],
    c: &[f64],
    d: &[f64],
    m0: f64,
    m1: f64,
    dm: f64,
    klo: f64,
    khi: f64,
) -> (f64, f64) {
    let phi = |k: f64| {
        let num = a
            .iter()
            .zip(c.iter().zip(d))
            .map(|(a, (c, d))| a + k * (c - d))
            .fold(f64::NEG_INFINITY, f64::max);
        (num / (m0 + k * (m1 + dm))).max(1.0)
    };
    // The interval of k with phi(k) <= t, if any.
    let feasible = |t: f64| -> Option<(f64, f64)> {
        let (mut lo, mut hi) = (klo, khi);
        for ((a, c), d) in a.iter().zip(c).zip(d) {
            // a + k (c - d) <= t (m0 + k (m1 + dm))
            let alpha = a - t * m0;
            let beta = (c - d) - t * (m1 + dm);
            if beta > 0.0 {
                hi = hi.min(-alpha / beta);
            } else if beta < 0.0 {
                lo = lo.max(-alpha / beta);
            } else if alpha > 0.0 {
                return None;
            }
            if lo > hi {
                return None;
            }
        }
        Some((lo, hi))
    };
    let (mut k_best, mut t_hi) = (klo, phi(klo));
    let (kh, th) = (khi, phi(khi));
    if th < t_hi {
        (k_best, t_hi) = (kh, th);
    }
    let mut t_lo = 1.0;
    if let Some((lo, hi)) = feasible(t_lo) {
        let k = 0.5 * (lo + hi);
        return (k, phi(k));
    }
    for _ in 0..100 {
        let t = 0.5 * (t_lo + t_hi);
        if t <= t_lo || t >= t_hi {
            break;
        }
        match feasible(t) {
            Some((lo, hi)) => {
                t_hi = t;
                k_best = 0.5 * (lo + hi);
            }
            None => t_lo = t,
        }
    }
    let v = phi(k_best);
    (k_best, v.min(t_hi.max(v)))
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn min_ratio_matches_dense_scan() {
        let a = [1.0, 0.5, 2.0, -1.0];
        let c = [-0.01, 0.02, -0.03, 0.01];
        let d = [0.0; 4];
        let (k, v) = min_ratio(&a, &c, &d, 0.6, 0.0, 0.0, 0.0, 100.0);
        let scan = (0..=100_000)
            .map(|i| {
                let k = i as f64 * 1e-3;
                let num = (0..4).map(|j| a[j] + k * c[j]).fold(f64::MIN, f64::max);
                (num / 0.6).max(1.0)
            })
            .fold(f64::INFINITY, f64::min);
        assert!((v - scan).abs() < 1e-6, "{v} vs {scan} at {k}");
    }

    #[test]
    fn fast_cost_matches_model() {
        let p = Params::default();
        let prob = SpringProblem::new(&p, 72, Bounds::paper()).unwrap();
        let x = [250.0, 0.03, 0.09];
        let mut q = p.clone();
        (
            q.spring.stiffness,
            q.spring.free_length,
            q.spring.attachment,
        ) = (x[0], x[1], x[2]);
        let v = Vehicle::new(q).unwrap();
        let c = flapping_wing::model::cycle::constant_speed_cycle(&v, 72);
        let fast = prob.load(x);
        for (s, f) in c.samples.iter().zip(&fast) {
            assert!((s.load.total - f).abs() < 1e-12, "{} vs {f}", s.load.total);
        }
        assert!((c.summary.peak_to_mean - prob.cost(x)).abs() < 1e-12);
    }
}
