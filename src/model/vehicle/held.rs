//! The stall state held: the rates with every strip's flow state fixed, which are smooth in
//! the state, with the margin that says how far the held state is from switching, and the
//! stall state the reference solve picks. An integrator that holds the stall state within a
//! step and locates its switches (`ode_solver::integrate_hybrid`) needs these three.

use std::fmt;

use super::scratch::{with_scratch, Scratch, Solved};
use super::solve::{solve_residual, Acceleration};
use super::{check_finite, Frozen, Rates, Vehicle};
use crate::model::aero::{StripBlocks, LANES};
use crate::model::error::ModelError;
use crate::model::ranges::MAX_STRIPS;

/// How far past its limit [rad] (or past 0 or 1, for a sliding weight) a held stall state
/// goes before it ends: the switch is located where the reference solve sees the strip on
/// the other side beyond rounding (at leading-edge angle rates of 10-100 rad/s, 1e-12 s
/// after the limit).
const MARGIN_SLACK: f64 = 1e-10;

/// The margin of a held state the reference solve does not reach, where it ran
/// (`reference`): negative where the held state ends (a strip past its limit), -inf where it
/// is still a solution but the reference picks another root of the torque balance (a
/// discrete switch, located by bisection). Without the reference, the held margin.
fn root_change(held_margin: f64, reference: bool) -> f64 {
    if reference && held_margin >= 0.0 {
        f64::NEG_INFINITY
    } else {
        held_margin
    }
}

/// What a margin is of: a strip of the strip blocks (its block, right wing's then left
/// wing's, and lane), or the weight of a sliding motion.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Limit {
    /// A strip's leading-edge angle against its stall limits.
    Strip {
        /// Block of strips.
        block: u16,
        /// Lane in the block.
        lane: u8,
    },
    /// A sliding motion's weight of the side above the jump against 0 ...
    WeightLow,
    /// ... and against 1.
    WeightHigh,
}

/// The margin of the stall bits `bits` at `a` on `strips` without the lanes of `skip`, and
/// the strip it is of. Focused on a strip, the margin is that strip's while no strip is
/// past its limit (then the least, as without focus).
fn strips_margin(
    strips: &StripBlocks,
    a: f64,
    bits: &[u8],
    skip: Option<&[u8]>,
    focus: Option<Limit>,
) -> (f64, Option<Limit>) {
    let (m, (block, lane)) = strips.margin_held(a, bits, skip);
    let binding = m.is_finite().then_some(Limit::Strip {
        block: block as u16,
        lane,
    });
    focused(strips, a, bits, m, binding, focus)
}

/// The margin `m` of the stall bits `bits` at `a`, or the `focus` strip's while `m >= 0`.
fn focused(
    strips: &StripBlocks,
    a: f64,
    bits: &[u8],
    m: f64,
    binding: Option<Limit>,
    focus: Option<Limit>,
) -> (f64, Option<Limit>) {
    match focus {
        Some(Limit::Strip { block, lane }) if m >= 0.0 => (
            strips.lane_margin(a, bits, usize::from(block), lane),
            binding,
        ),
        _ => (m, binding),
    }
}

/// The margin of a sliding motion with the weight `w` of the side above the jump at `a`:
/// the least of w, 1 - w and the other strips' margins, and what it is of. Focused on a
/// strip, that strip's margin while w is in [0, 1] and no strip is past its limit; focused
/// on the weight, the weight's while no strip is past its limit.
fn sliding_margin(
    strips: &StripBlocks,
    a: f64,
    w: f64,
    bits: &[u8],
    flip: &[u8],
    focus: Option<Limit>,
) -> (f64, Option<Limit>) {
    let weight = w.min(1.0 - w);
    let (others, binding) = strips_margin(strips, a, bits, Some(flip), focus);
    let binding = if others <= weight {
        binding
    } else if w <= 1.0 - w {
        Some(Limit::WeightLow)
    } else {
        Some(Limit::WeightHigh)
    };
    match focus {
        Some(Limit::Strip { .. }) if weight >= 0.0 => (others, binding),
        Some(Limit::WeightLow) if others >= 0.0 && 1.0 - w >= 0.0 => (w, binding),
        Some(Limit::WeightHigh) if others >= 0.0 && w >= 0.0 => (1.0 - w, binding),
        _ => (weight.min(others), binding),
    }
}

