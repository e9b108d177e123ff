//! The integral of a periodic, piecewise smooth integrand with discrete modes (such as a
//! stall state per strip), tabulated over one period: the running integral
//! G(x) = ∫_0^x f(s) ds for any x, at the cost of one period's evaluations once.
//!
//! The period is covered in order from 0 by pieces. A piece holds the mode and integrates
//! the integrand by the five-point Gauss-Lobatto rule (exact for polynomials of degree 7),
//! with the difference from Simpson's rule on three of its nodes as the error estimate
//! (Simpson's error, O(h^5): pessimistic for the Gauss-Lobatto result the table keeps), and
//! the next piece's length from it (factor 0.9 err^(-1/5), within [0.2, 5]). Each held
//! evaluation reports a margin, positive while the held mode is consistent at x; a piece
//! whose nodes show a negative margin is cut at the first zero (Illinois, as in
//! [`crate::integrate_hybrid`]) and integrated again up to it, and the next piece starts
//! there in the mode the system reports. Inside a piece, G follows from the integral of the
//! quartic through its five nodes (error of the same order as the piece's).
//!
//! The pieces depend only on the integrand and the tolerances, never on where G was asked
//! for or in which amounts the table was extended: a table extended in one call and one
//! extended in many give the same G bit for bit.

use crate::bracket::{Bracket, Landed, LOCATE_ITERATIONS};
use crate::dopri5::{error_norm, Tol};
use crate::hybrid::Held;
use crate::Options;

/// A periodic integrand with modes: f(x) and the margin of the mode held (see
/// [`crate::Hybrid`], whose margins these are; here nothing depends on a state).
pub trait ModalIntegrand<const N: usize> {
    /// The discrete state.
    type Mode: Clone + std::fmt::Debug;
    /// The size of the margin at which a switch is resolved (as [`crate::Hybrid::MARGIN_SCALE`]).
    const MARGIN_SCALE: f64 = 0.0;
    /// The mode at x, and the integrand and the margin there (margin >= 0).
    fn mode_at(&mut self, x: f64) -> Result<(Self::Mode, Held<N>), String>;
    /// The integrand at x with `mode` held, and the margin (positive while the held mode is
    /// consistent at x, continuous in x).
    fn held(&mut self, x: f64, mode: &Self::Mode) -> Result<Held<N>, String>;
    /// As [`crate::Hybrid::locating`]: `true` before the evaluations that locate the end of
    /// the held mode, `false` after.
    fn locating(&mut self, _on: bool) {}
}

/// The Gauss-Lobatto nodes of five points on [0, 1]: 0, (1 -+ sqrt(3/7)) / 2, 1/2, 1.
const NODES: [f64; 5] = [
    0.0,
    0.172_673_164_646_011_42,
    0.5,
    0.827_326_835_353_988_6,
    1.0,
];

/// The Gauss-Lobatto weights of five points on [0, 1].
const WEIGHTS: [f64; 5] = [
    1.0 / 20.0,
    49.0 / 180.0,
    16.0 / 45.0,
    49.0 / 180.0,
    1.0 / 20.0,
];

/// Simpson's weights on the nodes 0, 1/2 and 1 (indices 0, 2 and 4 of [`NODES`]).
const SIMPSON: [f64; 5] = [1.0 / 6.0, 0.0, 4.0 / 6.0, 0.0, 1.0 / 6.0];

/// Most pieces of one table (about 7 MB for two components): a finer table is an error, not
/// a memory the host did not plan for. The vehicle at its defaults takes about 120.
pub const MAX_PIECES: usize = 1 << 16;

/// The first piece's length as a fraction of the period (the control adapts it).
const FIRST_PIECE: f64 = 1.0 / 64.0;

/// One piece of the table: [lo, hi] with G(lo) and the integral of the quartic through the
/// piece's nodes, G(lo + s (hi - lo)) = start + (hi - lo) sum_k coef[k] s^(k+1).
#[derive(Debug, Clone, Copy, PartialEq)]
struct Piece<const N: usize> {
    lo: f64,
    hi: f64,
    start: [f64; N],
    coef: [[f64; N]; 5],
}

