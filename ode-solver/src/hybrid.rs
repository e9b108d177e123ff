//! Dormand-Prince 5(4) for a right-hand side with discrete modes (piecewise smooth, such as
//! a stall state per strip), with the mode held within a step and its switches located.
//!
//! Within a step the system's mode is held, so the right-hand side the integrator sees is
//! smooth and the error control does not pay for jumps. Each held evaluation reports a
//! margin, positive while the held mode is consistent at (t, y) and continuous along the
//! solution; a step whose end has a negative margin is cut at the margin's zero, located by
//! the Illinois method on the step's dense output, and the integration goes on from there in
//! the mode the system reports. So is a step whose end is back in the held mode after a dip
//! out of it, where a stage inside the step had a negative margin and the dense output there
//! confirms it (a strip past its stall limit and back within one step).

use std::cell::Cell;

use crate::bracket::{Bracket, Landed, LOCATE_ITERATIONS};
use crate::control::{Control, Trial};
use crate::dopri5::{self, Tol};
use crate::{validate, Options, SolverError};

/// The nodes of the Dormand-Prince stages 2 to 7 (fractions of the step).
const STAGE_NODES: [f64; 6] = [0.2, 0.3, 0.8, 8.0 / 9.0, 1.0, 1.0];

/// The first stage node with a negative margin before the end of the step, and where the
/// margin crosses zero by the secant between the stage before it and that one, as
/// fractions of the step (`m1`: the margin at the start).
fn stage_guess(m1: f64, stage_margins: &[f64; 6]) -> (Option<f64>, Option<f64>) {
    let (mut c0, mut m0) = (0.0, m1);
    for (&c, &m) in STAGE_NODES.iter().zip(stage_margins) {
        if m < 0.0 {
            let node = (c < 1.0).then_some(c);
            if m0.is_nan() || m0 < 0.0 || c <= c0 {
                return (node, Some(0.5 * (c0 + c)));
            }
            let g = c0 + (c - c0) * m0 / (m0 - m);
            return (node, g.is_finite().then_some(g));
        }
        if m.is_finite() {
            (c0, m0) = (c, m);
        }
    }
    (None, None)
}

/// Why [`integrate_hybrid`] asks for a held evaluation.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Purpose {
    /// A stage inside a step (or the first-step heuristic): only `f` and an indicative
    /// margin are used.
    Stage,
    /// The last stage, at the end of the step: the margin decides whether the held mode
    /// lasted, and an exact result carries over.
    StepEnd,
    /// Locating the end of the held mode.
    Locate,
}

/// One held evaluation of a [`Hybrid`] system.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Held<const N: usize> {
    /// dy/dt with the mode held.
    pub f: [f64; N],
    /// Positive while the held mode is consistent at (t, y), zero where it switches;
    /// continuous along a solution (units are the system's). NaN counts as negative.
    pub margin: f64,
    /// Whether `f` and the mode are exactly what [`Hybrid::mode_at`] gives at (t, y), bit
    /// for bit (then no mode evaluation is needed after a step ending here).
    pub exact: bool,
}

/// A right-hand side with modes.
pub trait Hybrid<const N: usize> {
    /// The discrete state.
    type Mode: Clone + std::fmt::Debug;
    /// The mode the system is in at (t, y), and dy/dt and the margin there (consistent:
    /// margin >= 0).
    fn mode_at(&mut self, t: f64, y: &[f64; N]) -> Result<(Self::Mode, Held<N>), String>;
    /// The size of the margin at which it is resolved like a state: the location of a
    /// switch stops at a point with a margin in [-rtol MARGIN_SCALE, 0) (0: only the time
    /// tolerance stops it).
    const MARGIN_SCALE: f64 = 0.0;
    /// Called with `true` before the evaluations that locate the end of the held mode (all
    /// on the last step's dense output, after the step's last stage), with `false` after:
    /// a system may report then the margin of what ended the mode at the last stage, as long
    /// as it stays negative past any end of the mode.
    fn locating(&mut self, _on: bool) {}
    /// dy/dt at (t, y) with `mode` held.
    ///
    /// `Purpose::Stage` evaluations (inside a step) may leave out what only decides the
    /// margin's sign far from a switch (a check the system makes at step ends and while
    /// locating anyway), as long as `f` is the held mode's.
    fn held(
        &mut self,
        t: f64,
        y: &[f64; N],
        mode: &Self::Mode,
        purpose: Purpose,
    ) -> Result<Held<N>, String>;
}

