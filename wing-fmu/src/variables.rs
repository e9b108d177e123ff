//! THE variable table of the FlappingWing FMU: the one source of truth for value
//! references, names, units, start values, dependencies and get/set dispatch.
//! modelDescription.xml, the GUID, the serialized FMU state and the README's variable table
//! are all generated from it (by the generic layer in `fmi2-slave`).

use super::settings::{crank_torque_start, Settings};
use super::VehicleOutputs;
use fmi2_slave::variables::{Access, InitialDeps, Table, Unit};
use fmi2_slave::{derivative, real_param};

/// A variable of this FMU.
pub type Variable = fmi2_slave::variables::Variable<Settings, VehicleOutputs>;

const DEG_PER_RAD: f64 = 180.0 / std::f64::consts::PI;
const RPM_PER_RAD_S: f64 = 60.0 / std::f64::consts::TAU;

/// Every unit used in [`VARIABLES`] (a test checks that no other is used).
pub static UNITS: &[Unit] = &[
    Unit {
        display: &[("deg", DEG_PER_RAD)],
        ..Unit::si("rad", 0, 0, 0, 0, 1)
    },
    Unit {
        display: &[("rpm", RPM_PER_RAD_S), ("deg/s", DEG_PER_RAD)],
        ..Unit::si("rad/s", 0, 0, -1, 0, 1)
    },
    Unit {
        display: &[("deg/s2", DEG_PER_RAD)],
        ..Unit::si("rad/s2", 0, 0, -2, 0, 1)
    },
    Unit {
        display: &[("deg/m", DEG_PER_RAD)],
        ..Unit::si("rad/m", 0, -1, 0, 0, 1)
    },
    Unit::si("Hz", 0, 0, -1, 0, 0),
    Unit {
        display: &[("mm", 1000.0)],
        ..Unit::si("m", 0, 1, 0, 0, 0)
    },
    Unit::si("m/s", 0, 1, -1, 0, 0),
    Unit::si("m/s2", 0, 1, -2, 0, 0),
    Unit::si("m2/s", 0, 2, -1, 0, 0),
    Unit {
        display: &[("g", 1000.0)],
        ..Unit::si("kg", 1, 0, 0, 0, 0)
    },
    Unit::si("kg/m3", 1, -3, 0, 0, 0),
    Unit::si("kg.m2", 1, 2, 0, 0, 0),
    Unit::si("N", 1, 1, -2, 0, 0),
    Unit::si("N/m", 1, 0, -2, 0, 0),
    Unit::si("N.m", 1, 2, -2, 0, 0),
    Unit::si("N.m/rad", 1, 2, -2, 0, -1),
    Unit::si("W", 1, 2, -3, 0, 0),
    Unit::si("J", 1, 2, -2, 0, 0),
];

macro_rules! output {
    ($vr:expr, $name:expr, $unit:expr, $disp:expr, $desc:expr, $deps:expr, $init:expr, $($field:ident).+) => {
        Variable {
            vr: $vr,
            name: $name,
            description: $desc,
            unit: $unit,
            display_unit: $disp,
            access: Access::RealOutput { get: |o| o.$($field).+, depends: $deps, initial: $init },
        }
    };
}

const M: Option<&str> = Some("m");
const KG: Option<&str> = Some("kg");
const RAD: Option<&str> = Some("rad");
const DEG: Option<&str> = Some("deg");
const NONE: Option<&str> = None;
const ANGLE_DEPS: InitialDeps = InitialDeps::AllKnowns;
/// Depends on the crank angle only (kinematics, gravity, springs).
const ANGLE: &[&str] = &["crankAngle"];
/// Depends on the crank angle and speed (kinetic energy).
const MOTION: &[&str] = &["crankAngle", "crankSpeed"];
/// Depends on the crank state and, through the crank acceleration, on the input.
const DRIVEN: &[&str] = &["crankAngle", "crankSpeed", "crankTorque"];

/// The value reference of the input `crankTorque`.
pub const VR_CRANK_TORQUE: u32 = 40;

