//! The Dormand-Prince 5(4) tableau, one trial step, the error norm and the automatic initial
//! step (Hairer, Norsett & Wanner, *Solving Ordinary Differential Equations I*, 2nd ed.,
//! Sec. II.4 and II.5, and their `DOPRI5` code).
//!
//! Nothing here decides whether a step is accepted; that is the driver in the parent module.

/// Node of stage 2 (fraction of the step).
const C2: f64 = 1.0 / 5.0;
/// Node of stage 3.
const C3: f64 = 3.0 / 10.0;
/// Node of stage 4.
const C4: f64 = 4.0 / 5.0;
/// Node of stage 5.
const C5: f64 = 8.0 / 9.0;
// Stages 6 and 7 sit at the end of the step (c6 = c7 = 1).

const A21: f64 = 1.0 / 5.0;

const A31: f64 = 3.0 / 40.0;
const A32: f64 = 9.0 / 40.0;

const A41: f64 = 44.0 / 45.0;
const A42: f64 = -56.0 / 15.0;
const A43: f64 = 32.0 / 9.0;

const A51: f64 = 19372.0 / 6561.0;
const A52: f64 = -25360.0 / 2187.0;
const A53: f64 = 64448.0 / 6561.0;
const A54: f64 = -212.0 / 729.0;

const A61: f64 = 9017.0 / 3168.0;
const A62: f64 = -355.0 / 33.0;
const A63: f64 = 46732.0 / 5247.0;
const A64: f64 = 49.0 / 176.0;
const A65: f64 = -5103.0 / 18656.0;

// Fifth-order weights; they are also row 7 of the tableau (FSAL), and b2 = b7 = 0.
const B1: f64 = 35.0 / 384.0;
const B3: f64 = 500.0 / 1113.0;
const B4: f64 = 125.0 / 192.0;
const B5: f64 = -2187.0 / 6784.0;
const B6: f64 = 11.0 / 84.0;

// Error weights e = b - b_hat, with b_hat the embedded fourth-order weights
// (5179/57600, 0, 7571/16695, 393/640, -92097/339200, 187/2100, 1/40); e2 = 0.
const E1: f64 = 71.0 / 57600.0;
const E3: f64 = -71.0 / 16695.0;
const E4: f64 = 71.0 / 1920.0;
const E5: f64 = -17253.0 / 339200.0;
const E6: f64 = 22.0 / 525.0;
const E7: f64 = -1.0 / 40.0;

// Dense output of order 4 (Hairer's `CONTD5`, the coefficients of Shampine's interpolant).
const D1: f64 = -12715105075.0 / 11282082432.0;
const D3: f64 = 87487479700.0 / 32700410799.0;
const D4: f64 = -10690763975.0 / 1880347072.0;
const D5: f64 = 701980252875.0 / 199316789632.0;
const D6: f64 = -1453857185.0 / 822651844.0;
const D7: f64 = 69997945.0 / 29380423.0;

/// Why a trial step produced nothing usable.
#[derive(Debug, Clone, PartialEq)]
pub(crate) enum StepFailure {
    /// A stage derivative or the new state was NaN or infinite.
    NonFinite,
    /// The right-hand side returned an error (its `Display` text).
    Rhs(String),
}

/// A completed (not yet accepted) trial step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Trial<const N: usize> {
    /// Fifth-order solution at the end of the step.
    pub y_new: [f64; N],
    /// Derivative at (t_new, y_new): the first stage of the next step (FSAL).
    pub k7: [f64; N],
    /// Local error estimate y5 - y4 (absolute, same units as y).
    pub err: [f64; N],
    /// The step's dense output, see [`Dense::at`].
    pub dense: Dense<N>,
}

/// The continuous extension of one accepted step from (t, y) to (t + h, y_new): Hairer's
/// `CONTD5` coefficients, fourth order in the fraction of the step.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Dense<const N: usize> {
    r: [[f64; N]; 5],
}

impl<const N: usize> Dense<N> {
    /// The solution at the fraction `theta` in [0, 1] of the step (y at 0, y_new at 1).
    pub(crate) fn at(&self, theta: f64) -> [f64; N] {
        let t1 = 1.0 - theta;
        let r = &self.r;
        std::array::from_fn(|i| {
            r[0][i] + theta * (r[1][i] + t1 * (r[2][i] + theta * (r[3][i] + t1 * r[4][i])))
        })
    }
}

