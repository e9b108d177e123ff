//! THE variable table: the one source of truth for value references, names, units, start
//! values and get/set dispatch. modelDescription.xml, the GUID, the serialized FMU state and
//! the README's variable table are all generated from it.

use super::settings::Settings;
use crate::model::Snapshot;

/// `causality` of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Causality {
    /// Set by the host before initialisation.
    Parameter,
    /// Set by the host at any communication point.
    Input,
    /// Computed by the FMU.
    Output,
}

/// How a variable is read and written, which also fixes its type and causality.
#[derive(Clone, Copy)]
pub enum Access {
    /// A Real parameter, stored in [`Settings`].
    RealParameter {
        /// Reads it.
        get: fn(&Settings) -> f64,
        /// Writes it (any value; checked at fmi2ExitInitializationMode).
        set: fn(&mut Settings, f64),
    },
    /// An Integer parameter, stored in [`Settings`].
    IntegerParameter {
        /// Reads it.
        get: fn(&Settings) -> i32,
        /// Writes it; a value the type cannot hold is refused with a message.
        set: fn(&mut Settings, i32) -> Result<(), String>,
    },
    /// A Boolean parameter, stored in [`Settings`].
    BooleanParameter {
        /// Reads it.
        get: fn(&Settings) -> bool,
        /// Writes it.
        set: fn(&mut Settings, bool),
    },
    /// The Real input `crankTorque`.
    RealInput,
    /// A Real output read from the model's [`Snapshot`].
    RealOutput {
        /// Reads it.
        get: fn(&Snapshot) -> f64,
        /// Whether it depends directly on the input `crankTorque` (through the crank
        /// acceleration) in the torque-driven mode.
        feedthrough: bool,
        /// What its initial value depends on.
        initial: InitialDeps,
    },
}

/// The knowns an output's initial value depends on (ModelStructure/InitialUnknowns).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum InitialDeps {
    /// Only the named variables.
    Only(&'static [&'static str]),
    /// Every parameter and the input.
    AllKnowns,
}

/// The FMI base type of a variable.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum BaseType {
    /// fmi2Real.
    Real,
    /// fmi2Integer.
    Integer,
    /// fmi2Boolean.
    Boolean,
}

impl BaseType {
    /// The XML element name, as in "Real".
    pub fn name(self) -> &'static str {
        match self {
            BaseType::Real => "Real",
            BaseType::Integer => "Integer",
            BaseType::Boolean => "Boolean",
        }
    }
}

/// One scalar variable of the FMU.
#[derive(Clone, Copy)]
pub struct Variable {
    /// Value reference, numbered explicitly so that reordering never renumbers.
    pub vr: u32,
    /// Name (the contract of model-spec.md section 10).
    pub name: &'static str,
    /// One-line description.
    pub description: &'static str,
    /// Unit, one of [`UNITS`]; `None` for dimensionless.
    pub unit: Option<&'static str>,
    /// Display unit, one of the unit's display units.
    pub display_unit: Option<&'static str>,
    /// Read/write dispatch.
    pub access: Access,
}

impl Variable {
    /// The FMI base type.
    pub fn base_type(&self) -> BaseType {
        match self.access {
            Access::RealParameter { .. } | Access::RealInput | Access::RealOutput { .. } => {
                BaseType::Real
            }
            Access::IntegerParameter { .. } => BaseType::Integer,
            Access::BooleanParameter { .. } => BaseType::Boolean,
        }
    }

    /// The causality.
    pub fn causality(&self) -> Causality {
        match self.access {
            Access::RealParameter { .. }
            | Access::IntegerParameter { .. }
            | Access::BooleanParameter { .. } => Causality::Parameter,
            Access::RealInput => Causality::Input,
            Access::RealOutput { .. } => Causality::Output,
        }
    }