/// Every variable, in modelDescription.xml order. The continuous states are crankAngle,
/// crankSpeed, crankWork and aeroWork, in the order of their `der(...)` entries.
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
    real_param!(32, "torsionStiffness", Some("N.m/rad"), NONE, "Torsion spring stiffness kt at each rocker pivot: torque -kt*(phi - phi0) on the wing (0: no torsion springs)", params.torsion.stiffness),
    real_param!(33, "torsionNeutralRight", RAD, DEG, "Neutral flap angle phi0 of the right wing's torsion spring", params.torsion.neutral_right),
    real_param!(34, "torsionNeutralLeft", RAD, DEG, "Neutral flap angle phi0 of the left wing's torsion spring", params.torsion.neutral_left),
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
        access: Access::RealInput { start: crank_torque_start },
    },
    output!(50, "crankAngle", RAD, DEG, "Crank angle t1, continuous (not wrapped to one turn)", ANGLE, InitialDeps::Only(&["crankAngleStart"]), snap.crank_angle),
    output!(51, "crankSpeed", Some("rad/s"), Some("rpm"), "Crank speed", &["crankSpeed"], InitialDeps::Only(&["prescribedSpeed", "flappingFrequency", "crankSpeedStart"]), snap.crank_speed),
    output!(52, "crankAcceleration", Some("rad/s2"), NONE, "Crank acceleration", DRIVEN, InitialDeps::AllKnowns, snap.crank_acceleration),
    output!(53, "couplerAngleRight", RAD, DEG, "Right coupler angle t2", ANGLE, ANGLE_DEPS, snap.coupler_angle_right),
    output!(54, "rockerAngleRight", RAD, DEG, "Right rocker angle t3", ANGLE, ANGLE_DEPS, snap.rocker_angle_right),
    output!(55, "couplerAngleLeft", RAD, DEG, "Left coupler angle t4", ANGLE, ANGLE_DEPS, snap.coupler_angle_left),
    output!(56, "rockerAngleLeft", RAD, DEG, "Left rocker angle t5", ANGLE, ANGLE_DEPS, snap.rocker_angle_left),
    output!(57, "flapAngleRight", RAD, DEG, "Right flap angle phi_R (tip up positive)", ANGLE, ANGLE_DEPS, snap.flap_angle_right),
    output!(58, "flapAngleLeft", RAD, DEG, "Left flap angle phi_L (tip up positive)", ANGLE, ANGLE_DEPS, snap.flap_angle_left),
    output!(59, "lift", Some("N"), NONE, "Total lift of both wings", DRIVEN, InitialDeps::AllKnowns, snap.lift),
    output!(60, "thrust", Some("N"), NONE, "Total thrust of both wings", DRIVEN, InitialDeps::AllKnowns, snap.thrust),
    output!(61, "liftRight", Some("N"), NONE, "Lift of the right wing", DRIVEN, InitialDeps::AllKnowns, snap.lift_right),
    output!(62, "liftLeft", Some("N"), NONE, "Lift of the left wing", DRIVEN, InitialDeps::AllKnowns, snap.lift_left),
    output!(63, "thrustRight", Some("N"), NONE, "Thrust of the right wing", DRIVEN, InitialDeps::AllKnowns, snap.thrust_right),
    output!(64, "thrustLeft", Some("N"), NONE, "Thrust of the left wing", DRIVEN, InitialDeps::AllKnowns, snap.thrust_left),
    output!(65, "aeroTorque", Some("N.m"), NONE, "Aerodynamic load torque at the crank", DRIVEN, InitialDeps::AllKnowns, snap.load.aero),
    output!(66, "springTorque", Some("N.m"), NONE, "Load torque of the tension and torsion springs at the crank", ANGLE, InitialDeps::AllKnowns, snap.load.spring),
    output!(67, "inertiaTorque", Some("N.m"), NONE, "Inertia load torque at the crank (D + J_drive)*t1dd + C*t1d^2", DRIVEN, InitialDeps::AllKnowns, snap.load.inertia),
    output!(68, "gravityTorque", Some("N.m"), NONE, "Gravity load torque at the crank", ANGLE, InitialDeps::AllKnowns, snap.load.gravity),
    output!(69, "loadTorque", Some("N.m"), NONE, "Total load torque the motor must supply at the crank (equals crankTorque when torque-driven)", DRIVEN, InitialDeps::AllKnowns, snap.load.total),
    output!(70, "crankPower", Some("W"), NONE, "Power delivered at the crank, loadTorque*crankSpeed", DRIVEN, InitialDeps::AllKnowns, snap.crank_power),
    output!(71, "aeroPower", Some("W"), NONE, "Power the flapping wings deliver to the air", DRIVEN, InitialDeps::AllKnowns, snap.aero_power),
    output!(72, "kineticEnergy", Some("J"), NONE, "Kinetic energy of links and drive", MOTION, InitialDeps::AllKnowns, snap.kinetic_energy),
    output!(73, "potentialEnergy", Some("J"), NONE, "Gravity potential energy (zero at O) plus tension and torsion spring energy", ANGLE, InitialDeps::AllKnowns, snap.potential_energy),
    output!(74, "crankWork", Some("J"), NONE, "Work done at the crank since the start, integral of crankTorque*crankSpeed (prescribed speed: loadTorque*crankSpeed)", &["crankWork"], InitialDeps::Only(&[]), crank_work),
    output!(75, "aeroWork", Some("J"), NONE, "Work done on the air since the start, integral of aeroPower", &["aeroWork"], InitialDeps::Only(&[]), aero_work),
    derivative!(80, "crankAngle", Some("rad/s"), "Derivative of crankAngle: crankSpeed (prescribed speed: 2*pi*flappingFrequency)", &["crankSpeed"], 0),
    derivative!(81, "crankSpeed", Some("rad/s2"), "Derivative of crankSpeed: crankAcceleration (prescribed speed: 0)", DRIVEN, 1),
    derivative!(82, "crankWork", Some("W"), "Derivative of crankWork: crankTorque*crankSpeed (prescribed speed: crankPower)", DRIVEN, 2),
    derivative!(83, "aeroWork", Some("W"), "Derivative of aeroWork: aeroPower", DRIVEN, 3),
];

/// The table with its lookups.
pub fn table() -> Table<Settings, VehicleOutputs> {
    Table(VARIABLES)
}

/// The variable with this name.
pub fn by_name(name: &str) -> Option<&'static Variable> {
    table().by_name(name)
}

/// The GUID of this FMU (a hash of the table).
pub fn guid() -> String {
    fmi2_slave::guid::<super::VehicleFmu>()
}

#[cfg(test)]
mod tests {
    use super::*;

    // The table's consistency, units, states, setters, GUID and ranges are shared checks
    // (tests/fmi2.rs).

    #[test]
    fn starts_come_from_the_defaults() {
        let p = flapping_wing::model::Params::default();
        assert_eq!(
            by_name("wingChord").unwrap().start_text(),
            Some(fmi2_slave::variables::format_real(p.aero.chord))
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
}