impl<const N: usize> Piece<N> {
    /// G at the fraction `s` in [0, 1] of the piece.
    fn at(&self, s: f64) -> [f64; N] {
        let h = self.hi - self.lo;
        std::array::from_fn(|i| {
            let mut p = 0.0;
            for c in self.coef.iter().rev() {
                p = p * s + c[i];
            }
            self.start[i] + h * (p * s)
        })
    }
}

/// Where the covered part of the period ends, with the mode and the integrand there.
#[derive(Debug, Clone)]
struct Front<const N: usize, M> {
    x: f64,
    mode: M,
    f: [f64; N],
    /// The margin of `mode` at x.
    margin: f64,
    /// G(x).
    g: [f64; N],
    /// The next piece's length.
    h: f64,
}

/// What one extension of a [`PeriodicTable`] did.
#[derive(Debug, Clone, Copy, Default, PartialEq, Eq)]
pub struct TableWork {
    /// Evaluations (held and mode).
    pub evaluations: usize,
    /// Pieces added.
    pub pieces: usize,
    /// Rejected pieces.
    pub rejected: usize,
    /// Of the evaluations, those that located the end of a held mode.
    pub locating: usize,
    /// Located ends of held modes.
    pub switches: usize,
}

/// The running integral of a periodic integrand with modes over one period, built on demand
/// and in order; see the module documentation.
#[derive(Debug, Clone)]
pub struct PeriodicTable<const N: usize, M> {
    period: f64,
    rtol: f64,
    atol: f64,
    /// The smallest piece.
    h_min: f64,
    /// The integral of the interpolating quartic's basis: coef = BASIS * f.
    basis: [[f64; 5]; 5],
    pieces: Vec<Piece<N>>,
    /// `None` before the first extension.
    front: Option<Front<N, M>>,
    /// G(period), once the period is covered.
    per_period: Option<[f64; N]>,
}

impl<const N: usize, M: Clone + std::fmt::Debug> PeriodicTable<N, M> {
    /// An empty table of the period `period` (> 0, finite) with the tolerances `rtol` and
    /// `atol` of `opts` (its step limits are of time, not of the table's argument: the
    /// smallest piece is 64 ulp of the period).
    pub fn new(period: f64, opts: &Options) -> Result<Self, String> {
        if !(period.is_finite() && period > 0.0) {
            return Err(format!("period {period} is not positive and finite"));
        }
        if !(opts.rtol.is_finite() && opts.rtol > 0.0 && opts.atol.is_finite() && opts.atol >= 0.0)
        {
            return Err(format!(
                "tolerances rtol {} and atol {} are not positive and finite",
                opts.rtol, opts.atol
            ));
        }
        Ok(Self {
            period,
            rtol: opts.rtol,
            atol: opts.atol,
            h_min: 64.0 * f64::EPSILON * period,
            basis: integrated_basis(),
            pieces: Vec::with_capacity(256),
            front: None,
            per_period: None,
        })
    }

    /// The tolerances the table was built with: (rtol, atol).
    pub fn tolerances(&self) -> (f64, f64) {
        (self.rtol, self.atol)
    }

    /// The pieces so far.
    pub fn pieces(&self) -> usize {
        self.pieces.len()
    }

    /// How far the table covers the period (0 before the first extension).
    pub fn covered(&self) -> f64 {
        if self.per_period.is_some() {
            self.period
        } else {
            self.front.as_ref().map_or(0.0, |f| f.x)
        }
    }

    /// G(x) = ∫_0^x f for any finite x (periodic extension: G(x + n P) = G(x) + n G(P)),
    /// extending the table as far as needed with at most `budget` evaluations (counted in
    /// `work`). An evaluation's error, a non-finite integrand, a piece below the smallest,
    /// more than [`MAX_PIECES`] or the budget ends the call with an error; the table keeps
    /// what it covered (whole pieces) and a later call goes on from there exactly as this
    /// one would have. A budget below the worst piece (4 evaluations, with a located switch
    /// up to 49) may never get further.
    pub fn integral<S: ModalIntegrand<N, Mode = M>>(
        &mut self,
        sys: &mut S,
        x: f64,
        budget: usize,
        work: &mut TableWork,
    ) -> Result<[f64; N], String> {
        self.between(sys, 0.0, x, budget, work)
    }

