//! Per-thread strip buffers, so that an evaluation allocates nothing once they have grown,
//! and the last evaluation's solve, which the outputs read right after a step reuse.

use std::cell::RefCell;
use std::sync::atomic::AtomicU64;

use super::solve::Acceleration;
use super::{Frozen, Rates};
use crate::model::aero::StripBlocks;

/// Strip coefficients and stall breakpoints of one evaluation, kept per thread so that an
/// evaluation allocates nothing once the buffers have grown to the strip count.
pub(super) struct Scratch {
    pub(super) strips: StripBlocks,
    pub(super) breaks: Vec<f64>,
    /// Where `strips` were built (the key's torque is `None`; no vehicle's key before the
    /// first build) and the frozen terms there.
    pub(super) built: (SolveKey, Frozen),
    /// What was solved on `strips`: the outputs read right after a step are at the state of
    /// its last evaluation, and reuse it.
    pub(super) solved: Option<(SolveKey, Solved)>,
}

impl Default for Scratch {
    fn default() -> Self {
        Self {
            strips: StripBlocks::default(),
            breaks: Vec::new(),
            // Vehicle ids count up from 0: this key is no vehicle's.
            built: (SolveKey::new(u64::MAX, 0.0, 0.0, None), Frozen::default()),
            solved: None,
        }
    }
}

impl Scratch {
    /// Records that `strips` are being built at `key` (a key without torque); the frozen
    /// terms there are to be written into the result; what was solved on the previous
    /// strips is forgotten.
    pub(super) fn built_mut(&mut self, key: SolveKey) -> &mut Frozen {
        self.solved = None;
        self.built.0 = key;
        &mut self.built.1
    }

    /// Whether `strips` were built at exactly `key`.
    pub(super) fn is_built_at(&self, key: SolveKey) -> bool {
        self.built.0 == key
    }

    /// Records that `solved` was computed on `strips` at `key`.
    pub(super) fn remember(&mut self, key: SolveKey, solved: Solved) {
        self.solved = Some((key, solved));
    }

    /// The last evaluation's result if it was at exactly `key` (its strip coefficients are
    /// then still in `strips`).
    pub(super) fn solved_at(&self, key: SolveKey) -> Option<Solved> {
        match self.solved {
            Some((k, solved)) if k == key => Some(solved),
            _ => None,
        }
    }
}

/// The inputs of one evaluation, bit for bit: vehicle, t1, t1d and the crank torque (`None`
/// at prescribed speed).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(super) struct SolveKey {
    vehicle: u64,
    t1: u64,
    t1d: u64,
    torque: Option<u64>,
}

impl SolveKey {
    pub(super) fn new(vehicle: u64, t1: f64, t1d: f64, torque: Option<f64>) -> Self {
        Self {
            vehicle,
            t1: t1.to_bits(),
            t1d: t1d.to_bits(),
            torque: torque.map(f64::to_bits),
        }
    }
}

/// The result of one evaluation on the strips of [`Scratch`]: the reference solve's
/// acceleration, and its rates unless only the solve was wanted (a held evaluation whose
/// stall state the reference did not reach).
#[derive(Debug, Clone, Copy)]
pub(super) struct Solved {
    pub(super) rates: Option<Rates>,
    pub(super) acceleration: Acceleration,
}

/// Source of [`Vehicle`] ids.
pub(super) static NEXT_VEHICLE_ID: AtomicU64 = AtomicU64::new(0);

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

/// Runs `f` with this thread's scratch buffers (fresh ones if they are in use already).
pub(super) fn with_scratch<T>(f: impl FnOnce(&mut Scratch) -> T) -> T {
    SCRATCH.with(|s| match s.try_borrow_mut() {
        Ok(mut s) => f(&mut s),
        Err(_) => f(&mut Scratch::default()),
    })
}