/// Result of a successful [`integrate_hybrid`].
#[derive(Debug, Clone, PartialEq)]
pub struct HybridOutcome<const N: usize, M> {
    /// State at the end time.
    pub y: [f64; N],
    /// The mode at the end and dy/dt there, as [`Hybrid::mode_at`] gives them: pass them as
    /// `start` of an integration that goes on from (t_end, y).
    pub end: (M, [f64; N]),
    /// The margin of that mode at the end.
    pub end_margin: f64,
    /// Accepted steps (a step cut at a switch counts as one).
    pub accepted: usize,
    /// Rejected steps.
    pub rejected: usize,
    /// Evaluations (held and mode).
    pub evaluations: usize,
    /// Of them, the held evaluations on a step's dense output that located the end of a held
    /// mode (or confirmed a dip out of it); the rest are the stages, the first-step heuristic
    /// and the mode queries at a step's end and after a switch.
    pub locating: usize,
    /// Located mode switches.
    pub switches: usize,
    /// The step size the controller proposes next.
    pub h_next: f64,
}

/// Integrates the hybrid system from (t0, y0) to exactly t_end with Dormand-Prince 5(4) and
/// the step control of [`crate::integrate`], holding the mode within each step and cutting a
/// step at the first zero of the end margin (located on the dense output to within
/// `max(rtol h, 64 ulp(t))`, or to a margin in `[-rtol S::MARGIN_SCALE, 0)`). `start` is the
/// mode, dy/dt and the margin at (t0, y0) if known (from a previous call's
/// [`HybridOutcome::end`] and [`HybridOutcome::end_margin`]; NaN if not known), else
/// [`Hybrid::mode_at`] is asked.
/// `max_evaluations` bounds the evaluations of the call.
///
/// # Errors
///
/// As [`crate::integrate`]; an evaluation error or the evaluation budget ends the call with
/// [`SolverError::Rhs`] after the halvings of [`crate::RHS_RETRIES`] (the budget at once).
#[allow(clippy::too_many_arguments)] // the arguments of `integrate_from`, the system and a budget
pub fn integrate_hybrid<const N: usize, S: Hybrid<N>>(
    sys: &mut S,
    t0: f64,
    y0: [f64; N],
    start: Option<(S::Mode, [f64; N], f64)>,
    t_end: f64,
    h_start: f64,
    opts: &Options,
    max_evaluations: usize,
) -> Result<HybridOutcome<N, S::Mode>, SolverError> {
    validate(t0, &y0, t_end, opts)?;
    let Options {
        rtol,
        atol,
        h_min,
        h_max,
        ..
    } = *opts;
    let tol = Tol { rtol, atol };
    let evaluations = Cell::new(0usize);
    let mut locating = 0usize;
    let over_budget = || evaluations.get() >= max_evaluations;
    let budget_error = |t: f64, y: &[f64; N]| SolverError::Rhs {
        t,
        message: format!("work budget exhausted ({max_evaluations} evaluations per step)"),
        y: y.to_vec(),
    };
    let rhs_error = |t: f64, y: &[f64; N], message: String| SolverError::Rhs {
        t,
        message,
        y: y.to_vec(),
    };
    let mode_at = |sys: &mut S, t: f64, y: &[f64; N]| {
        if over_budget() {
            return Err(budget_error(t, y));
        }
        evaluations.set(evaluations.get() + 1);
        let (m, k) = sys.mode_at(t, y).map_err(|e| rhs_error(t, y, e))?;
        if k.f.iter().all(|v| v.is_finite()) {
            Ok((m, k.f, k.margin))
        } else {
            Err(SolverError::NonFinite { t, y: y.to_vec() })
        }
    };
    // The mode, dy/dt and the margin (NaN: not known) at the start of the next step.
    let (mut mode, mut k1, mut m1) = match start {
        Some(start) => start,
        None => mode_at(sys, t0, &y0)?,
    };
    let given_h = h_start.is_finite() && h_start > 0.0;
    if t_end == t0 {
        return Ok(HybridOutcome {
            y: y0,
            end: (mode, k1),
            end_margin: m1,
            accepted: 0,
            rejected: 0,
            evaluations: evaluations.get(),
            locating: 0,
            switches: 0,
            h_next: if given_h {
                h_start.max(h_min).min(h_max)
            } else {
                0.0
            },
        });
    }
    // The margin and exactness of the last held evaluation.
    let last = Cell::new((f64::INFINITY, true));
    let held = |sys: &mut S, t: f64, y: &[f64; N], mode: &S::Mode, purpose: Purpose| {
        if over_budget() {
            return Err("work budget exhausted".to_string());
        }
        evaluations.set(evaluations.get() + 1);
        let h = sys.held(t, y, mode, purpose)?;
        last.set((h.margin, h.exact));
        Ok::<_, String>(h.f)
    };

    let span = t_end - t0;
    let h_cap = h_max.min(span);
    let mut h = if given_h {
        h_start
    } else {
        let mut ev = 0;
        let m = &mode;
        dopri5::initial_step(
            &mut |t, y: &[f64; N]| held(sys, t, y, m, Purpose::Stage),
            t0,
            &y0,
            &k1,
            tol,
            h_cap,
            &mut ev,
        )
    };
    h = h.min(h_cap).max(h_min);

    let (mut t, mut y) = (t0, y0);
    let mut switches = 0usize;
    let mut control = Control::new(h, opts);
    loop {
        let Trial {
            h: h_step, t_new, ..
        } = control.next(t, t_end).map_err(|s| s.at(t, &y))?;
        let m = &mode;
        let mut ev = 0;
        // The margins of the stages, in the order of evaluation (stages 2 to 7).
        let mut stage_margins = [f64::NAN; 6];
        let mut stage = 0;
        let trial = dopri5::step(
            &mut |tt, yy: &[f64; N]| {
                // Stage 7 (the sixth evaluation) is at the end of the step.
                let purpose = if stage == 5 {
                    Purpose::StepEnd
                } else {
                    Purpose::Stage
                };
                let f = held(sys, tt, yy, m, purpose);
                if let Some(s) = stage_margins.get_mut(stage) {
                    *s = last.get().0;
                }
                stage += 1;
                f
            },
            t,
            &y,
            &k1,
            h_step,
            t_new,
            &mut ev,
        );
        let trial = match trial {
            Ok(trial) => trial,
            Err(failure) => {
                if over_budget() {
                    return Err(budget_error(t, &y));
                }
                control.failed(failure, h_step).map_err(|s| s.at(t, &y))?;
                continue;
            }
        };
        let (margin_end, exact_end) = last.get();
        let err = dopri5::error_norm(&trial.err, &y, &trial.y_new, tol);
        // The step the controller had proposed for this trial (the scale of the locating).
        let h_proposed = control.h;
        if !control.judge(err, h_step).map_err(|s| s.at(t, &y))? {
            continue;
        }
        // The first stage inside the step with a negative margin, and the secant guess of
        // where the margin crosses zero before it.
        let (neg, guess) = stage_guess(m1, &stage_margins);
        // Where into the step the held mode is known to have ended [s], the margin and the
        // state there (with the system locating from then on): at the step's end, or inside a
        // step whose end is back in the held mode, where a stage's margin said the mode dipped
        // out of it and the dense output confirms it (a strip past its limit and back within
        // one step).
        let ended = if margin_end < 0.0 {
            sys.locating(true);
            Some((h_step, margin_end, trial.y_new))
        } else if let Some(c) = neg {
            sys.locating(true);
            let yc = trial.dense.at(c);
            locating += 1;
            held(sys, t + c * h_step, &yc, &mode, Purpose::Locate)
                .map_err(|e| rhs_error(t, &y, e))?;
            let m = last.get().0;
            if m >= 0.0 {
                sys.locating(false);
                None
            } else {
                Some((c * h_step, m, yc))
            }
        } else {
            None
        };
        if let Some((hi_end, m_end, y_end)) = ended {
            // The held mode ends inside the step: the first zero of the margin on the dense
            // output, bracketed by (lo, m_lo >= 0) and (hi, m_hi < 0).
            let tol_t =
                (rtol * h_step.max(h_proposed)).max(64.0 * f64::EPSILON * t.abs().max(t_new.abs()));
            let mut b = Bracket::new((0.0, m1), (hi_end, m_end), rtol * S::MARGIN_SCALE);
            // The first points: the first stage with a margin < 0 (so that the bracket holds
            // the first end of the held mode, not a later one), then the secant between it and
            // the stage before (stage states are close to the solution).
            let mut firsts = [neg, guess].map(|c| c.map(|c| c * h_step)).into_iter();
            let mut y_hi = y_end;
            // Illinois converges superlinearly on a smooth margin; the cap covers a margin
            // that rounding makes noisy at its zero.
            let mut iterations = 0;
            while b.hi - b.lo > tol_t && iterations < LOCATE_ITERATIONS {
                iterations += 1;
                let tau = b.next(firsts.next().flatten());
                let yt = trial.dense.at(tau / h_step);
                locating += 1;
                held(sys, t + tau, &yt, &mode, Purpose::Locate).map_err(|e| rhs_error(t, &y, e))?;
                match b.update(tau, last.get().0) {
                    Landed::Located => {
                        y_hi = yt;
                        break;
                    }
                    Landed::Past => y_hi = yt,
                    Landed::Before => {}
                }
            }
            let hi = b.hi;
            sys.locating(false);
            switches += 1;
            let t_hi = if hi == h_step { t_new } else { t + hi };
            if t_hi <= t {
                return Err(SolverError::StepSizeTooSmall {
                    t,
                    h: hi,
                    y: y.to_vec(),
                });
            }
            // The next step starts at the switch with the step just taken, not grown.
            control.h = h_step.min(h_max);
            t = t_hi;
            y = y_hi;
            (mode, k1, m1) = mode_at(sys, t, &y)?;
        } else {
            t = t_new;
            y = trial.y_new;
            if exact_end {
                (k1, m1) = (trial.k7, margin_end);
            } else {
                (mode, k1, m1) = mode_at(sys, t, &y)?;
            }
        }
        if t == t_end {
            return Ok(HybridOutcome {
                y,
                end: (mode, k1),
                end_margin: m1,
                accepted: control.accepted,
                rejected: control.rejected,
                evaluations: evaluations.get(),
                locating,
                switches,
                h_next: control.h,
            });
        }
    }
}

