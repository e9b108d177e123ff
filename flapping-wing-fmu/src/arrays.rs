//! The FMI 3.0 array outputs' spanwise distribution, computed once per time, state and
//! input however many of the arrays (right and left lift, right and left thrust) a host reads.

use std::cell::{Cell, RefCell};

use flapping_wing::model::vehicle::Spanwise;

/// The bits of the time, the states and the inputs a distribution was computed at.
#[derive(Debug, Default, PartialEq)]
struct Key {
    t: u64,
    x: [u64; 4],
    u: Vec<u64>,
}

impl Key {
    fn is(&self, t: f64, x: &[f64; 4], u: &[f64]) -> bool {
        self.t == t.to_bits()
            && self.x == x.map(f64::to_bits)
            && self.u.iter().copied().eq(u.iter().map(|v| v.to_bits()))
    }

    fn set(&mut self, t: f64, x: &[f64; 4], u: &[f64]) {
        self.t = t.to_bits();
        self.x = x.map(f64::to_bits);
        self.u.clear();
        self.u.extend(u.iter().map(|v| v.to_bits()));
    }
}

/// The last distribution with its key. A set of an input or a state, a step, a restored
/// FMU state all change the key (the same bits give the same distribution: it is a
/// function of them and of the model, which a change of parameters rebuilds).
#[derive(Debug, Default)]
pub(crate) struct SpanwiseCache {
    last: RefCell<Option<(Key, Spanwise)>>,
    computations: Cell<u64>,
}

impl SpanwiseCache {
    /// `read` of the distribution at `(t, x, u)`: the one computed last if it was at the same
    /// bits, else `compute`'s (kept for the next array).
    pub(crate) fn read<R>(
        &self,
        (t, x, u): (f64, &[f64; 4], &[f64]),
        compute: impl FnOnce() -> Result<Spanwise, String>,
        read: impl FnOnce(&Spanwise) -> R,
    ) -> Result<R, String> {
        let mut last = self.last.borrow_mut();
        match &mut *last {
            Some((key, d)) if key.is(t, x, u) => return Ok(read(d)),
            Some((key, d)) => {
                *d = compute()?;
                key.set(t, x, u);
            }
            None => {
                let mut key = Key::default();
                key.set(t, x, u);
                *last = Some((key, compute()?));
            }
        }
        self.computations.set(self.computations.get() + 1);
        Ok(read(&last.as_ref().expect("just stored").1))
    }

    /// How many distributions were computed (for the test that counts them).
    #[cfg(test)]
    pub(crate) fn computations(&self) -> u64 {
        self.computations.get()
    }
}
