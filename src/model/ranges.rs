//! The valid range of every numeric parameter, with the reason for each bound. The ranges
//! keep every evaluation bounded in time and memory and every product in the dynamics
//! finite; they are checked by [`Params::validate`] before anything is allocated, and
//! docs/model.md ("Parameter ranges") lists the same table.
//!
//! The bounds are generous: an order of magnitude or more beyond any flapping micro air
//! vehicle (the paper's has centimetre links, gram masses, 5 m/s and a few Hz), so no
//! physically meaningful design is refused.

use super::error::ParamError;
use super::params::Params;

/// One parameter's range: `min <= value <= max` (`min_open`: `min < value`; `max_open`:
/// `value < max`).
pub struct Range {
    /// Dotted field path, as in [`ParamError::Invalid`].
    pub field: &'static str,
    /// Reads the value.
    pub get: fn(&Params) -> f64,
    /// Lower bound.
    pub min: f64,
    /// Whether the lower bound itself is excluded.
    pub min_open: bool,
    /// Upper bound.
    pub max: f64,
    /// Whether the upper bound itself is excluded.
    pub max_open: bool,
    /// Why these bounds.
    pub reason: &'static str,
}

/// Most strips per wing. One evaluation of the loads allocates one frame per strip (about
/// 100 bytes each) and costs time linear in the count; the midpoint strip sum converges as
/// 1/N^2, so at N = 1000 its error is ~1e-6 of the loads (N = 20 already agrees with N = 200
/// to 0.3 %), and a crank-acceleration solve at N = 1000 stays in the tens of milliseconds.
pub const MAX_STRIPS: u32 = 1000;

const LENGTH: &str = "link and wing lengths of a micro air vehicle are centimetres; 10 m keeps inertias and loads finite";
const STALL: &str = "only compared with flow angles; beyond a half turn a limit disables stall";
const MASS: &str = "gram-scale links; 100 kg keeps the inertia finite";

const ANGLE_PI: &str = "a flap angle, which the model wraps to (-pi, pi]: one turn, each orientation once (the torque -kt (phi - phi0) is not periodic, so phi0 and phi0 + 2 pi are different springs)";

macro_rules! range {
    ($field:literal, $($path:ident).+, $min:expr, $open:expr, $max:expr, $reason:expr) => {
        range!($field, $($path).+, $min, $open, $max, false, $reason)
    };
    ($field:literal, $($path:ident).+, $min:expr, $open:expr, $max:expr, $max_open:expr, $reason:expr) => {
        Range { field: $field, get: |p| p.$($path).+, min: $min, min_open: $open, max: $max, max_open: $max_open, reason: $reason }
    };
}