/// `y + h * sum(coef * k)` component-wise.
fn combine<const N: usize>(y: &[f64; N], h: f64, terms: &[(f64, &[f64; N])]) -> [f64; N] {
    std::array::from_fn(|i| {
        let s: f64 = terms.iter().map(|(c, k)| c * k[i]).sum();
        y[i] + h * s
    })
}

fn all_finite(v: &[f64]) -> bool {
    v.iter().all(|x| x.is_finite())
}

/// Evaluates `f`, counts the call, and converts its error to text.
pub(crate) fn eval<const N: usize, E: std::fmt::Display>(
    f: &mut impl FnMut(f64, &[f64; N]) -> Result<[f64; N], E>,
    t: f64,
    y: &[f64; N],
    evaluations: &mut usize,
) -> Result<[f64; N], StepFailure> {
    *evaluations += 1;
    let k = f(t, y).map_err(|e| StepFailure::Rhs(e.to_string()))?;
    if all_finite(&k) {
        Ok(k)
    } else {
        Err(StepFailure::NonFinite)
    }
}

/// One Dormand-Prince trial step of size `h` from `(t, y)` with `k1 = f(t, y)` known.
///
/// `t_new` is the time the step ends at; it is passed rather than computed so that the last
/// step of an integration ends bit-exactly on the requested end time. No stage is evaluated
/// after `t_new` (stage times are clamped to it), so `f` never sees a time outside the step.
/// Six evaluations of `f` (stages 2..7; stage 7 is reused as stage 1 of the next step).
pub(crate) fn step<const N: usize, E: std::fmt::Display>(
    f: &mut impl FnMut(f64, &[f64; N]) -> Result<[f64; N], E>,
    t: f64,
    y: &[f64; N],
    k1: &[f64; N],
    h: f64,
    t_new: f64,
    evaluations: &mut usize,
) -> Result<Trial<N>, StepFailure> {
    let at = |c: f64| (t + c * h).min(t_new);
    let check = |s: [f64; N]| {
        if all_finite(&s) {
            Ok(s)
        } else {
            Err(StepFailure::NonFinite)
        }
    };

    let y2 = check(combine(y, h, &[(A21, k1)]))?;
    let k2 = eval(f, at(C2), &y2, evaluations)?;
    let y3 = check(combine(y, h, &[(A31, k1), (A32, &k2)]))?;
    let k3 = eval(f, at(C3), &y3, evaluations)?;
    let y4 = check(combine(y, h, &[(A41, k1), (A42, &k2), (A43, &k3)]))?;
    let k4 = eval(f, at(C4), &y4, evaluations)?;
    let y5 = check(combine(
        y,
        h,
        &[(A51, k1), (A52, &k2), (A53, &k3), (A54, &k4)],
    ))?;
    let k5 = eval(f, at(C5), &y5, evaluations)?;
    let y6 = check(combine(
        y,
        h,
        &[(A61, k1), (A62, &k2), (A63, &k3), (A64, &k4), (A65, &k5)],
    ))?;
    let k6 = eval(f, t_new, &y6, evaluations)?;
    let y_new = check(combine(
        y,
        h,
        &[(B1, k1), (B3, &k3), (B4, &k4), (B5, &k5), (B6, &k6)],
    ))?;
    let k7 = eval(f, t_new, &y_new, evaluations)?;
    let zero = [0.0; N];
    let err = combine(
        &zero,
        h,
        &[
            (E1, k1),
            (E3, &k3),
            (E4, &k4),
            (E5, &k5),
            (E6, &k6),
            (E7, &k7),
        ],
    );
    let r1: [f64; N] = std::array::from_fn(|i| y_new[i] - y[i]);
    let r2: [f64; N] = std::array::from_fn(|i| h * k1[i] - r1[i]);
    let r3: [f64; N] = std::array::from_fn(|i| r1[i] - h * k7[i] - r2[i]);
    let r4 = combine(
        &zero,
        h,
        &[
            (D1, k1),
            (D3, &k3),
            (D4, &k4),
            (D5, &k5),
            (D6, &k6),
            (D7, &k7),
        ],
    );
    let dense = Dense {
        r: [*y, r1, r2, r3, r4],
    };
    Ok(Trial {
        y_new,
        k7,
        err,
        dense,
    })
}

