//! The stall state held: the rates with every strip's flow state fixed, which are smooth in
//! the state, with the margin that says how far the held state is from switching, and the
//! stall state the reference solve picks. An integrator that holds the stall state within a
//! step and locates its switches (`ode_solver::integrate_hybrid`) needs these three.

use std::fmt;

use super::scratch::{with_scratch, Solved};
use super::solve::{solve_residual, Acceleration};
use super::{check_finite, Rates, Vehicle};
use crate::model::aero::LANES;
use crate::model::error::ModelError;
use crate::model::ranges::MAX_STRIPS;

/// How far past its limit [rad] (or past 0 or 1, for a sliding weight) a held stall state
/// goes before it ends: the switch is located where the reference solve sees the strip on
/// the other side beyond rounding (at leading-edge angle rates of 10-100 rad/s, 1e-12 s
/// after the limit).
const MARGIN_SLACK: f64 = 1e-10;

/// Most strip blocks of both wings.
const MAX_BLOCKS: usize = 2 * (MAX_STRIPS as usize).div_ceil(LANES);

/// The flow state of every strip: attached or separated, and the strips whose stall limit
/// the crank acceleration sits on when the motion slides along a stall jump (Filippov; the
/// mirror strips of symmetric wings flip at the same acceleration).
#[derive(Clone, Copy, PartialEq, Eq)]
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
}

impl Vehicle {
    /// The stall state the reference solve gives at (t1, t1d), torque-driven under
    /// `Some(crank_torque)` [N m] or at the prescribed speed t1d under `None`, with the
    /// rates there ([`Self::rates_torque_driven`], [`Self::rates_prescribed`]).
    pub fn stall_mode(
        &self,
        t1: f64,
        t1d: f64,
        torque: Option<f64>,
    ) -> Result<(StallMode, Rates), ModelError> {
        let Some(torque) = torque else {
            let fz = self.frozen(t1);
            return Ok(with_scratch(|scratch| {
                let rates = self.prescribed_on(&fz, t1, t1d, scratch);
                let mut mode = StallMode::empty(scratch.strips.block_count());
                let n = usize::from(mode.blocks);
                scratch.strips.attached_bits(0.0, &mut mode.bits[..n]);
                (mode, rates)
            }));
        };
        check_finite(t1, t1d, torque)?;
        let fz = self.frozen(t1);
        with_scratch(|scratch| {
            let (rates, acc) = self.rates_on(&fz, t1, t1d, torque, scratch)?;
            let strips = &scratch.strips;
            let n = strips.block_count();
            let mut mode = StallMode::empty(n);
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
                        let lane = (mode.bits[block] ^ above[block]).trailing_zeros() as u8;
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
            Ok((mode, rates))
        })
    }

    /// The rates at (t1, t1d) as [`Self::stall_mode`] takes them, with the stall state held
    /// at `mode` (from [`Self::stall_mode`] of this vehicle): smooth in (t1, t1d) while the
    /// margin is positive, and continued past the margin's zero.
    pub fn rates_held(
        &self,
        t1: f64,
        t1d: f64,
        torque: Option<f64>,
        mode: &StallMode,
    ) -> Result<HeldRates, ModelError> {
        let fz = self.frozen(t1);
        if let Some(u) = torque {
            check_finite(t1, t1d, u)?;
        }
        with_scratch(|scratch| {
            self.fill_coefficients(&fz, t1, t1d, scratch);
            let strips = &scratch.strips;
            let n = strips.block_count();
            if n != usize::from(mode.blocks) {
                return Err(ModelError::NonFinite {
                    what: "stall state of another strip count",
                    value: f64::from(mode.blocks),
                });
            }
            let bits = &mode.bits[..n];
            let r = &fz.reflected;
            let (held, acc) = match (torque, mode.sliding) {
                (None, _) => {
                    let (_, agrees) = strips.torque_held(0.0, bits, None);
                    let sums = strips.sums_held(0.0, bits, None);
                    let rates = Rates {
                        crank_acceleration: 0.0,
                        load_torque: r.c * t1d * t1d + r.g + -sums.torque + -fz.spring_torque(),
                        aero_power: sums.power,
                        aero_torque: sums.torque,
                    };
                    let margin = strips.margin_held(0.0, bits, None);
                    let held = HeldRates {
                        rates,
                        margin,
                        exact: agrees,
                    };
                    (held, Acceleration::Root(0.0))
                }
                (Some(u), None) => {
                    // The reference solve's iterations on the held residual: where each
                    // iterate's stall state is the held one and the secant phase converges,
                    // the reference takes exactly these steps.
                    let mut agrees = true;
                    let mut bracketed = false;
                    let residual = |a: f64| {
                        let (q, same) = strips.torque_held(a, bits, None);
                        (self.residual_from(&fz, t1d, u, a, q), same)
                    };
                    let agree = std::cell::Cell::new(true);
                    let acc = solve_residual(
                        |a| {
                            let (r, same) = residual(a);
                            agree.set(agree.get() && same);
                            r
                        },
                        |_| bracketed = true,
                        t1d,
                        u,
                        &mut Vec::new(),
                    )?;
                    agrees &= agree.get() && !bracketed;
                    let a = acc.value();
                    let sums = strips.sums_held(a, bits, None);
                    let rates = Rates {
                        crank_acceleration: a,
                        load_torque: u,
                        aero_power: sums.power,
                        aero_torque: sums.torque,
                    };
                    let held = HeldRates {
                        rates,
                        margin: strips.margin_held(a, bits, None),
                        exact: agrees && matches!(acc, Acceleration::Root(_)),
                    };
                    (held, Acceleration::Root(a))
                }
                (Some(u), Some(s)) => {
                    let (le0, le1) = strips.leading_edge(usize::from(s.block), s.lane);
                    let (min, max) = strips.limits();
                    let a = ((if s.upper { max } else { min }) - le0) / le1;
                    let flip = &mode.flip[..n];
                    let side = |f: Option<&[u8]>| {
                        let (q, _) = strips.torque_held(a, bits, f);
                        (
                            self.residual_from(&fz, t1d, u, a, q),
                            strips.sums_held(a, bits, f),
                        )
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
                    let others = strips.margin_held(a, bits, Some(flip));
                    let margin = if w.is_finite() {
                        w.min(1.0 - w).min(others)
                    } else {
                        f64::NEG_INFINITY
                    };
                    let held = HeldRates {
                        rates,
                        margin,
                        exact: false,
                    };
                    (held, Acceleration::Root(a))
                }
            };
            let held = HeldRates {
                margin: held.margin + MARGIN_SLACK,
                ..held
            };
            if held.exact {
                let solved = Solved {
                    rates: held.rates,
                    acceleration: acc,
                };
                scratch.remember(self.solve_key(t1, t1d, torque), solved);
            }
            Ok(held)
        })
    }
}