#[cfg(test)]
mod tests {
    use super::*;

    /// dy/dt = 1 while y < 1 (mode `Up`), then -2 for ever (`Down`).
    struct Ramp {
        mode_calls: usize,
    }

    #[derive(Debug, Clone, Copy, PartialEq)]
    enum Dir {
        Up,
        Down,
    }

    impl Hybrid<1> for Ramp {
        type Mode = Dir;
        fn mode_at(&mut self, t: f64, y: &[f64; 1]) -> Result<(Dir, Held<1>), String> {
            self.mode_calls += 1;
            let mode = if y[0] < 1.0 { Dir::Up } else { Dir::Down };
            Ok((mode, self.held(t, y, &mode, Purpose::StepEnd)?))
        }
        fn held(
            &mut self,
            _t: f64,
            y: &[f64; 1],
            mode: &Dir,
            _p: Purpose,
        ) -> Result<Held<1>, String> {
            Ok(match mode {
                Dir::Up => Held {
                    f: [1.0],
                    margin: 1.0 - y[0],
                    exact: y[0] < 1.0,
                },
                Dir::Down => Held {
                    f: [-2.0],
                    margin: f64::INFINITY,
                    exact: true,
                },
            })
        }
    }

    #[test]
    fn a_switch_is_located_and_the_integration_goes_on_in_the_new_mode() {
        let opts = Options::default();
        let mut sys = Ramp { mode_calls: 0 };
        let out = integrate_hybrid(&mut sys, 0.0, [0.0], None, 2.0, 0.3, &opts, 1000).unwrap();
        // y = t to t = 1, then 1 - 2 (t - 1): y(2) = -1; the switch time is located to
        // rtol * h (0.3e-8 here), which moves y(2) by 3 times that at most.
        assert!((out.y[0] + 1.0).abs() < 1e-8, "{:?}", out);
        assert_eq!(out.switches, 1);
        assert_eq!(out.end.0, Dir::Down);
        // Once at the start, once at the switch.
        assert_eq!(sys.mode_calls, 2);
    }

