//! FMU-level settings: the model's [`Params`] plus what only the co-simulation layer knows
//! (which drive, and the initial crank state).

use flapping_wing::model::{cycle, Params, Vehicle};

/// Largest |crankAngleStart| [rad]: 1e6 rad keeps a turn 1e9 times its rounding.
pub const MAX_CRANK_ANGLE_START: f64 = 1e6;
/// Largest |crankSpeedStart| [rad/s]: ten times 2 pi x the largest flapping frequency.
pub const MAX_CRANK_SPEED_START: f64 = 1e5;

/// Everything a host sets before fmi2ExitInitializationMode.
#[derive(Debug, Clone, PartialEq)]
pub struct Settings {
    /// The model's parameters.
    pub params: Params,
    /// true: the crank turns at 2 pi f (prescribed speed, docs/model.md §7) and `crankTorque` is
    /// ignored; false: the crank is driven by `crankTorque` (the default).
    pub prescribed_speed: bool,
    /// Crank angle at the start time [rad].
    pub crank_angle_start: f64,
    /// Crank speed at the start time in the torque-driven mode [rad/s]. Defaults to 2 pi f of
    /// the default parameters, so a torque-driven run starts near the periodic regime. It does
    /// not follow `flappingFrequency` when that is changed.
    pub crank_speed_start: f64,
}

impl Default for Settings {
    fn default() -> Self {
        let params = Params::default();
        let crank_speed_start = std::f64::consts::TAU * params.drive.frequency;
        Self {
            params,
            prescribed_speed: false,
            crank_angle_start: 0.0,
            crank_speed_start,
        }
    }
}

/// The range of an FMU-level setting by its field name (the variable table's `field`), as
/// (smallest, largest) accepted value: what [`Settings::validate`] checks.
pub fn bounds_of(field: &str) -> Option<(Option<f64>, Option<f64>)> {
    match field {
        "crank_angle_start" => Some((Some(-MAX_CRANK_ANGLE_START), Some(MAX_CRANK_ANGLE_START))),
        "crank_speed_start" => Some((Some(-MAX_CRANK_SPEED_START), Some(MAX_CRANK_SPEED_START))),
        _ => None,
    }
}

impl Settings {
    /// Checks the FMU-level settings; the model's parameters are checked by
    /// [`flapping_wing::model::Vehicle::new`].
    pub fn validate(&self) -> Result<(), String> {
        if !self.crank_angle_start.is_finite() {
            return Err(format!(
                "crankAngleStart must be finite, got {}",
                self.crank_angle_start
            ));
        }
        if !self.crank_speed_start.is_finite() {
            return Err(format!(
                "crankSpeedStart must be finite, got {}",
                self.crank_speed_start
            ));
        }
        if self.crank_angle_start.abs() > MAX_CRANK_ANGLE_START {
            return Err(format!(
                "invalid parameter `crankAngleStart`: must be in [-{MAX_CRANK_ANGLE_START}, {MAX_CRANK_ANGLE_START}] rad, got {} (beyond it a turn is below the angle's rounding)",
                self.crank_angle_start
            ));
        }
        if self.crank_speed_start.abs() > MAX_CRANK_SPEED_START {
            return Err(format!(
                "invalid parameter `crankSpeedStart`: must be in [-{MAX_CRANK_SPEED_START}, {MAX_CRANK_SPEED_START}] rad/s, got {} (1000 Hz flapping is 6283 rad/s)",
                self.crank_speed_start
            ));
        }
        Ok(())
    }

    /// Crank speed of the prescribed-speed drive, 2 pi f [rad/s].
    pub fn prescribed_crank_speed(&self) -> f64 {
        std::f64::consts::TAU * self.params.drive.frequency
    }
}

/// Start value of the input `crankTorque` [N m]: the mean load torque of the constant-speed
/// cycle at the default parameters (docs/model.md §8), rounded to 0.1 mN m so that the
/// generated modelDescription.xml does not depend on the last bit of libm. With it the
/// default torque-driven run keeps flapping near `flappingFrequency` instead of stopping.
/// A constant, so that fmi2Instantiate and fmi2Reset compute no cycle; the test
/// `crank_torque_start_is_the_rounded_mean_load_of_the_default_cycle` recomputes it.
pub const CRANK_TORQUE_START: f64 = 0.0627;

/// [`CRANK_TORQUE_START`], as the variable table's start-value function.
pub fn crank_torque_start() -> f64 {
    CRANK_TORQUE_START
}

/// The mean load torque of the default constant-speed cycle, rounded to 0.1 mN m (what
/// [`CRANK_TORQUE_START`] must be).
pub fn cycle_mean_load_rounded() -> f64 {
    let mean = Vehicle::new(Params::default())
        .map(|v| {
            cycle::constant_speed_cycle(&v, cycle::DEFAULT_SAMPLES)
                .summary
                .mean_load
        })
        .unwrap_or(0.0);
    (mean * 1e4).round() / 1e4
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn crank_torque_start_is_the_rounded_mean_load_of_the_default_cycle() {
        assert_eq!(CRANK_TORQUE_START, cycle_mean_load_rounded());
        // Not on a rounding edge: the unrounded mean is more than 1e-6 N m from a tie.
        let v = Vehicle::new(Params::default()).unwrap();
        let mean = cycle::constant_speed_cycle(&v, cycle::DEFAULT_SAMPLES)
            .summary
            .mean_load;
        assert!(((mean * 1e4).fract().abs() - 0.5).abs() > 1e-2, "{mean}");
    }
}