/// The margin of `mode`, the state of the solved acceleration `acc` on `strips`, with the
/// slack, and its strip (`focus` as in [`strips_margin`]).
fn margin_of(
    strips: &StripBlocks,
    acc: Acceleration,
    mode: &StallMode,
    focus: Option<Limit>,
) -> (f64, Option<Limit>) {
    let n = usize::from(mode.blocks);
    let bits = &mode.bits[..n];
    let (m, binding) = match acc {
        Acceleration::Root(a) => strips_margin(strips, a, bits, None, focus),
        Acceleration::Jump { weight_hi: w, .. } => {
            sliding_margin(strips, acc.value(), w, bits, &mode.flip[..n], focus)
        }
    };
    (m + MARGIN_SLACK, binding)
}

/// A held solve's Newton step below this (relative) ends it; the error after it is of
/// order its square.
const NEWTON_STOP: f64 = 1e-7;

/// Most Newton steps of a held solve before it falls back to the secant and bracket.
const NEWTON_ITERATIONS: usize = 12;

/// What a held evaluation may start from.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Hints {
    /// The margin is this limit's while no other is passed: the end of the held state is
    /// then found on a smooth function even where another limit is nearer at first.
    pub focus: Option<Limit>,
    /// A crank acceleration near the held state's root [rad/s^2] (from a nearby evaluation):
    /// the held root is continued from it, where the torque balance has several.
    pub acceleration: Option<f64>,
    /// Torque-driven: whether to run the reference solve too, which makes the rates exact
    /// where it lands in the held state and tells a change of root (-inf margin). Without
    /// it (inside an integration step) only the held root is solved for, from
    /// `acceleration`, and the margin is the strips'.
    pub reference: bool,
    /// Only the crank acceleration and the margin are wanted (locating a switch): the air
    /// power and Q_aero of the rates are NaN.
    pub margin_only: bool,
}

/// The reference solve's state at its solution `acc` on `strips`, with its `rates`.
fn reference_state(
    strips: &StripBlocks,
    acc: Acceleration,
    rates: Rates,
) -> (StallMode, HeldRates) {
    let mode = StallMode::of(strips, acc);
    let (margin, binding) = margin_of(strips, acc, &mode, None);
    let held = HeldRates {
        rates,
        margin,
        exact: true,
        binding,
    };
    (mode, held)
}

/// The rates of a margin-only evaluation: the acceleration `a`, the motor torque `u`, NaN
/// for what was not computed.
fn margin_only_rates(a: f64, u: f64) -> Rates {
    Rates {
        crank_acceleration: a,
        load_torque: u,
        aero_power: f64::NAN,
        aero_torque: f64::NAN,
    }
}

/// Most strip blocks of both wings.
const MAX_BLOCKS: usize = 2 * (MAX_STRIPS as usize).div_ceil(LANES);

/// The flow state of every strip: attached or separated, and the strips whose stall limit
/// the crank acceleration sits on when the motion slides along a stall jump (Filippov; the
/// mirror strips of symmetric wings flip at the same acceleration).
#[derive(Clone, Copy)]
pub struct StallMode {
    /// Per block of strips, bit l set where lane l is attached (below the jump when sliding).
    bits: [u8; MAX_BLOCKS],
    /// Sliding: the lanes that flip across the jump, per block.
    flip: [u8; MAX_BLOCKS],
    blocks: u16,
    sliding: Option<Slide>,
}

/// The first strip of a sliding motion's jump, held on its stall limit.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct Slide {
    block: u16,
    lane: u8,
    /// On stall_max (else stall_min).
    upper: bool,
}

/// The same stall state: only the blocks in use count.
impl PartialEq for StallMode {
    fn eq(&self, o: &Self) -> bool {
        let n = usize::from(self.blocks);
        self.blocks == o.blocks
            && self.sliding == o.sliding
            && self.bits[..n] == o.bits[..n]
            && self.flip[..n] == o.flip[..n]
    }
}

impl Eq for StallMode {}

