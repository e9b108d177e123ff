//! The communication clock.

/// Communication time as `base + n * step`, never an accumulated sum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    /// Start time from fmi2SetupExperiment [s].
    pub start: f64,
    /// Time of the last change of step size [s].
    pub base: f64,
    /// Current communication step size [s].
    pub step: f64,
    /// Steps of size `step` since `base`.
    pub n: u64,
}

impl Clock {
    /// A clock at `start` with no step taken.
    pub fn new(start: f64) -> Self {
        Self {
            start,
            base: start,
            step: 0.0,
            n: 0,
        }
    }

    /// The current communication time [s].
    pub fn time(&self) -> f64 {
        self.base + self.n as f64 * self.step
    }

    /// The clock after one more step of size `h`. Step sizes within a relative 1e-9 of the
    /// current one (a host's rounding of `t_(k+1) - t_k`) count as the same step.
    pub fn advanced(&self, h: f64) -> Clock {
        if self.n > 0 && (h - self.step).abs() <= 1e-9 * self.step {
            Clock {
                n: self.n + 1,
                ..*self
            }
        } else {
            Clock {
                start: self.start,
                base: self.time(),
                step: h,
                n: 1,
            }
        }
    }
}