    /// `causality` attribute value.
    pub fn causality_name(&self) -> &'static str {
        match self.causality() {
            Causality::Parameter => "parameter",
            Causality::Input => "input",
            Causality::Output => "output",
        }
    }

    /// `variability` attribute value: parameters are fixed (the vehicle is built at
    /// fmi2ExitInitializationMode), inputs and outputs continuous.
    pub fn variability(&self) -> &'static str {
        match self.causality() {
            Causality::Parameter => "fixed",
            Causality::Input | Causality::Output => "continuous",
        }
    }

    /// `initial` attribute value (`None`: not allowed for inputs).
    pub fn initial(&self) -> Option<&'static str> {
        match self.causality() {
            Causality::Parameter => Some("exact"),
            Causality::Input => None,
            Causality::Output => Some("calculated"),
        }
    }

    /// The start value as XML text, taken from the defaults (`None` for outputs).
    pub fn start_text(&self) -> Option<String> {
        let s = Settings::default();
        match self.access {
            Access::RealParameter { get, .. } => Some(format_real(get(&s))),
            Access::IntegerParameter { get, .. } => Some(get(&s).to_string()),
            Access::BooleanParameter { get, .. } => Some(get(&s).to_string()),
            Access::RealInput => Some(format_real(super::settings::crank_torque_start())),
            Access::RealOutput { .. } => None,
        }
    }
}

/// Formats a Real so that it reads back bit-identically (Rust's shortest round-trip form).
pub fn format_real(v: f64) -> String {
    let s = format!("{v:?}");
    s.strip_suffix(".0").map(str::to_owned).unwrap_or(s)
}

/// A unit definition: SI base-unit exponents and display units.
#[derive(Debug, Clone, Copy)]
pub struct Unit {
    /// Name as used in `unit` attributes.
    pub name: &'static str,
    /// Exponents of kg, m, s, rad (the base units this model uses).
    pub kg: i32,
    /// Exponent of m.
    pub m: i32,
    /// Exponent of s.
    pub s: i32,
    /// Exponent of rad.
    pub rad: i32,
    /// Display units: (name, factor) with display = factor * value.
    pub display: &'static [(&'static str, f64)],
}

const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;
const RPM_PER_RAD_S: f64 = 60.0 / std::f64::consts::TAU;

/// Every unit used in [`VARIABLES`] (a test checks that no other is used).
pub static UNITS: &[Unit] = &[
    Unit {
        name: "rad",
        kg: 0,
        m: 0,
        s: 0,
        rad: 1,
        display: &[("deg", DEG_PER_RAD)],
    },
    Unit {
        name: "rad/s",
        kg: 0,
        m: 0,
        s: -1,
        rad: 1,
        display: &[("rpm", RPM_PER_RAD_S), ("deg/s", DEG_PER_RAD)],
    },
    Unit {
        name: "rad/s2",
        kg: 0,
        m: 0,
        s: -2,
        rad: 1,
        display: &[("deg/s2", DEG_PER_RAD)],
    },
    Unit {
        name: "rad/m",
        kg: 0,
        m: -1,
        s: 0,
        rad: 1,
        display: &[("deg/m", DEG_PER_RAD)],
    },
    Unit {
        name: "Hz",
        kg: 0,
        m: 0,
        s: -1,
        rad: 0,
        display: &[],
    },
    Unit {
        name: "m",
        kg: 0,
        m: 1,
        s: 0,
        rad: 0,
        display: &[("mm", 1000.0)],
    },
    Unit {
        name: "m/s",
        kg: 0,
        m: 1,
        s: -1,
        rad: 0,
        display: &[],
    },
    Unit {
        name: "m/s2",
        kg: 0,
        m: 1,
        s: -2,
        rad: 0,
        display: &[],
    },
    Unit {
        name: "m2/s",
        kg: 0,
        m: 2,
        s: -1,
        rad: 0,
        display: &[],
    },
    Unit {
        name: "kg",
        kg: 1,
        m: 0,
        s: 0,
        rad: 0,
        display: &[("g", 1000.0)],
    },
    Unit {
        name: "kg/m3",
        kg: 1,
        m: -3,
        s: 0,
        rad: 0,
        display: &[],
    },
    Unit {
        name: "kg.m2",
        kg: 1,
        m: 2,
        s: 0,
        rad: 0,
        display: &[],
    },
    Unit {
        name: "N",
        kg: 1,
        m: 1,
        s: -2,
        rad: 0,
        display: &[],
    },
    Unit {
        name: "N/m",
        kg: 1,
        m: 0,
        s: -2,
        rad: 0,
        display: &[],
    },
    Unit {
        name: "N.m",
        kg: 1,
        m: 2,
        s: -2,
        rad: 0,
        display: &[],
    },
    Unit {
        name: "W",
        kg: 1,
        m: 2,
        s: -3,
        rad: 0,
        display: &[],
    },
    Unit {
        name: "J",
        kg: 1,
        m: 2,
        s: -2,
        rad: 0,
        display: &[],
    },
];