impl fmt::Debug for StallMode {
    fn fmt(&self, f: &mut fmt::Formatter<'_>) -> fmt::Result {
        let bits = &self.bits[..usize::from(self.blocks)];
        let attached: u32 = bits.iter().map(|b| b.count_ones()).sum();
        f.debug_struct("StallMode")
            .field("attached_strips", &attached)
            .field("sliding", &self.sliding)
            .finish()
    }
}

impl StallMode {
    fn empty(blocks: usize) -> Self {
        Self {
            bits: [0; MAX_BLOCKS],
            flip: [0; MAX_BLOCKS],
            blocks: blocks as u16,
            sliding: None,
        }
    }

    /// The stall state of the solved acceleration `acc` on `strips`.
    fn of(strips: &StripBlocks, acc: Acceleration) -> Self {
        let n = strips.block_count();
        let mut mode = Self::empty(n);
        match acc {
            Acceleration::Root(a) => strips.attached_bits(a, &mut mode.bits[..n]),
            Acceleration::Jump { lo, hi, .. } => {
                let mut above = [0u8; MAX_BLOCKS];
                strips.attached_bits(lo, &mut mode.bits[..n]);
                strips.attached_bits(hi, &mut above[..n]);
                for ((f, b), a) in mode.flip.iter_mut().zip(&mode.bits).zip(&above).take(n) {
                    *f = b ^ a;
                }
                let first = (0..n).find(|&i| mode.flip[i] != 0);
                if let Some(block) = first {
                    let lane = mode.flip[block].trailing_zeros() as u8;
                    let (le0, le1) = strips.leading_edge(block, lane);
                    let le = le0 + le1 * lo;
                    let (min, max) = strips.limits();
                    mode.sliding = Some(Slide {
                        block: block as u16,
                        lane,
                        upper: (le - max).abs() < (le - min).abs(),
                    });
                }
            }
        }
        mode
    }

    /// Whether `acc` on `strips` lands in this stall state: `StallMode::of(strips, acc) ==
    /// *self`, without building the 1 KB state where `acc` is a root.
    fn is_reached(&self, strips: &StripBlocks, acc: Acceleration) -> bool {
        let n = strips.block_count();
        match acc {
            Acceleration::Root(a) if usize::from(self.blocks) == n => {
                self.sliding.is_none()
                    && self.flip[..n].iter().all(|&f| f == 0)
                    && strips.is_state_at(a, &self.bits[..n])
            }
            _ => Self::of(strips, acc) == *self,
        }
    }

    /// Whether the crank acceleration sits on a strip's stall limit.
    pub fn is_sliding(&self) -> bool {
        self.sliding.is_some()
    }
}

/// The rates with the stall state held.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct HeldRates {
    /// The rates in the held stall state.
    pub rates: Rates,
    /// Positive while the held state is the one the loads are in, zero just past where a
    /// strip reaches its stall limit or a sliding motion ends: the least distance of a
    /// strip's leading-edge angle from its limit [rad], or of a sliding weight from 0 or 1
    /// [-], plus 1e-10.
    pub margin: f64,
    /// Whether `rates` and the stall state are those of [`Vehicle::stall_mode`] at the same
    /// point, bit for bit.
    pub exact: bool,
    /// What the margin is of.
    pub binding: Option<Limit>,
}

impl Vehicle {
    /// The stall state the reference solve gives at (t1, t1d), torque-driven under
    /// `Some(crank_torque)` [N m] or at the prescribed speed t1d under `None`, with the
    /// rates there ([`Self::rates_torque_driven`], [`Self::rates_prescribed`]) and the
    /// state's margin (`exact` is true).
    pub fn stall_mode(
        &self,
        t1: f64,
        t1d: f64,
        torque: Option<f64>,
    ) -> Result<(StallMode, HeldRates), ModelError> {
        let Some(torque) = torque else {
            return Ok(with_scratch(|scratch| {
                let fz = self.prepared(t1, t1d, scratch);
                let rates = self.prescribed_on(&fz, t1, t1d, scratch);
                reference_state(&scratch.strips, Acceleration::Root(0.0), rates)
            }));
        };
        check_finite(t1, t1d, torque)?;
        with_scratch(|scratch| {
            // The reference solve of a held evaluation right before at the same point (where
            // a located switch ends) is this one's: the same strips, the same solve.
            let (rates, acc) = match self.reused(t1, t1d, torque, scratch) {
                Some(reused) => reused,
                None => {
                    let fz = self.prepared(t1, t1d, scratch);
                    self.rates_on(&fz, t1, t1d, torque, scratch)?
                }
            };
            Ok(reference_state(&scratch.strips, acc, rates))
        })
    }