    /// G(b) - G(a) = ∫_a^b f, as [`Self::integral`]: from the whole periods between them
    /// and the two parts, so that far from 0 it keeps the precision of the parts.
    pub fn between<S: ModalIntegrand<N, Mode = M>>(
        &mut self,
        sys: &mut S,
        a: f64,
        b: f64,
        budget: usize,
        work: &mut TableWork,
    ) -> Result<[f64; N], String> {
        let (na, ra) = self.split(a)?;
        let (nb, rb) = self.split(b)?;
        let periods = nb - na;
        let target = if periods != 0.0 || ra == self.period || rb == self.period {
            self.period
        } else {
            ra.max(rb)
        };
        self.extend_to(sys, target, budget, work)?;
        let (pa, pb) = (self.part(ra), self.part(rb));
        if periods == 0.0 {
            return Ok(std::array::from_fn(|i| pb[i] - pa[i]));
        }
        let full = self
            .per_period
            .ok_or_else(|| "the period is not covered".to_string())?;
        Ok(std::array::from_fn(|i| periods * full[i] + (pb[i] - pa[i])))
    }

    /// x = n P + r with r in [0, P].
    fn split(&self, x: f64) -> Result<(f64, f64), String> {
        if !x.is_finite() {
            return Err(format!("argument {x} is not finite"));
        }
        let n = (x / self.period).floor();
        // Rounding of x - n P may leave [0, P) by an ulp.
        Ok((n, (x - n * self.period).clamp(0.0, self.period)))
    }

    /// G(r) for r in [0, covered].
    fn part(&self, r: f64) -> [f64; N] {
        if r == self.period {
            if let Some(full) = self.per_period {
                return full;
            }
        }
        let k = self.pieces.partition_point(|p| p.hi < r);
        match self.pieces.get(k) {
            Some(p) => {
                let s = ((r - p.lo) / (p.hi - p.lo)).clamp(0.0, 1.0);
                p.at(s)
            }
            None => [0.0; N],
        }
    }

