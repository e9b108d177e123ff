//! Validation of a parameter set: every condition names its field and the values it saw.

use super::error::ParamError;
use super::params::{Params, WingMount};

fn finite_positive(field: &str, v: f64) -> Result<(), ParamError> {
    if !v.is_finite() {
        return Err(ParamError::invalid(
            field,
            format!("must be finite, got {v}"),
        ));
    }
    if v <= 0.0 {
        return Err(ParamError::invalid(field, format!("must be > 0, got {v}")));
    }
    Ok(())
}

fn finite_non_negative(field: &str, v: f64) -> Result<(), ParamError> {
    if !v.is_finite() {
        return Err(ParamError::invalid(
            field,
            format!("must be finite, got {v}"),
        ));
    }
    if v < 0.0 {
        return Err(ParamError::invalid(field, format!("must be >= 0, got {v}")));
    }
    Ok(())
}

fn finite(field: &str, v: f64) -> Result<(), ParamError> {
    if v.is_finite() {
        Ok(())
    } else {
        Err(ParamError::invalid(
            field,
            format!("must be finite, got {v}"),
        ))
    }
}

impl Params {
    /// Checks the parameter set; the first violated condition is returned.
    ///
    /// Beyond signs and finiteness, both loops must close at every crank angle,
    /// |OC| + l1 < l2 + l3 and ||OC| - l1| > |l2 - l3| (strict, so no dead-centre lock), and the
    /// crank must be the strictly shortest link: a Grashof crank-rocker.
    pub fn validate(&self) -> Result<(), ParamError> {
        // The ranges first (the finite values; NaN and infinities are named as such below),
        // so that a value outside its published range is refused for its range, not for a
        // relation it breaks with another parameter.
        self.validate_ranges()?;
        let g = &self.geometry;
        finite_positive("geometry.crank_length", g.crank_length)?;
        finite_positive("geometry.coupler_length", g.coupler_length)?;
        finite_positive("geometry.rocker_length", g.rocker_length)?;
        finite_positive("geometry.wing_length", g.wing_length)?;
        finite("geometry.pivot_x", g.pivot_x)?;
        finite("geometry.pivot_y", g.pivot_y)?;
        if let WingMount::Angle(a) = g.mount {
            finite("geometry.mount", a)?;
        }
        let m = &self.masses;
        finite_positive("masses.crank", m.crank)?;
        finite_positive("masses.coupler", m.coupler)?;
        finite_positive("masses.rocker", m.rocker)?;
        finite_positive("masses.wing", m.wing)?;
        let f = &self.flight;
        finite_positive("flight.speed", f.speed)?;
        // rho = 0 is a vacuum: the aerodynamics vanish (used for energy checks).
        finite_non_negative("flight.air_density", f.air_density)?;
        finite("flight.axis_angle", f.axis_angle)?;
        if f.axis_angle.abs() >= std::f64::consts::FRAC_PI_2 {
            return Err(ParamError::invalid(
                "flight.axis_angle",
                format!("must satisfy |theta_a| < pi/2, got {}", f.axis_angle),
            ));
        }
        finite_non_negative("flight.gravity", f.gravity)?;
        finite_positive("flight.kinematic_viscosity", f.kinematic_viscosity)?;
        let a = &self.aero;
        finite_positive("aero.chord", a.chord)?;
        finite("aero.twist_rate", a.twist_rate)?;
        if a.strips < 1 {
            return Err(ParamError::invalid(
                "aero.strips",
                format!("must be >= 1, got {}", a.strips),
            ));
        }
        finite_non_negative("aero.suction_efficiency", a.suction_efficiency)?;
        finite("aero.zero_lift_angle", a.zero_lift_angle)?;
        finite("aero.mean_pitch", a.mean_pitch)?;
        finite_non_negative("aero.cross_flow_drag", a.cross_flow_drag)?;
        finite("aero.stall_angle_min", a.stall_angle_min)?;
        finite("aero.stall_angle_max", a.stall_angle_max)?;
        if a.stall_angle_min >= a.stall_angle_max {
            return Err(ParamError::invalid(
                "aero.stall_angle_min",
                format!(
                    "must be < aero.stall_angle_max, got {} >= {}",
                    a.stall_angle_min, a.stall_angle_max
                ),
            ));
        }
        finite_non_negative("aero.separated_apparent_mass", a.separated_apparent_mass)?;
        if let Some(cdf) = a.friction_coefficient {
            finite_non_negative("aero.friction_coefficient", cdf)?;
        } else {
            let re = f.speed * a.chord / f.kinematic_viscosity;
            if re <= 10.0 {
                return Err(ParamError::invalid(
                    "aero.friction_coefficient",
                    format!("Re = U c / nu = {re} is too small for the skin-friction law 0.89/(log10 Re)^2.58 (needs Re > 10); set the coefficient explicitly"),
                ));
            }
        }
        let s = &self.spring;
        finite_non_negative("spring.stiffness", s.stiffness)?;
        finite_positive("spring.free_length", s.free_length)?;
        finite_non_negative("spring.attachment", s.attachment)?;
        self.validate_torsion()?;
        let d = &self.drive;
        finite_positive("drive.frequency", d.frequency)?;
        finite_non_negative("drive.inertia", d.inertia)?;
        self.validate_linkage()
    }

    fn validate_torsion(&self) -> Result<(), ParamError> {
        let t = &self.torsion;
        finite_non_negative("torsion.stiffness", t.stiffness)?;
        finite("torsion.neutral_right", t.neutral_right)?;
        finite("torsion.neutral_left", t.neutral_left)
    }

    fn validate_linkage(&self) -> Result<(), ParamError> {
        let g = &self.geometry;
        let (l1, l2, l3) = (g.crank_length, g.coupler_length, g.rocker_length);
        let l0 = libm::hypot(g.pivot_x, g.pivot_y);
        if l0 + l1 >= l2 + l3 {
            return Err(ParamError::invalid(
                "geometry",
                format!(
                    "the loop cannot close at t1 = atan2(-dy, -dx): |OC| + l1 = {} m must be < l2 + l3 = {} m",
                    l0 + l1,
                    l2 + l3
                ),
            ));
        }
        if (l0 - l1).abs() <= (l2 - l3).abs() {
            return Err(ParamError::invalid(
                "geometry",
                format!(
                    "the loop cannot close near t1 = atan2(dy, dx): ||OC| - l1| = {} m must be > |l2 - l3| = {} m",
                    (l0 - l1).abs(),
                    (l2 - l3).abs()
                ),
            ));
        }
        // The loop closes at every crank angle, so the crank turns fully; with the crank the
        // strictly shortest link this is exactly a Grashof crank-rocker (s + l < p + q follows).
        if l1 >= l2.min(l3).min(l0) {
            return Err(ParamError::invalid(
                "geometry.crank_length",
                format!(
                    "not a Grashof crank-rocker: the crank must be the strictly shortest link, got l1 = {l1} m, l2 = {l2} m, l3 = {l3} m, |OC| = {l0} m"
                ),
            ));
        }
        Ok(())
    }
}