    #[test]
    fn without_switches_it_is_the_plain_integrator() {
        struct Osc;
        impl Hybrid<2> for Osc {
            type Mode = ();
            fn mode_at(&mut self, t: f64, y: &[f64; 2]) -> Result<((), Held<2>), String> {
                Ok(((), self.held(t, y, &(), Purpose::StepEnd)?))
            }
            fn held(
                &mut self,
                _t: f64,
                y: &[f64; 2],
                _m: &(),
                _p: Purpose,
            ) -> Result<Held<2>, String> {
                Ok(Held {
                    f: [y[1], -y[0]],
                    margin: 1.0,
                    exact: true,
                })
            }
        }
        let opts = Options::default();
        let f = |_t: f64, y: &[f64; 2]| Ok::<_, String>([y[1], -y[0]]);
        let plain = crate::integrate(f, 0.0, [1.0, 0.0], 5.0, 0.0, &opts).unwrap();
        let hybrid =
            integrate_hybrid(&mut Osc, 0.0, [1.0, 0.0], None, 5.0, 0.0, &opts, 10_000).unwrap();
        assert_eq!(plain.y, hybrid.y);
        assert_eq!(plain.accepted, hybrid.accepted);
        assert_eq!(plain.rejected, hybrid.rejected);
        // The plain integrator evaluates the start and the initial-step probe too.
        assert_eq!(plain.evaluations, hybrid.evaluations);
        assert!((hybrid.y[0] - libm::cos(5.0_f64)).abs() < 1e-7);
    }