    /// The rates at (t1, t1d) as [`Self::stall_mode`] takes them, with the stall state held
    /// at `mode` (from [`Self::stall_mode`] of this vehicle): smooth in (t1, t1d) while the
    /// margin is positive, and continued past the margin's zero (see [`Hints`]).
    pub fn rates_held(
        &self,
        t1: f64,
        t1d: f64,
        torque: Option<f64>,
        mode: &StallMode,
        hints: Hints,
    ) -> Result<HeldRates, ModelError> {
        let focus = hints.focus;
        if let Some(u) = torque {
            check_finite(t1, t1d, u)?;
        }
        with_scratch(|scratch| {
            self.prepare(t1, t1d, scratch);
            let Scratch {
                strips,
                breaks,
                solved: kept,
                built: (_, fz),
            } = &mut *scratch;
            let fz: &Frozen = fz;
            let strips: &StripBlocks = strips;
            let n = strips.block_count();
            if n != usize::from(mode.blocks) {
                return Err(ModelError::StallStateMismatch {
                    expected: n,
                    got: usize::from(mode.blocks),
                });
            }
            let bits = &mode.bits[..n];
            if let Some(u) = torque.filter(|_| hints.reference) {
                // The reference solve first: where it lands in the held state, its rates
                // are the held ones, exactly.
                let acc = solve_residual(
                    |x| self.residual_at(fz, strips, t1d, u, x),
                    |out| strips.breakpoints(out),
                    t1d,
                    u,
                    breaks,
                )?;
                let key = self.solve_key(t1, t1d, torque);
                if !mode.is_reached(strips, acc) {
                    // Kept for a stall-state query at this point (the end of a located
                    // switch), which then needs no build and no solve.
                    let solved = Solved {
                        rates: None,
                        acceleration: acc,
                    };
                    *kept = Some((key, solved));
                } else {
                    let (margin, binding) = margin_of(strips, acc, mode, focus);
                    let rates = if hints.margin_only {
                        margin_only_rates(acc.value(), u)
                    } else {
                        let rates = Self::solved_rates(strips, acc, u);
                        let solved = Solved {
                            rates: Some(rates),
                            acceleration: acc,
                        };
                        scratch.remember(key, solved);
                        rates
                    };
                    return Ok(HeldRates {
                        rates,
                        margin,
                        exact: true,
                        binding,
                    });
                }
            }
            let held = match (torque, mode.sliding) {
                (None, _) => self.held_prescribed(fz, strips, t1d, bits, focus),
                (Some(u), None) => self.held_root(fz, strips, t1d, u, bits, hints)?,
                (Some(u), Some(s)) => self.held_sliding(fz, strips, t1d, u, mode, s, hints),
            };
            let held = HeldRates {
                margin: held.margin + MARGIN_SLACK,
                ..held
            };
            if held.exact {
                // Only at prescribed speed (the torque-driven exact case returned above).
                let solved = Solved {
                    rates: Some(held.rates),
                    acceleration: Acceleration::Root(0.0),
                };
                scratch.remember(self.solve_key(t1, t1d, torque), solved);
            }
            Ok(held)
        })
    }

    /// The held rates at prescribed speed (t1dd = 0) in the stall bits `bits`.
    fn held_prescribed(
        &self,
        fz: &Frozen,
        strips: &StripBlocks,
        t1d: f64,
        bits: &[u8],
        focus: Option<Limit>,
    ) -> HeldRates {
        let r = &fz.reflected;
        let agrees = strips.is_state_at(0.0, bits);
        let sums = strips.sums_held(0.0, bits, None);
        let rates = Rates {
            crank_acceleration: 0.0,
            load_torque: r.c * t1d * t1d + r.g + -sums.torque + -fz.spring_torque(),
            aero_power: sums.power,
            aero_torque: sums.torque,
        };
        let (margin, binding) = strips_margin(strips, 0.0, bits, None, focus);
        HeldRates {
            rates,
            margin,
            exact: agrees,
            binding,
        }
    }

