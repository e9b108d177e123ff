//! The SI unit catalogue the FMUs' variable tables use: each unit with its base-unit
//! exponents (and factor, for A.h), and the display units with their factors. A model lists
//! the units it uses, with the display units it offers, in [`Model::units`](crate::Model::units):
//! `units::RAD.with_display(&[display::DEG])`. The quantity names are those of the Modelica
//! Standard Library's SI types where it has one (FMI leaves them free).

use crate::variables::Unit;

/// Degrees per radian.
pub const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;
/// Revolutions per minute per rad/s.
pub const RPM_PER_RAD_S: f64 = 60.0 / std::f64::consts::TAU;

/// rad.
pub const RAD: Unit = Unit::si("rad", "Angle", [0, 0, 0, 0, 1]);
/// rad/s.
pub const RAD_PER_S: Unit = Unit::si("rad/s", "AngularVelocity", [0, 0, -1, 0, 1]);
/// rad/s2.
pub const RAD_PER_S2: Unit = Unit::si("rad/s2", "AngularAcceleration", [0, 0, -2, 0, 1]);
/// rad/m (a twist rate).
pub const RAD_PER_M: Unit = Unit::si("rad/m", "TwistRate", [0, -1, 0, 0, 1]);
/// Hz.
pub const HZ: Unit = Unit::si("Hz", "Frequency", [0, 0, -1, 0, 0]);
/// 1/s (a rate of a dimensionless quantity).
pub const PER_S: Unit = Unit::si("1/s", "Rate", [0, 0, -1, 0, 0]);
/// m.
pub const M: Unit = Unit::si("m", "Length", [0, 1, 0, 0, 0]);
/// m/s.
pub const M_PER_S: Unit = Unit::si("m/s", "Velocity", [0, 1, -1, 0, 0]);
/// m/s2.
pub const M_PER_S2: Unit = Unit::si("m/s2", "Acceleration", [0, 1, -2, 0, 0]);
/// m2/s (a kinematic viscosity).
pub const M2_PER_S: Unit = Unit::si("m2/s", "KinematicViscosity", [0, 2, -1, 0, 0]);
/// kg.
pub const KG: Unit = Unit::si("kg", "Mass", [1, 0, 0, 0, 0]);
/// kg/m3.
pub const KG_PER_M3: Unit = Unit::si("kg/m3", "Density", [1, -3, 0, 0, 0]);
/// kg.m2 (a moment of inertia).
pub const KG_M2: Unit = Unit::si("kg.m2", "MomentOfInertia", [1, 2, 0, 0, 0]);
/// N.
pub const N: Unit = Unit::si("N", "Force", [1, 1, -2, 0, 0]);
/// N/m (a spring stiffness).
pub const N_PER_M: Unit = Unit::si("N/m", "TranslationalSpringConstant", [1, 0, -2, 0, 0]);
/// N.m (a torque).
pub const N_M: Unit = Unit::si("N.m", "Torque", [1, 2, -2, 0, 0]);
/// N.m/rad (a torsion stiffness).
pub const N_M_PER_RAD: Unit = Unit::si("N.m/rad", "RotationalSpringConstant", [1, 2, -2, 0, -1]);
/// N.m/A (a torque constant).
pub const N_M_PER_A: Unit = Unit::si("N.m/A", "ElectricalTorqueConstant", [1, 2, -2, -1, 0]);
/// W.
pub const W: Unit = Unit::si("W", "Power", [1, 2, -3, 0, 0]);
/// J.
pub const J: Unit = Unit::si("J", "Energy", [1, 2, -2, 0, 0]);
/// A.
pub const A: Unit = Unit::si("A", "ElectricCurrent", [0, 0, 0, 1, 0]);
/// A.h = 3600 A.s (a battery capacity).
pub const A_H: Unit = Unit {
    factor: 3600.0,
    ..Unit::si("A.h", "ElectricCharge", [0, 0, 1, 1, 0])
};
/// V.
pub const V: Unit = Unit::si("V", "Voltage", [1, 2, -3, -1, 0]);
/// Ohm.
pub const OHM: Unit = Unit::si("Ohm", "Resistance", [1, 2, -3, -2, 0]);

/// Display units: (name, factor) with display value = factor * value.
pub mod display {
    use super::{DEG_PER_RAD, RPM_PER_RAD_S};

    /// deg of rad.
    pub const DEG: (&str, f64) = ("deg", DEG_PER_RAD);
    /// deg/s of rad/s.
    pub const DEG_PER_S: (&str, f64) = ("deg/s", DEG_PER_RAD);
    /// deg/s2 of rad/s2.
    pub const DEG_PER_S2: (&str, f64) = ("deg/s2", DEG_PER_RAD);
    /// deg/m of rad/m.
    pub const DEG_PER_M: (&str, f64) = ("deg/m", DEG_PER_RAD);
    /// rpm of rad/s.
    pub const RPM: (&str, f64) = ("rpm", RPM_PER_RAD_S);
    /// mm of m.
    pub const MM: (&str, f64) = ("mm", 1000.0);
    /// g of kg.
    pub const G: (&str, f64) = ("g", 1000.0);
    /// g.cm2 of kg.m2.
    pub const G_CM2: (&str, f64) = ("g.cm2", 1e7);
    /// mA.h of A.h.
    pub const MA_H: (&str, f64) = ("mA.h", 1000.0);
}

impl Unit {
    /// The unit with these display units.
    pub const fn with_display(self, display: &'static [(&'static str, f64)]) -> Self {
        Self { display, ..self }
    }
}