    #[test]
    fn the_dense_output_is_fourth_order() {
        // y' = y: the interpolant at mid-step has an error O(h^5).
        let err = |h: f64| {
            let k1 = [1.0];
            let mut ev = 0;
            let tr = dopri5::step(
                &mut |_t, y: &[f64; 1]| Ok::<_, String>([y[0]]),
                0.0,
                &[1.0],
                &k1,
                h,
                h,
                &mut ev,
            )
            .unwrap();
            (tr.dense.at(0.5)[0] - libm::exp(0.5 * h)).abs()
        };
        let (e1, e2) = (err(0.2), err(0.1));
        let order = libm::log2(e1 / e2);
        assert!(order > 4.7 && order < 5.5, "order {order} ({e1:e}, {e2:e})");
        assert!(e2 < 1e-8);
    }

    #[test]
    fn the_budget_ends_the_call_with_an_error() {
        let mut sys = Ramp { mode_calls: 0 };
        let e = integrate_hybrid(
            &mut sys,
            0.0,
            [0.0],
            None,
            2.0,
            1e-3,
            &Options::default(),
            50,
        )
        .unwrap_err();
        assert!(matches!(e, SolverError::Rhs { .. }), "{e}");
        assert!(e.to_string().contains("budget"), "{e}");
    }

    /// y' = 1 from 0, in the held mode `true` with the margin `margin(y)`, until a switch
    /// (then `false` for ever, with an infinite margin); records when it switched and how
    /// many held evaluations were asked for to locate.
    struct Margin1 {
        margin: fn(f64) -> f64,
        switched_at: Option<f64>,
        locate_calls: usize,
    }

    impl Hybrid<1> for Margin1 {
        type Mode = bool;
        fn mode_at(&mut self, t: f64, y: &[f64; 1]) -> Result<(bool, Held<1>), String> {
            if t > 0.0 && self.switched_at.is_none() {
                self.switched_at = Some(t);
            }
            let mode = t == 0.0;
            Ok((mode, self.held(t, y, &mode, Purpose::StepEnd)?))
        }
        fn held(
            &mut self,
            _t: f64,
            y: &[f64; 1],
            mode: &bool,
            p: Purpose,
        ) -> Result<Held<1>, String> {
            self.locate_calls += usize::from(p == Purpose::Locate);
            let margin = if *mode {
                (self.margin)(y[0])
            } else {
                f64::INFINITY
            };
            Ok(Held {
                f: [1.0],
                margin,
                exact: true,
            })
        }
    }

    /// One unit step of [`Margin1`] from 0 to 1: where it switched, and the outcome (whose
    /// count of locating evaluations is checked against the system's).
    fn one_unit_step(margin: fn(f64) -> f64) -> (f64, HybridOutcome<1, bool>) {
        let mut sys = Margin1 {
            margin,
            switched_at: None,
            locate_calls: 0,
        };
        let out = integrate_hybrid(
            &mut sys,
            0.0,
            [0.0],
            None,
            1.0,
            1.0,
            &Options::default(),
            1000,
        )
        .unwrap();
        assert!(sys.locate_calls > 0);
        assert_eq!(out.locating, sys.locate_calls);
        assert!(out.locating < out.evaluations);
        (sys.switched_at.expect("the held mode ended"), out)
    }

    /// A margin negative only on (0.15, 0.35): the held mode ends inside a unit step whose
    /// end is back in it (stages 2 and 3, at 0.2 and 0.3, are in the dip), and the switch is
    /// located at 0.15 rather than missed.
    #[test]
    fn a_dip_out_of_the_held_mode_within_one_step_is_located() {
        let (t, out) = one_unit_step(|x| (x - 0.15) * (x - 0.35));
        assert!((t - 0.15).abs() < 1e-7, "switched at {t}");
        assert_eq!(out.switches, 1);
        assert!((out.y[0] - 1.0).abs() < 1e-12);
    }

    /// A margin that is negative on (0.25, 0.5) and after 0.95 (and positive at the stage
    /// nodes 0.2, 0.8 and 8/9 of a unit step): the end of the held mode is the first zero,
    /// 0.25, not a later one.
    #[test]
    fn the_first_end_of_a_held_mode_is_located() {
        let (t, out) = one_unit_step(|x| -(x - 0.25) * (x - 0.5) * (x - 0.95));
        assert!((t - 0.25).abs() < 1e-7, "switched at {t}");
        assert_eq!(out.switches, 1);
        assert!((out.y[0] - 1.0).abs() < 1e-12);
    }
}
