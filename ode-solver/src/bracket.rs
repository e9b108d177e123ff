//! The bracket of the first zero of a held mode's margin, narrowed by the Illinois method:
//! the location of a switch in both [`crate::integrate_hybrid`] and
//! [`crate::PeriodicTable`].

/// Most evaluations locating one switch.
pub(crate) const LOCATE_ITERATIONS: usize = 40;

/// Where a margin put the point it was evaluated at.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub(crate) enum Landed {
    /// In the stopping window: the point is the switch (the new `hi`).
    Located,
    /// Margin >= 0: the new `lo`.
    Before,
    /// Margin < 0 (or NaN): the new `hi`.
    Past,
}

/// [lo, hi] with a margin >= 0 at `lo` and < 0 at `hi` (NaN counts as -inf), and the state
/// of the Illinois method on it.
#[derive(Debug, Clone, Copy)]
pub(crate) struct Bracket {
    pub lo: f64,
    pub hi: f64,
    m_lo: f64,
    m_hi: f64,
    /// Which end moved last: -1 `lo`, 1 `hi`, 0 none yet.
    side: i8,
    /// Points in a row on the same side.
    run: u8,
    /// Margins in [-window, 0) stop the location (0: only the bracket's width).
    window: f64,
}

impl Bracket {
    pub(crate) fn new((lo, m_lo): (f64, f64), (hi, m_hi): (f64, f64), window: f64) -> Self {
        Self {
            lo,
            hi,
            m_lo,
            m_hi: if m_hi.is_nan() {
                f64::NEG_INFINITY
            } else {
                m_hi
            },
            side: 0,
            run: 0,
            window,
        }
    }

    /// The next point: `first` where it is inside the bracket; else the Illinois secant's
    /// zero; after two points in a row on the same side, the midpoint (a margin with a kink
    /// or a jump, e.g. where another strip becomes the least). (Aiming the secant into the
    /// stopping window's middle saves evaluations but locates every switch later by about
    /// half the window: the default run's error grew by half; not done.)
    pub(crate) fn next(&mut self, first: Option<f64>) -> f64 {
        let Self {
            lo, hi, m_lo, m_hi, ..
        } = *self;
        if let Some(g) = first.filter(|&g| g > lo && g < hi) {
            return g;
        }
        if m_lo.is_finite() && m_hi.is_finite() && m_lo > m_hi && self.run < 2 {
            let s = (lo * m_hi - hi * m_lo) / (m_hi - m_lo);
            if s > lo && s < hi {
                s
            } else {
                0.5 * (lo + hi)
            }
        } else {
            self.run = 0;
            0.5 * (lo + hi)
        }
    }

    /// Takes the margin `m` at `x` (a point from [`Self::next`]).
    pub(crate) fn update(&mut self, x: f64, m: f64) -> Landed {
        if m < 0.0 && m >= -self.window {
            self.hi = x;
            return Landed::Located;
        }
        let (landed, side) = if m >= 0.0 {
            (self.lo, self.m_lo) = (x, m);
            if self.side == -1 {
                self.m_hi *= 0.5;
            }
            (Landed::Before, -1)
        } else {
            (self.hi, self.m_hi) = (x, if m.is_nan() { f64::NEG_INFINITY } else { m });
            if self.side == 1 {
                self.m_lo *= 0.5;
            }
            (Landed::Past, 1)
        };
        self.run = if self.side == side { self.run + 1 } else { 0 };
        self.side = side;
        landed
    }
}