    /// Covers [0, target] (target <= period).
    fn extend_to<S: ModalIntegrand<N, Mode = M>>(
        &mut self,
        sys: &mut S,
        target: f64,
        budget: usize,
        work: &mut TableWork,
    ) -> Result<(), String> {
        if self.per_period.is_some() {
            return Ok(());
        }
        let mut used = 0usize;
        let mut spend = |work: &mut TableWork| {
            if used >= budget {
                return Err(format!(
                    "work budget exhausted ({budget} evaluations per step)"
                ));
            }
            used += 1;
            work.evaluations += 1;
            Ok(())
        };
        let finite = |x: f64, f: &[f64; N]| {
            if f.iter().all(|v| v.is_finite()) {
                Ok(())
            } else {
                Err(format!("non-finite integrand at {x}"))
            }
        };
        let mut front = match self.front.take() {
            Some(front) => front,
            None => {
                spend(work)?;
                let (mode, k) = sys.mode_at(0.0)?;
                finite(0.0, &k.f)?;
                Front {
                    x: 0.0,
                    mode,
                    f: k.f,
                    margin: k.margin,
                    g: [0.0; N],
                    h: FIRST_PIECE * self.period,
                }
            }
        };
        // The front is put back on every exit, so that a later call goes on from it.
        let result = (|| {
            // `Some(end)`: the piece ends at a located switch at `end`.
            let mut cut: Option<f64> = None;
            while front.x < target && self.per_period.is_none() {
                let x0 = front.x;
                let rest = self.period - x0;
                let mut h = match cut {
                    Some(end) => end - x0,
                    None => front.h.min(rest),
                };
                // No sliver left for a last piece.
                if cut.is_none() && rest - h < 0.01 * h {
                    h = rest;
                }
                if self.pieces.len() >= MAX_PIECES {
                    return Err(format!(
                        "the table needs more than {MAX_PIECES} pieces per period (at {x0} of {})",
                        self.period
                    ));
                }
                if h < self.h_min {
                    return Err(format!(
                        "piece {h:e} at {x0} fell below the smallest ({:e})",
                        self.h_min
                    ));
                }
                let end = if cut.is_none() && h == rest {
                    self.period
                } else {
                    x0 + h
                };
                let mut f = [front.f; 5];
                let mut margins = [f64::INFINITY; 5];
                for j in 1..5 {
                    spend(work)?;
                    let xj = if j == 4 { end } else { x0 + NODES[j] * h };
                    let k = sys.held(xj, &front.mode)?;
                    finite(xj, &k.f)?;
                    f[j] = k.f;
                    margins[j] = k.margin;
                }
                // The first node past the end of the held mode (at a cut, the end node
                // may be just past it: that is where the mode ends).
                let last = if cut.is_some() { 4 } else { 5 };
                if let Some(j) = (1..last).find(|&j| margins[j] < 0.0 || margins[j].is_nan()) {
                    let lo = x0 + NODES[j - 1] * h;
                    let hi = if j == 4 { end } else { x0 + NODES[j] * h };
                    let m_lo = if j == 1 { front.margin } else { margins[j - 1] };
                    let xs = self.locate(
                        sys,
                        &front.mode,
                        (lo, m_lo),
                        (hi, margins[j]),
                        h,
                        &mut spend,
                        work,
                    )?;
                    work.switches += 1;
                    cut = Some(xs);
                    continue;
                }
                let lobatto: [f64; N] =
                    std::array::from_fn(|i| h * (0..5).map(|j| WEIGHTS[j] * f[j][i]).sum::<f64>());
                let simpson: [f64; N] =
                    std::array::from_fn(|i| h * (0..5).map(|j| SIMPSON[j] * f[j][i]).sum::<f64>());
                let g_end: [f64; N] = std::array::from_fn(|i| front.g[i] + lobatto[i]);
                let diff: [f64; N] = std::array::from_fn(|i| lobatto[i] - simpson[i]);
                let tol = Tol {
                    rtol: self.rtol,
                    atol: self.atol,
                };
                let err = error_norm(&diff, &front.g, &g_end, tol);
                // Simpson's error is O(h^5); a non-finite estimate shrinks the piece.
                let factor = |err: f64| {
                    if err == 0.0 {
                        5.0
                    } else if err.is_finite() {
                        (0.9 * libm::pow(err, -0.2)).clamp(0.2, 5.0)
                    } else {
                        0.2
                    }
                };
                if err > 1.0 || err.is_nan() {
                    work.rejected += 1;
                    front.h = h * factor(err).min(0.9);
                    cut = None;
                    continue;
                }
                let coef = std::array::from_fn(|k| {
                    std::array::from_fn(|i| (0..5).map(|j| self.basis[k][j] * f[j][i]).sum::<f64>())
                });
                self.pieces.push(Piece {
                    lo: x0,
                    hi: end,
                    start: front.g,
                    coef,
                });
                work.pieces += 1;
                front.x = end;
                front.g = g_end;
                front.f = f[4];
                front.margin = margins[4];
                if cut.is_some() {
                    // The next piece starts where the mode ended, with the length it had.
                    spend(work)?;
                    let (mode, k) = sys.mode_at(end)?;
                    finite(end, &k.f)?;
                    front.mode = mode;
                    front.f = k.f;
                    front.margin = k.margin;
                    front.h = front.h.max(h);
                    cut = None;
                } else {
                    front.h = h * factor(err);
                }
                if end == self.period {
                    self.per_period = Some(g_end);
                }
            }
            Ok(())
        })();
        self.front = Some(front);
        result
    }