/// Every Real parameter's range (the integer `strips` and the optional
/// `friction_coefficient` are checked on their own).
pub static RANGES: &[Range] = &[
    range!("geometry.crank_length", geometry.crank_length, 0.0, true, 10.0, LENGTH),
    range!("geometry.coupler_length", geometry.coupler_length, 0.0, true, 10.0, LENGTH),
    range!("geometry.rocker_length", geometry.rocker_length, 0.0, true, 10.0, LENGTH),
    range!("geometry.wing_length", geometry.wing_length, 0.0, true, 10.0, LENGTH),
    range!("geometry.pivot_x", geometry.pivot_x, -10.0, false, 10.0, LENGTH),
    range!("geometry.pivot_y", geometry.pivot_y, -10.0, false, 10.0, LENGTH),
    range!("masses.crank", masses.crank, 0.0, true, 100.0, MASS),
    range!("masses.coupler", masses.coupler, 0.0, true, 100.0, MASS),
    range!("masses.rocker", masses.rocker, 0.0, true, 100.0, MASS),
    range!("masses.wing", masses.wing, 0.0, true, 100.0, MASS),
    range!("flight.speed", flight.speed, 0.0, true, 100.0, "flapping flight is slow (the paper: 5 m/s); loads grow as U^2"),
    range!("flight.air_density", flight.air_density, 0.0, false, 10.0, "air is 1.2 kg/m3 at sea level; 10 covers any atmosphere (0 is a vacuum); loads grow with rho"),
    range!("flight.axis_angle", flight.axis_angle, -std::f64::consts::FRAC_PI_2, true, std::f64::consts::FRAC_PI_2, true, "the model is defined for |theta_a| < pi/2, the stream on the leading edge: gravity in the mechanism plane is g cos(theta_a) and the strip model's attached-flow angle is alpha' + theta_a"),
    range!("flight.gravity", flight.gravity, 0.0, false, 100.0, "Earth 9.81 m/s2; 100 covers any planet and test rig"),
    range!("flight.kinematic_viscosity", flight.kinematic_viscosity, 0.0, true, 1.0, "air 1.5e-5 m2/s; above 1 no flow of a gas"),
    range!("aero.chord", aero.chord, 0.0, true, 10.0, LENGTH),
    range!("aero.twist_rate", aero.twist_rate, -1e3, false, 1e3, "twist angle beta0*y enters through sines; 1000 rad/m is many turns over a centimetre"),
    range!("aero.suction_efficiency", aero.suction_efficiency, 0.0, false, 1.0, "a fraction of the theoretical leading-edge suction (DeLaurier eta_s <= 1)"),
    range!("aero.zero_lift_angle", aero.zero_lift_angle, -1.0, false, 1.0, "a section's zero-lift angle is a few degrees; 1 rad is about 57 deg"),
    range!("aero.mean_pitch", aero.mean_pitch, -std::f64::consts::PI, false, std::f64::consts::PI, "an angle: one turn"),
    range!("aero.cross_flow_drag", aero.cross_flow_drag, 0.0, false, 5.0, "flat-plate normal-force coefficient is about 2 (DeLaurier 1.98)"),
    range!("aero.stall_angle_min", aero.stall_angle_min, -1e3, false, 1e3, STALL),
    range!("aero.stall_angle_max", aero.stall_angle_max, -1e3, false, 1e3, STALL),
    range!("aero.separated_apparent_mass", aero.separated_apparent_mass, 0.0, false, 1.0, "a fraction of the attached-flow apparent mass (DeLaurier 0.5)"),
    range!("spring.stiffness", spring.stiffness, 0.0, false, 1e6, "a tension spring of a micro air vehicle is N/m to kN/m"),
    range!("spring.free_length", spring.free_length, 0.0, true, 10.0, LENGTH),
    range!("spring.attachment", spring.attachment, 0.0, false, 10.0, LENGTH),
    range!("torsion.stiffness", torsion.stiffness, 0.0, false, 1e3, "a restoring spring (0: none; a negative kt would push the wing away from phi0); the best spring for this vehicle is 0.28 N m/rad (docs/validation.md; the design search goes to 10), and 1000 N m/rad is the largest tension spring (1e6 N/m) at a 3 cm lever"),
    range!("torsion.neutral_right", torsion.neutral_right, -std::f64::consts::PI, true, std::f64::consts::PI, ANGLE_PI),
    range!("torsion.neutral_left", torsion.neutral_left, -std::f64::consts::PI, true, std::f64::consts::PI, ANGLE_PI),
    range!("drive.frequency", drive.frequency, 0.0, true, 1000.0, "insects flap at up to about 1 kHz; the work per simulated second grows with f"),
    range!("drive.inertia", drive.inertia, 0.0, false, 100.0, MASS),
];

/// The friction coefficient's bound when set explicitly: flat-plate skin friction is 0.001
/// to 0.1 from turbulent to Re ~ 100 laminar flow; 1 is "at most order one". Its lower
/// bound is 0 (the FMU's `frictionCoefficient` = 0 selects the law, `None`).
pub const MAX_FRICTION_COEFFICIENT: f64 = 1.0;