macro_rules! real_param {
    ($vr:expr, $name:expr, $unit:expr, $disp:expr, $desc:expr, $($field:ident).+) => {
        Variable {
            vr: $vr,
            name: $name,
            description: $desc,
            unit: $unit,
            display_unit: $disp,
            access: Access::RealParameter { get: |s| s.$($field).+, set: |s, v| s.$($field).+ = v },
        }
    };
}

macro_rules! output {
    ($vr:expr, $name:expr, $unit:expr, $disp:expr, $desc:expr, $feed:expr, $init:expr, $($field:ident).+) => {
        Variable {
            vr: $vr,
            name: $name,
            description: $desc,
            unit: $unit,
            display_unit: $disp,
            access: Access::RealOutput { get: |s| s.$($field).+, feedthrough: $feed, initial: $init },
        }
    };
}

const M: Option<&str> = Some("m");
const KG: Option<&str> = Some("kg");
const RAD: Option<&str> = Some("rad");
const DEG: Option<&str> = Some("deg");
const NONE: Option<&str> = None;
const ANGLE_DEPS: InitialDeps = InitialDeps::AllKnowns;

/// The value reference of the input `crankTorque`.
pub const VR_CRANK_TORQUE: u32 = 40;

/// Every variable, in modelDescription.xml order.
pub static VARIABLES: &[Variable] = &[
    Variable {
        vr: 200,
        name: "prescribedSpeed",
        description: "true: crank turns at 2*pi*flappingFrequency from crankAngleStart and loadTorque is the required motor torque; false: crank driven by crankTorque",
        unit: None,
        display_unit: None,
        access: Access::BooleanParameter { get: |s| s.prescribed_speed, set: |s, v| s.prescribed_speed = v },
    },
    real_param!(0, "flappingFrequency", Some("Hz"), NONE, "Crank (flapping) frequency f of the prescribed-speed drive", params.drive.frequency),
    real_param!(1, "crankLength", M, NONE, "Crank length l1", params.geometry.crank_length),
    real_param!(2, "couplerLength", M, NONE, "Coupler length l2", params.geometry.coupler_length),
    real_param!(3, "rockerLength", M, NONE, "Rocker length l3 (pivot C to joint B)", params.geometry.rocker_length),
    real_param!(4, "wingLength", M, NONE, "Wing semi-span l4", params.geometry.wing_length),
    real_param!(5, "pivotX", M, NONE, "Lateral offset dx of the right rocker pivot C_R = (dx, dy)", params.geometry.pivot_x),
    real_param!(6, "pivotY", M, NONE, "Vertical offset dy of the rocker pivots", params.geometry.pivot_y),
    real_param!(7, "crankMass", KG, NONE, "Crank mass m1", params.masses.crank),
    real_param!(8, "couplerMass", KG, NONE, "Coupler mass m2, each side", params.masses.coupler),
    real_param!(9, "rockerMass", KG, NONE, "Rocker mass m3, each side", params.masses.rocker),
    real_param!(10, "wingMass", KG, NONE, "Wing mass m4, each side", params.masses.wing),
    real_param!(11, "driveInertia", Some("kg.m2"), NONE, "Motor rotor and gearbox inertia reflected to the crank J_drive", params.drive.inertia),
    real_param!(12, "wingChord", M, NONE, "Wing chord c", params.aero.chord),
    real_param!(13, "flightSpeed", Some("m/s"), NONE, "Flight speed U", params.flight.speed),
    real_param!(14, "airDensity", Some("kg/m3"), NONE, "Air density rho", params.flight.air_density),
    real_param!(15, "flappingAxisAngle", RAD, DEG, "Pitch of the flapping axis to the stream theta_a", params.flight.axis_angle),
    real_param!(16, "twistRate", Some("rad/m"), Some("deg/m"), "Feathering twist rate beta0: theta_d = -beta0*y*cos(crankAngle)", params.aero.twist_rate),
    Variable {
        vr: 100,
        name: "strips",
        description: "Number of aerodynamic strips per wing N",
        unit: None,
        display_unit: None,
        access: Access::IntegerParameter {
            get: |s| i32::try_from(s.params.aero.strips).unwrap_or(i32::MAX),
            set: |s, v| {
                s.params.aero.strips = u32::try_from(v).map_err(|_| format!("strips must be >= 1, got {v}"))?;
                Ok(())
            },
        },
    },
    real_param!(17, "suctionEfficiency", NONE, NONE, "Leading-edge suction efficiency eta_s", params.aero.suction_efficiency),
    real_param!(18, "springStiffness", Some("N/m"), NONE, "Spring stiffness ks (0: no springs)", params.spring.stiffness),
    real_param!(19, "springFreeLength", M, NONE, "Spring free length l0", params.spring.free_length),
    real_param!(20, "springAttachment", M, NONE, "Spring attachment distance r along the wing from the pivot", params.spring.attachment),
    real_param!(21, "crankAngleStart", RAD, DEG, "Crank angle at the start time", crank_angle_start),
    real_param!(22, "crankSpeedStart", Some("rad/s"), Some("rpm"), "Crank speed at the start time in the torque-driven mode (default 2*pi*f of the default parameters)", crank_speed_start),
    real_param!(23, "zeroLiftAngle", RAD, DEG, "Zero-lift angle alpha0 of the section (camber)", params.aero.zero_lift_angle),
    real_param!(24, "meanPitch", RAD, DEG, "Mean pitch of the chord to the flapping axis theta_w", params.aero.mean_pitch),
    real_param!(25, "crossFlowDrag", NONE, NONE, "Post-stall cross-flow drag coefficient Cdcf", params.aero.cross_flow_drag),
    real_param!(26, "stallAngleMin", RAD, DEG, "Lower stall limit of the leading-edge angle of attack", params.aero.stall_angle_min),
    real_param!(27, "stallAngleMax", RAD, DEG, "Upper stall limit of the leading-edge angle of attack", params.aero.stall_angle_max),
    real_param!(28, "separatedApparentMass", NONE, NONE, "Factor on the apparent-mass force in separated flow", params.aero.separated_apparent_mass),
    real_param!(29, "gravity", Some("m/s2"), NONE, "Gravitational acceleration g", params.flight.gravity),
    real_param!(30, "kinematicViscosity", Some("m2/s"), NONE, "Kinematic viscosity of air nu (skin-friction Reynolds number)", params.flight.kinematic_viscosity),
    Variable {
        vr: 31,
        name: "frictionCoefficient",
        description: "Skin-friction drag coefficient Cdf; 0 or negative: computed as 0.89/(log10 Re)^2.58",
        unit: None,
        display_unit: None,
        access: Access::RealParameter {
            get: |s| s.params.aero.friction_coefficient.unwrap_or(0.0),
            set: |s, v| s.params.aero.friction_coefficient = if v > 0.0 || v.is_nan() { Some(v) } else { None },
        },
    },
    Variable {
        vr: VR_CRANK_TORQUE,
        name: "crankTorque",
        description: "Motor torque applied to the crank (torque-driven mode; ignored when prescribedSpeed); start: the constant-speed mean load torque of the defaults",
        unit: Some("N.m"),
        display_unit: None,
        access: Access::RealInput,
    },
    output!(50, "crankAngle", RAD, DEG, "Crank angle t1, continuous (not wrapped to one turn)", false, InitialDeps::Only(&["crankAngleStart"]), crank_angle),
    output!(51, "crankSpeed", Some("rad/s"), Some("rpm"), "Crank speed", false, InitialDeps::Only(&["prescribedSpeed", "flappingFrequency", "crankSpeedStart"]), crank_speed),
    output!(52, "crankAcceleration", Some("rad/s2"), NONE, "Crank acceleration", true, InitialDeps::AllKnowns, crank_acceleration),
    output!(53, "couplerAngleRight", RAD, DEG, "Right coupler angle t2", false, ANGLE_DEPS, coupler_angle_right),
    output!(54, "rockerAngleRight", RAD, DEG, "Right rocker angle t3", false, ANGLE_DEPS, rocker_angle_right),
    output!(55, "couplerAngleLeft", RAD, DEG, "Left coupler angle t4", false, ANGLE_DEPS, coupler_angle_left),
    output!(56, "rockerAngleLeft", RAD, DEG, "Left rocker angle t5", false, ANGLE_DEPS, rocker_angle_left),
    output!(57, "flapAngleRight", RAD, DEG, "Right flap angle phi_R (tip up positive)", false, ANGLE_DEPS, flap_angle_right),
    output!(58, "flapAngleLeft", RAD, DEG, "Left flap angle phi_L (tip up positive)", false, ANGLE_DEPS, flap_angle_left),
    output!(59, "lift", Some("N"), NONE, "Total lift of both wings", true, InitialDeps::AllKnowns, lift),
    output!(60, "thrust", Some("N"), NONE, "Total thrust of both wings", true, InitialDeps::AllKnowns, thrust),
    output!(61, "liftRight", Some("N"), NONE, "Lift of the right wing", true, InitialDeps::AllKnowns, lift_right),
    output!(62, "liftLeft", Some("N"), NONE, "Lift of the left wing", true, InitialDeps::AllKnowns, lift_left),
    output!(63, "thrustRight", Some("N"), NONE, "Thrust of the right wing", true, InitialDeps::AllKnowns, thrust_right),
    output!(64, "thrustLeft", Some("N"), NONE, "Thrust of the left wing", true, InitialDeps::AllKnowns, thrust_left),
    output!(65, "aeroTorque", Some("N.m"), NONE, "Aerodynamic load torque at the crank", true, InitialDeps::AllKnowns, load.aero),
    output!(66, "springTorque", Some("N.m"), NONE, "Spring load torque at the crank", false, InitialDeps::AllKnowns, load.spring),
    output!(67, "inertiaTorque", Some("N.m"), NONE, "Inertia load torque at the crank (D + J_drive)*t1dd + C*t1d^2", true, InitialDeps::AllKnowns, load.inertia),
    output!(68, "gravityTorque", Some("N.m"), NONE, "Gravity load torque at the crank", false, InitialDeps::AllKnowns, load.gravity),
    output!(69, "loadTorque", Some("N.m"), NONE, "Total load torque the motor must supply at the crank (equals crankTorque when torque-driven)", true, InitialDeps::AllKnowns, load.total),
    output!(70, "crankPower", Some("W"), NONE, "Power delivered at the crank, loadTorque*crankSpeed", true, InitialDeps::AllKnowns, crank_power),
    output!(71, "aeroPower", Some("W"), NONE, "Power the flapping wings deliver to the air", true, InitialDeps::AllKnowns, aero_power),
    output!(72, "kineticEnergy", Some("J"), NONE, "Kinetic energy of links and drive", false, InitialDeps::AllKnowns, kinetic_energy),
    output!(73, "potentialEnergy", Some("J"), NONE, "Gravity potential energy (zero at O) plus spring energy", false, InitialDeps::AllKnowns, potential_energy),
];