    /// The first zero of the held margin in (lo, hi], with the margin at `lo` >= 0 (NaN:
    /// not known) and at `hi` < 0: a point at or just past it (margin in
    /// [-rtol MARGIN_SCALE, 0), or within rtol h of the zero).
    #[allow(clippy::too_many_arguments)] // the bracket, its scale, the system and the counters
    fn locate<S: ModalIntegrand<N, Mode = M>>(
        &self,
        sys: &mut S,
        mode: &M,
        (lo, m_lo): (f64, f64),
        (hi, m_hi): (f64, f64),
        h: f64,
        spend: &mut impl FnMut(&mut TableWork) -> Result<(), String>,
        work: &mut TableWork,
    ) -> Result<f64, String> {
        let tol_x = (self.rtol * h).max(64.0 * f64::EPSILON * hi.abs());
        let mut b = Bracket::new((lo, m_lo), (hi, m_hi), self.rtol * S::MARGIN_SCALE);
        sys.locating(true);
        let mut iterations = 0;
        let result = (|| {
            while b.hi - b.lo > tol_x && iterations < LOCATE_ITERATIONS {
                iterations += 1;
                let x = b.next(None);
                spend(work)?;
                work.locating += 1;
                let m = sys.held(x, mode)?.margin;
                if b.update(x, m) == Landed::Located {
                    break;
                }
            }
            Ok(b.hi)
        })();
        sys.locating(false);
        result
    }
}