    /// The held rates of the torque-driven crank under `u` [N m] in the stall bits `bits`:
    /// the held root, continued from the hint by Newton's method on the held (smooth)
    /// residual; else the reference solve's method on it.
    fn held_root(
        &self,
        fz: &Frozen,
        strips: &StripBlocks,
        t1d: f64,
        u: f64,
        bits: &[u8],
        hints: Hints,
    ) -> Result<HeldRates, ModelError> {
        let (r, focus) = (&fz.reflected, hints.focus);
        let newton = hints.acceleration.and_then(|a0| {
            let d = r.d + self.params.drive.inertia;
            let mut a = a0;
            for _ in 0..NEWTON_ITERATIONS {
                let (q, dq) = strips.torque_slope_held(a, bits);
                let res = self.residual_from(fz, t1d, u, a, q);
                let slope = d - dq;
                if !(slope > 0.0 && res.is_finite()) {
                    return None;
                }
                let step = res / slope;
                a -= step;
                // Quadratic convergence: the error after a step this small
                // is of the order of its square, rounding.
                if step.abs() <= NEWTON_STOP * (1.0 + a.abs()) {
                    return Some(a);
                }
            }
            None
        });
        let acc = match newton {
            Some(a) => Acceleration::Root(a),
            None => solve_residual(
                |a| {
                    let q = strips.torque_held(a, bits);
                    self.residual_from(fz, t1d, u, a, q)
                },
                |_| {},
                t1d,
                u,
                &mut Vec::new(),
            )?,
        };
        let a = acc.value();
        let rates = if hints.margin_only {
            margin_only_rates(a, u)
        } else {
            let sums = strips.sums_held(a, bits, None);
            Rates {
                crank_acceleration: a,
                load_torque: u,
                aero_power: sums.power,
                aero_torque: sums.torque,
            }
        };
        // What the margin is of only matters where a step ends.
        let (margin, binding) = if hints.reference {
            strips_margin(strips, a, bits, None, focus)
        } else {
            let m = strips.margin_only(a, bits, None);
            focused(strips, a, bits, m, None, focus)
        };
        Ok(HeldRates {
            rates,
            margin: root_change(margin, hints.reference),
            exact: false,
            binding,
        })
    }

    /// The held rates of a sliding motion on the stall jump of `s` (and the lanes that flip
    /// with it, `mode.flip`): the acceleration on the strip's stall limit, the Filippov
    /// blend of both sides.
    #[allow(clippy::too_many_arguments)] // the frozen terms, the strips and the held state
    fn held_sliding(
        &self,
        fz: &Frozen,
        strips: &StripBlocks,
        t1d: f64,
        u: f64,
        mode: &StallMode,
        s: Slide,
        hints: Hints,
    ) -> HeldRates {
        let focus = hints.focus;
        let n = usize::from(mode.blocks);
        let bits = &mode.bits[..n];
        let (le0, le1) = strips.leading_edge(usize::from(s.block), s.lane);
        let (min, max) = strips.limits();
        let a = ((if s.upper { max } else { min }) - le0) / le1;
        let flip = &mode.flip[..n];
        let side = |f: Option<&[u8]>| {
            let sums = strips.sums_held(a, bits, f);
            (self.residual_from(fz, t1d, u, a, sums.torque), sums)
        };
        let ((r_lo, s_lo), (r_hi, s_hi)) = (side(None), side(Some(flip)));
        // The weight of the side above the jump: (1 - w) r_lo + w r_hi = 0.
        let w = r_lo / (r_lo - r_hi);
        let l = |x: f64, y: f64| x + w * (y - x);
        let rates = Rates {
            crank_acceleration: a,
            load_torque: u,
            aero_power: l(s_lo.power, s_hi.power),
            aero_torque: l(s_lo.torque, s_hi.torque),
        };
        let (margin, binding) = if w.is_finite() {
            let (m, b) = sliding_margin(strips, a, w, bits, flip, focus);
            (root_change(m, hints.reference), b)
        } else {
            (f64::NEG_INFINITY, None)
        };
        HeldRates {
            rates,
            margin,
            exact: false,
            binding,
        }
    }
}