/// The variable with this base type and value reference.
pub fn find(base: BaseType, vr: u32) -> Option<&'static Variable> {
    VARIABLES
        .iter()
        .find(|v| v.vr == vr && v.base_type() == base)
}

/// The variable with this name.
pub fn by_name(name: &str) -> Option<&'static Variable> {
    VARIABLES.iter().find(|v| v.name == name)
}

/// The 1-based index of a variable in ModelVariables.
pub fn index_of(name: &str) -> Option<usize> {
    VARIABLES.iter().position(|v| v.name == name).map(|i| i + 1)
}

/// The value references of a base type as compact ranges, e.g. "0..=31, 40, 50..=73".
pub fn vr_ranges(base: BaseType) -> String {
    let mut vrs: Vec<u32> = VARIABLES
        .iter()
        .filter(|v| v.base_type() == base)
        .map(|v| v.vr)
        .collect();
    vrs.sort_unstable();
    let mut parts = Vec::new();
    let mut i = 0;
    while i < vrs.len() {
        let mut j = i;
        while j + 1 < vrs.len() && vrs[j + 1] == vrs[j] + 1 {
            j += 1;
        }
        parts.push(if j == i {
            vrs[i].to_string()
        } else {
            format!("{}..={}", vrs[i], vrs[j])
        });
        i = j + 1;
    }
    if parts.is_empty() {
        "none".to_owned()
    } else {
        parts.join(", ")
    }
}