/// The integrals of the Lagrange basis on [`NODES`]: row k, column j is the coefficient of
/// s^(k+1) in ∫_0^s L_j.
fn integrated_basis() -> [[f64; 5]; 5] {
    let mut out = [[0.0; 5]; 5];
    for j in 0..5 {
        // L_j(s) = prod_{m != j} (s - c_m) / (c_j - c_m), coefficients of s^0..s^4.
        let mut p = [0.0; 5];
        p[0] = 1.0;
        for (degree, m) in (0..5).filter(|&m| m != j).enumerate() {
            let d = NODES[j] - NODES[m];
            let mut q = [0.0; 5];
            for k in 0..=degree {
                q[k + 1] += p[k] / d;
                q[k] -= p[k] * NODES[m] / d;
            }
            p = q;
        }
        for k in 0..5 {
            out[k][j] = p[k] / (k as f64 + 1.0);
        }
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::f64::consts::TAU;

    /// A smooth integrand without modes, counting its evaluations.
    struct Smooth<F: Fn(f64) -> [f64; 2]> {
        f: F,
        calls: usize,
    }

    impl<F: Fn(f64) -> [f64; 2]> ModalIntegrand<2> for Smooth<F> {
        type Mode = ();
        fn mode_at(&mut self, x: f64) -> Result<((), Held<2>), String> {
            Ok(((), self.held(x, &())?))
        }
        fn held(&mut self, x: f64, _: &()) -> Result<Held<2>, String> {
            self.calls += 1;
            Ok(Held {
                f: (self.f)(x),
                margin: 1.0,
                exact: true,
            })
        }
    }

    /// 1 while sin x < 0.3 (mode `false`), 2 + cos x while above (`true`); counts the
    /// locations and the held evaluations made while locating.
    struct Step {
        locating: usize,
        locate_calls: usize,
        on: bool,
    }

    impl Step {
        fn new() -> Self {
            Self {
                locating: 0,
                locate_calls: 0,
                on: false,
            }
        }
    }

    const LEVEL: f64 = 0.3;

    impl ModalIntegrand<1> for Step {
        type Mode = bool;
        const MARGIN_SCALE: f64 = 1.0;
        fn mode_at(&mut self, x: f64) -> Result<(bool, Held<1>), String> {
            let up = libm::sin(x) >= LEVEL;
            Ok((up, self.held(x, &up)?))
        }
        fn held(&mut self, x: f64, up: &bool) -> Result<Held<1>, String> {
            self.locate_calls += usize::from(self.on);
            let d = libm::sin(x) - LEVEL;
            Ok(Held {
                f: [if *up { 2.0 + libm::cos(x) } else { 1.0 }],
                margin: if *up { d } else { -d },
                exact: true,
            })
        }
        fn locating(&mut self, on: bool) {
            self.locating += usize::from(on);
            self.on = on;
        }
    }

    /// ∫_0^x of `Step`'s integrand.
    fn step_integral(x: f64) -> f64 {
        let (a, b) = (libm::asin(LEVEL), std::f64::consts::PI - libm::asin(LEVEL));
        let up = |lo: f64, hi: f64| 2.0 * (hi - lo) + libm::sin(hi) - libm::sin(lo);
        let one = |r: f64| {
            if r <= a {
                r
            } else if r <= b {
                a + up(a, r)
            } else {
                a + up(a, b) + (r - b)
            }
        };
        let n = (x / TAU).floor();
        n * one(TAU) + one(x - n * TAU)
    }

    fn opts(rtol: f64) -> Options {
        Options {
            rtol,
            atol: rtol * 1e-2,
            ..Options::default()
        }
    }

    #[test]
    fn the_rule_and_the_interpolant_integrate_polynomials_exactly() {
        // Over each piece the Gauss-Lobatto rule is exact to degree 7, so the period's
        // integral is exact to rounding whatever the pieces; inside a piece G is the
        // quartic interpolant's integral, exact for the cubic.
        let p = |x: f64| [1.0 + x * x * x, libm::pow(x, 7.0) - 3.0 * libm::pow(x, 4.0)];
        let g = |x: f64| {
            [
                x + libm::pow(x, 4.0) / 4.0,
                libm::pow(x, 8.0) / 8.0 - 0.6 * libm::pow(x, 5.0),
            ]
        };
        let mut sys = Smooth { f: p, calls: 0 };
        let mut t = PeriodicTable::new(1.0, &opts(1e-8)).unwrap();
        let mut work = TableWork::default();
        let full = t.integral(&mut sys, 1.0, usize::MAX, &mut work).unwrap();
        let exact = g(1.0);
        for i in 0..2 {
            assert!((full[i] - exact[i]).abs() < 1e-14, "{full:?} vs {exact:?}");
        }
        // Inside the pieces, the quartic's integral: exact for the cubic component.
        for k in 0..=40 {
            let x = f64::from(k) / 40.0;
            let v = t.integral(&mut sys, x, usize::MAX, &mut work).unwrap();
            assert!(
                (v[0] - g(x)[0]).abs() < 1e-14,
                "at {x}: {} vs {}",
                v[0],
                g(x)[0]
            );
            assert!(
                (v[1] - g(x)[1]).abs() < 1e-8,
                "at {x}: {} vs {}",
                v[1],
                g(x)[1]
            );
        }
        assert_eq!(work.evaluations, sys.calls);
        assert_eq!(work.pieces, t.pieces());
    }

    #[test]
    fn a_smooth_periodic_integral_is_within_its_tolerance_over_many_periods() {
        let f = |x: f64| {
            [
                libm::pow(1.0 + 0.5 * libm::sin(3.0 * x), 2.0),
                libm::cos(5.0 * x),
            ]
        };
        let g = |x: f64| {
            // (1 + s)^2 = 1 + 2 s + s^2 with s = 0.5 sin 3x
            let a = x - libm::cos(3.0 * x) / 3.0 + 0.25 * (x / 2.0 - libm::sin(6.0 * x) / 12.0);
            [a + 1.0 / 3.0, libm::sin(5.0 * x) / 5.0]
        };
        for rtol in [1e-6, 1e-8, 1e-10] {
            let mut sys = Smooth { f, calls: 0 };
            let mut t = PeriodicTable::new(TAU, &opts(rtol)).unwrap();
            let mut work = TableWork::default();
            for k in -30..=300 {
                let x = 0.0731 * f64::from(k);
                let v = t.integral(&mut sys, x, usize::MAX, &mut work).unwrap();
                let e = g(x);
                // Simpson's estimate is pessimistic: the error per period is a few thousandths
                // of rtol (measured at most 2.3e-3 rtol); the bound leaves a factor ~9.
                let periods = (x / TAU).abs().ceil().max(1.0);
                let bound = 0.02 * rtol * periods;
                for i in 0..2 {
                    assert!(
                        (v[i] - e[i]).abs() < bound,
                        "rtol {rtol:e}, x {x}, component {i}: {} vs {} ({:e})",
                        v[i],
                        e[i],
                        v[i] - e[i]
                    );
                }
            }
            // A tighter tolerance takes more pieces, and no evaluation after the first period.
            let calls = sys.calls;
            t.integral(&mut sys, 1e6, usize::MAX, &mut work).unwrap();
            assert_eq!(sys.calls, calls, "rtol {rtol:e}");
            eprintln!("rtol {rtol:e}: {} pieces, {calls} evaluations", t.pieces());
        }
    }

    #[test]
    fn pieces_end_at_the_switches_of_the_mode() {
        for rtol in [1e-6, 1e-8, 1e-10] {
            let mut sys = Step::new();
            let mut t = PeriodicTable::new(TAU, &opts(rtol)).unwrap();
            let mut work = TableWork::default();
            for k in -20..=200 {
                let x = 0.0917 * f64::from(k);
                let v = t.integral(&mut sys, x, usize::MAX, &mut work).unwrap()[0];
                let e = step_integral(x);
                let periods = (x / TAU).abs().ceil().max(1.0);
                assert!(
                    // Measured at most 0.37 rtol per period (the switches located to rtol).
                    (v - e).abs() < 2.0 * rtol * periods,
                    "rtol {rtol:e}, x {x}: {v} vs {e} ({:e})",
                    v - e
                );
            }
            // Two switches per period, each located once.
            assert_eq!(work.switches, 2, "rtol {rtol:e}");
            assert_eq!(sys.locating, 2, "rtol {rtol:e}");
            assert!(work.locating > 0, "rtol {rtol:e}");
            assert_eq!(work.locating, sys.locate_calls, "rtol {rtol:e}");
            let ends: Vec<f64> = t.pieces.iter().map(|p| p.hi).collect();
            for s in [libm::asin(LEVEL), std::f64::consts::PI - libm::asin(LEVEL)] {
                assert!(
                    ends.iter().any(|&e| (e - s).abs() < 2.0 * rtol),
                    "rtol {rtol:e}: no piece ends at the switch {s}: {ends:?}"
                );
            }
        }
    }

    /// The table of `make()` extended at once and in amounts of `stride` with a budget of 60
    /// evaluations per call (enough for the worst piece, not always for a call: those fail
    /// and are retried), then asked in another order: G bit for bit the same. Returns the
    /// failed calls.
    fn extended_in_parts<const N: usize, S: ModalIntegrand<N>>(
        make: impl Fn() -> S,
        stride: f64,
    ) -> usize {
        let probe: Vec<f64> = (0..500).map(|k| 0.0613 * f64::from(k) - 3.0).collect();
        let mut work = TableWork::default();
        let mut sys = make();
        let mut whole = PeriodicTable::<N, S::Mode>::new(TAU, &opts(1e-8)).unwrap();
        whole
            .integral(&mut sys, 10.0, usize::MAX, &mut work)
            .unwrap();
        let bits = |t: &mut PeriodicTable<N, S::Mode>, sys: &mut S, x: f64| {
            t.integral(sys, x, 0, &mut TableWork::default())
                .unwrap()
                .map(f64::to_bits)
        };
        let want: Vec<_> = probe
            .iter()
            .map(|&x| bits(&mut whole, &mut sys, x))
            .collect();
        let mut sys = make();
        let mut part = PeriodicTable::<N, S::Mode>::new(TAU, &opts(1e-8)).unwrap();
        let (mut x, mut failures) = (0.0, 0);
        while part.covered() < TAU {
            match part.integral(&mut sys, x, 60, &mut work) {
                Ok(_) => x += stride,
                Err(e) => {
                    assert!(e.contains("budget"), "{e}");
                    failures += 1;
                }
            }
        }
        let mut got: Vec<_> = probe
            .iter()
            .rev()
            .map(|&x| bits(&mut part, &mut sys, x))
            .collect();
        got.reverse();
        assert_eq!(got, want);
        assert_eq!(part.pieces(), whole.pieces());
        failures
    }

    #[test]
    fn the_table_does_not_depend_on_how_it_was_extended() {
        let smooth = || Smooth {
            f: |x: f64| {
                [
                    libm::pow(1.0 + 0.5 * libm::sin(3.0 * x), 2.0),
                    libm::cos(5.0 * x),
                ]
            },
            calls: 0,
        };
        assert!(extended_in_parts(smooth, 1.3) > 3);
        extended_in_parts(Step::new, 0.05);
        extended_in_parts(Step::new, 1.3);
    }

    #[test]
    fn between_is_the_difference_of_the_running_integrals() {
        let mut sys = Step::new();
        let mut t = PeriodicTable::new(TAU, &opts(1e-8)).unwrap();
        let mut work = TableWork::default();
        let mut g = |x: f64| t.integral(&mut sys, x, usize::MAX, &mut work).unwrap()[0];
        let pairs = [
            (0.3, 0.31),
            (1.0, 20.0),
            (-5.0, 3.0),
            (1e5, 1e5 + 0.2),
            (7.0, 7.0),
        ];
        let want: Vec<f64> = pairs.iter().map(|&(a, b)| g(b) - g(a)).collect();
        let mut sys = Step::new();
        for (&(a, b), w) in pairs.iter().zip(want) {
            let d = t.between(&mut sys, a, b, usize::MAX, &mut work).unwrap()[0];
            assert!(
                (d - w).abs() <= 1e-12 * (1.0 + b.abs()),
                "[{a}, {b}]: {d} vs {w}"
            );
            assert!(
                (d - (step_integral(b) - step_integral(a))).abs() < 1e-8 * (1.0 + (b - a).abs())
            );
        }
        assert_eq!(t.between(&mut sys, 7.0, 7.0, 0, &mut work).unwrap(), [0.0]);
    }

    #[test]
    fn a_component_that_stays_zero_passes_without_an_absolute_tolerance() {
        let mut sys = Smooth {
            f: |x: f64| [libm::pow(libm::sin(x), 2.0), 0.0],
            calls: 0,
        };
        let opts = Options {
            atol: 0.0,
            ..opts(1e-8)
        };
        let mut t = PeriodicTable::new(TAU, &opts).unwrap();
        let g = t
            .integral(&mut sys, TAU, 100_000, &mut TableWork::default())
            .unwrap();
        assert!((g[0] - std::f64::consts::PI).abs() < 1e-7, "{g:?}");
        assert_eq!(g[1], 0.0);
    }

    #[test]
    fn a_table_finer_than_max_pieces_is_an_error() {
        let mut sys = Smooth {
            f: |x: f64| [libm::sin(20_000.0 * x), 1.0],
            calls: 0,
        };
        let mut t = PeriodicTable::new(TAU, &opts(1e-10)).unwrap();
        let e = t
            .integral(&mut sys, 6.0, usize::MAX, &mut TableWork::default())
            .unwrap_err();
        assert!(e.contains("pieces"), "{e}");
        assert_eq!(t.pieces(), MAX_PIECES);
    }

    #[test]
    fn bad_arguments_and_integrands_are_errors() {
        assert!(PeriodicTable::<1, bool>::new(0.0, &opts(1e-8)).is_err());
        assert!(PeriodicTable::<1, bool>::new(f64::NAN, &opts(1e-8)).is_err());
        assert!(PeriodicTable::<1, bool>::new(1.0, &opts(f64::NAN)).is_err());
        let mut t = PeriodicTable::new(TAU, &opts(1e-8)).unwrap();
        let mut work = TableWork::default();
        let mut sys = Step::new();
        assert!(t
            .integral(&mut sys, f64::INFINITY, usize::MAX, &mut work)
            .is_err());
        // Blows up at 1: an error there, the table covers what came before and stays usable.
        let mut bad = Smooth {
            f: |x: f64| [1.0 / (x - 1.0), 0.0],
            calls: 0,
        };
        let mut t = PeriodicTable::new(TAU, &opts(1e-8)).unwrap();
        let e = t.integral(&mut bad, 3.0, 100_000, &mut work).unwrap_err();
        assert!(e.contains("smallest") || e.contains("non-finite"), "{e}");
        assert!(t.covered() < 1.0, "{}", t.covered());
        let v = t.integral(&mut bad, 0.5, 0, &mut work).unwrap()[0];
        assert!((v - libm::log(0.5f64)).abs() < 1e-7, "{v}");
    }
}