/// `x / scale`, with `0 / 0 = 0` and `x / 0 = inf` (a pure relative tolerance at a zero state).
fn ratio(x: f64, scale: f64) -> f64 {
    if scale > 0.0 {
        x / scale
    } else if x == 0.0 {
        0.0
    } else {
        f64::INFINITY
    }
}

/// Relative and absolute tolerance of the local error.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Tol {
    pub rtol: f64,
    pub atol: f64,
}

/// RMS over components of `err_i / (atol + rtol * max(|y_i|, |y_new_i|))`. A step is
/// acceptable when this is at most 1.
pub(crate) fn error_norm<const N: usize>(
    err: &[f64; N],
    y: &[f64; N],
    y_new: &[f64; N],
    Tol { rtol, atol }: Tol,
) -> f64 {
    if N == 0 {
        return 0.0;
    }
    let sum: f64 = err
        .iter()
        .zip(y.iter().zip(y_new.iter()))
        .map(|(e, (a, b))| {
            let q = ratio(*e, atol + rtol * a.abs().max(b.abs()));
            q * q
        })
        .sum();
    (sum / N as f64).sqrt()
}

/// RMS norm of `v / scale` with the initial-step scale `atol + rtol * |y0|` (unit-free; a
/// zero scale falls back to `max(rtol, atol)` so the heuristic stays finite).
fn scaled_rms<const N: usize>(v: &[f64; N], y0: &[f64; N], Tol { rtol, atol }: Tol) -> f64 {
    if N == 0 {
        return 0.0;
    }
    let sum: f64 = v
        .iter()
        .zip(y0.iter())
        .map(|(x, y)| {
            let s = atol + rtol * y.abs();
            let s = if s > 0.0 { s } else { rtol.max(atol) };
            let q = x / s;
            q * q
        })
        .sum();
    (sum / N as f64).sqrt()
}

/// Hairer's automatic initial step (`HINIT` of `DOPRI5`, order 5), with the RMS norm.
///
/// `h_cap` is the largest acceptable answer (the smaller of `h_max` and the interval). Uses one
/// evaluation of `f` at `t0 + h` with `h <= h_cap`; if that evaluation fails or is non-finite,
/// the first (derivative-only) guess is returned and the step control sorts it out.
/// The result is finite and positive (it may still be below `h_min`; the caller clamps).
pub(crate) fn initial_step<const N: usize, E: std::fmt::Display>(
    f: &mut impl FnMut(f64, &[f64; N]) -> Result<[f64; N], E>,
    t0: f64,
    y0: &[f64; N],
    f0: &[f64; N],
    tol: Tol,
    h_cap: f64,
    evaluations: &mut usize,
) -> f64 {
    const ORDER: f64 = 5.0;
    let dnf = scaled_rms(f0, y0, tol);
    let dny = scaled_rms(y0, y0, tol);
    let mut h = if dnf <= 1e-5 || dny <= 1e-5 {
        1e-6
    } else {
        0.01 * dny / dnf
    };
    if !(h.is_finite() && h > 0.0) {
        h = 1e-6;
    }
    h = h.min(h_cap);
    let y1 = combine(y0, h, &[(1.0, f0)]);
    if !all_finite(&y1) {
        return h;
    }
    let f1 = match eval(f, t0 + h, &y1, evaluations) {
        Ok(k) => k,
        Err(_) => return h,
    };
    let diff: [f64; N] = std::array::from_fn(|i| f1[i] - f0[i]);
    let der2 = scaled_rms(&diff, y0, tol) / h;
    let der12 = der2.max(dnf);
    let h1 = if der12 <= 1e-15 {
        (h * 1e-3).max(1e-6)
    } else {
        libm::pow(0.01 / der12, 1.0 / ORDER)
    };
    let h_new = (100.0 * h).min(h1).min(h_cap);
    if h_new.is_finite() && h_new > 0.0 {
        h_new
    } else {
        h
    }
}