impl Range {
    /// The interval as text, e.g. `(0, 10]`.
    pub fn interval(&self) -> String {
        format!(
            "{}{}, {}{}",
            if self.min_open { "(" } else { "[" },
            self.min,
            self.max,
            if self.max_open { ")" } else { "]" }
        )
    }

    /// The smallest accepted value: `min`, or above an open bound the next normal double
    /// (for `(0, max]` the smallest positive normal double, 2.2250738585072014e-308; the
    /// subnormal numbers below it are refused). A closed interval of doubles is what a
    /// modelDescription.xml `min` can state exactly, and normal numbers are what every XML
    /// reader's strtod parses without a range error.
    pub fn lowest(&self) -> f64 {
        match (self.min_open, self.min) {
            (false, m) => m,
            (true, 0.0) => f64::MIN_POSITIVE,
            (true, m) => m.next_up(),
        }
    }

    /// The largest accepted value: `max`, or below an open bound the next double down (an
    /// XML `max` is inclusive, as `min`).
    pub fn highest(&self) -> f64 {
        if self.max_open {
            self.max.next_down()
        } else {
            self.max
        }
    }

    fn contains(&self, v: f64) -> bool {
        v >= self.lowest() && v <= self.highest()
    }
}

/// The range a model field is checked against as (smallest, largest) accepted value, for
/// publishing (modelDescription.xml `min`, `max`): [`RANGES`] ([`Range::lowest`] and
/// [`Range::highest`] for open bounds), `aero.strips` in [1, [`MAX_STRIPS`]] and
/// `aero.friction_coefficient` in [0, [`MAX_FRICTION_COEFFICIENT`]] (the FMU's 0 means
/// "computed"). `None` for a field without a range. `field` is the dotted path of
/// [`ParamError::Invalid`].
pub fn bounds_of(field: &str) -> Option<(Option<f64>, Option<f64>)> {
    match field {
        "aero.strips" => Some((Some(1.0), Some(f64::from(MAX_STRIPS)))),
        "aero.friction_coefficient" => Some((Some(0.0), Some(MAX_FRICTION_COEFFICIENT))),
        f => RANGES
            .iter()
            .find(|r| r.field == f)
            .map(|r| (Some(r.lowest()), Some(r.highest()))),
    }
}

impl Params {
    /// Checks every finite parameter against its range ([`RANGES`], [`MAX_STRIPS`],
    /// [`MAX_FRICTION_COEFFICIENT`]); the first one out of range is returned. NaN and
    /// infinities are left to [`Params::validate`]'s finiteness checks.
    pub fn validate_ranges(&self) -> Result<(), ParamError> {
        for r in RANGES {
            let v = (r.get)(self);
            if v.is_finite() && !r.contains(v) {
                let subnormal = if v > r.min && v < r.lowest() {
                    format!(
                        "; {v} is subnormal: the smallest accepted value is {}",
                        r.lowest()
                    )
                } else {
                    String::new()
                };
                return Err(ParamError::invalid(
                    r.field,
                    format!(
                        "must be in {}, got {v} ({}){subnormal}",
                        r.interval(),
                        r.reason
                    ),
                ));
            }
        }
        if !(1..=MAX_STRIPS).contains(&self.aero.strips) {
            return Err(ParamError::invalid(
                "aero.strips",
                format!(
                    "must be in [1, {MAX_STRIPS}], got {} (time and memory of each evaluation grow with the strip count)",
                    self.aero.strips
                ),
            ));
        }
        if let Some(cdf) = self.aero.friction_coefficient.filter(|c| c.is_finite()) {
            if !(0.0..=MAX_FRICTION_COEFFICIENT).contains(&cdf) {
                return Err(ParamError::invalid(
                    "aero.friction_coefficient",
                    format!("must be in [0, {MAX_FRICTION_COEFFICIENT}] when set, got {cdf} (skin friction of a plate is 0.001 to 0.1; the FMU's 0 selects the law 0.89/(log10 Re)^2.58)"),
                ));
            }
        }
        Ok(())
    }
}