/// Canonical text of the table (everything that defines the FMU's interface), hashed into
/// the GUID.
pub fn canonical_text() -> String {
    let mut t = String::from("FlappingWing FMI 2.0 co-simulation\n");
    for v in VARIABLES {
        t.push_str(&format!(
            "{}|{}|{}|{}|{}|{}|{}|{}|{}\n",
            v.vr,
            v.name,
            v.base_type().name(),
            v.causality_name(),
            v.variability(),
            v.initial().unwrap_or("-"),
            v.unit.unwrap_or("-"),
            v.display_unit.unwrap_or("-"),
            v.start_text().unwrap_or_else(|| "-".into()),
        ));
    }
    t
}

/// FNV-1a, 128 bits.
pub fn fnv1a_128(bytes: &[u8]) -> u128 {
    const OFFSET: u128 = 0x6c62272e07bb014262b821756295c58d;
    const PRIME: u128 = 0x0000000001000000000000000000013B;
    bytes
        .iter()
        .fold(OFFSET, |h, &b| (h ^ u128::from(b)).wrapping_mul(PRIME))
}

/// The GUID, `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`, a hash of [`canonical_text`].
pub fn guid() -> String {
    let h = format!("{:032x}", fnv1a_128(canonical_text().as_bytes()));
    format!(
        "{{{}-{}-{}-{}-{}}}",
        &h[0..8],
        &h[8..12],
        &h[12..16],
        &h[16..20],
        &h[20..32]
    )
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::collections::HashSet;

    #[test]
    fn names_and_value_references_are_unique() {
        let names: HashSet<_> = VARIABLES.iter().map(|v| v.name).collect();
        assert_eq!(names.len(), VARIABLES.len());
        let vrs: HashSet<_> = VARIABLES.iter().map(|v| v.vr).collect();
        assert_eq!(
            vrs.len(),
            VARIABLES.len(),
            "value references are unique across types too"
        );
    }

    #[test]
    fn every_unit_and_display_unit_is_defined() {
        for v in VARIABLES {
            if let Some(u) = v.unit {
                let unit = UNITS
                    .iter()
                    .find(|x| x.name == u)
                    .unwrap_or_else(|| panic!("{}: unit {u}", v.name));
                if let Some(d) = v.display_unit {
                    assert!(
                        unit.display.iter().any(|(n, _)| *n == d),
                        "{}: display unit {d}",
                        v.name
                    );
                }
            } else {
                assert!(v.display_unit.is_none());
            }
        }
    }

    #[test]
    fn initial_dependencies_name_parameters_or_inputs() {
        for v in VARIABLES {
            if let Access::RealOutput {
                initial: InitialDeps::Only(names),
                ..
            } = v.access
            {
                for n in names {
                    let d =
                        by_name(n).unwrap_or_else(|| panic!("{}: unknown dependency {n}", v.name));
                    assert_ne!(d.causality(), Causality::Output);
                }
            }
        }
    }

    #[test]
    fn setters_and_getters_round_trip() {
        let mut s = Settings::default();
        for (i, v) in VARIABLES.iter().enumerate() {
            match v.access {
                Access::RealParameter { get, set } => {
                    let x = 0.5 + i as f64;
                    set(&mut s, x);
                    assert_eq!(get(&s), x, "{}", v.name);
                }
                Access::IntegerParameter { get, set } => {
                    set(&mut s, 7).unwrap();
                    assert_eq!(get(&s), 7);
                    assert!(set(&mut s, -1).is_err());
                }
                Access::BooleanParameter { get, set } => {
                    set(&mut s, true);
                    assert!(get(&s));
                }
                _ => {}
            }
        }
    }

    #[test]
    fn starts_come_from_the_defaults() {
        let p = crate::model::Params::default();
        assert_eq!(
            by_name("wingChord").unwrap().start_text(),
            Some(format_real(p.aero.chord))
        );
        assert_eq!(
            by_name("strips").unwrap().start_text(),
            Some(p.aero.strips.to_string())
        );
        assert_eq!(
            by_name("prescribedSpeed").unwrap().start_text().as_deref(),
            Some("false")
        );
        assert_eq!(by_name("lift").unwrap().start_text(), None);
    }

    #[test]
    fn guid_is_stable_and_well_formed() {
        let g = guid();
        assert_eq!(g.len(), 38);
        assert!(g.starts_with('{') && g.ends_with('}'));
        assert_eq!(g, guid());
    }

    #[test]
    fn ranges_are_compact() {
        assert_eq!(vr_ranges(BaseType::Integer), "100");
        assert!(vr_ranges(BaseType::Real).starts_with("0..=31, 40, 50..="));
    }
}
