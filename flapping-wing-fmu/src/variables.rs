//! THE variable table of the FlappingWing FMU: the one source of truth for value
//! references, names, units, start values, dependencies and get/set dispatch.
//! modelDescription.xml, the GUID, the serialized FMU state and the variable table of docs/fmi.md
//! are all generated from it (by the generic layer in `fmi-export`).

use super::settings::{crank_torque_start, Settings};
use super::VehicleOutputs;
use fmi_export::units::display::{DEG, DEG_PER_M, DEG_PER_S, DEG_PER_S2, G, MM, RPM};
use fmi_export::units::*;
use fmi_export::variables::{ArrayOutput, InitialDeps::Only, Table, Unit};
use fmi_export::{derivative, real_param};

/// A variable of this FMU.
pub type Variable = fmi_export::variables::Variable<Settings, VehicleOutputs>;

/// Every unit used in [`VARIABLES`], with its display units, in modelDescription.xml order
/// (a shared check says each is used and no other is).
pub static UNITS: &[Unit] = &[
    RAD.with_display(&[DEG]),
    RAD_PER_S.with_display(&[RPM, DEG_PER_S]),
    RAD_PER_S2.with_display(&[DEG_PER_S2]),
    RAD_PER_M.with_display(&[DEG_PER_M]),
    HZ,
    M.with_display(&[MM]),
    M_PER_S,
    M_PER_S2,
    M2_PER_S,
    KG.with_display(&[G]),
    KG_PER_M3,
    KG_M2,
    N,
    N_PER_M,
    N_M,
    N_M_PER_RAD,
    W,
    J,
];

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
#[rustfmt::skip]
pub static VARIABLES: &[Variable] = &[
    Variable::boolean_parameter(200, "prescribedSpeed", |s| s.prescribed_speed, |s, v| s.prescribed_speed = v).field("prescribed_speed").doc("true: crank turns at 2*pi*flappingFrequency from crankAngleStart and loadTorque is the required motor torque; false: crank driven by crankTorque"),
    real_param!(0, "flappingFrequency", params.drive.frequency).unit(&HZ).doc("Crank (flapping) frequency f of the prescribed-speed drive"),
    real_param!(1, "crankLength", params.geometry.crank_length).unit(&M).doc("Crank length l1"),
    real_param!(2, "couplerLength", params.geometry.coupler_length).unit(&M).doc("Coupler length l2"),
    real_param!(3, "rockerLength", params.geometry.rocker_length).unit(&M).doc("Rocker length l3 (pivot C to joint B)"),
    real_param!(4, "wingLength", params.geometry.wing_length).unit(&M).doc("Wing semi-span l4"),
    real_param!(5, "pivotX", params.geometry.pivot_x).unit(&M).doc("Lateral offset dx of the right rocker pivot C_R = (dx, dy)"),
    real_param!(6, "pivotY", params.geometry.pivot_y).unit(&M).doc("Vertical offset dy of the rocker pivots"),
    real_param!(7, "crankMass", params.masses.crank).unit(&KG).doc("Crank mass m1"),
    real_param!(8, "couplerMass", params.masses.coupler).unit(&KG).doc("Coupler mass m2, each side"),
    real_param!(9, "rockerMass", params.masses.rocker).unit(&KG).doc("Rocker mass m3, each side"),
    real_param!(10, "wingMass", params.masses.wing).unit(&KG).doc("Wing mass m4, each side"),
    real_param!(11, "driveInertia", params.drive.inertia).unit(&KG_M2).doc("Motor rotor and gearbox inertia reflected to the crank J_drive"),
    real_param!(12, "wingChord", params.aero.chord).unit(&M).doc("Wing chord c"),
    real_param!(13, "flightSpeed", params.flight.speed).unit(&M_PER_S).doc("Flight speed U"),
    real_param!(14, "airDensity", params.flight.air_density).unit(&KG_PER_M3).doc("Air density rho"),
    real_param!(15, "flappingAxisAngle", params.flight.axis_angle).unit(&RAD).display("deg").doc("Pitch of the flapping axis to the stream theta_a"),
    real_param!(16, "twistRate", params.aero.twist_rate).unit(&RAD_PER_M).display("deg/m").doc("Feathering twist rate beta0: theta_d = -beta0*y*cos(crankAngle)"),
    Variable::integer_parameter(100, "strips", |s| i32::try_from(s.params.aero.strips).unwrap_or(i32::MAX), set_strips).field("params.aero.strips").structural().doc("Number of aerodynamic strips per wing N"),
    real_param!(17, "suctionEfficiency", params.aero.suction_efficiency).doc("Leading-edge suction efficiency eta_s"),
    real_param!(18, "springStiffness", params.spring.stiffness).unit(&N_PER_M).doc("Spring stiffness ks (0: no springs)"),
    real_param!(19, "springFreeLength", params.spring.free_length).unit(&M).doc("Spring free length l0"),
    real_param!(20, "springAttachment", params.spring.attachment).unit(&M).doc("Spring attachment distance r along the wing from the pivot"),
    real_param!(32, "torsionStiffness", params.torsion.stiffness).unit(&N_M_PER_RAD).doc("Torsion spring stiffness kt at each rocker pivot: torque -kt*(phi - phi0) on the wing (0: no torsion springs)"),
    real_param!(33, "torsionNeutralRight", params.torsion.neutral_right).unit(&RAD).display("deg").doc("Neutral flap angle phi0 of the right wing's torsion spring"),
    real_param!(34, "torsionNeutralLeft", params.torsion.neutral_left).unit(&RAD).display("deg").doc("Neutral flap angle phi0 of the left wing's torsion spring"),
    real_param!(21, "crankAngleStart", crank_angle_start).unit(&RAD).display("deg").doc("Crank angle at the start time"),
    real_param!(22, "crankSpeedStart", crank_speed_start).unit(&RAD_PER_S).display("rpm").doc("Crank speed at the start time in the torque-driven mode (default 2*pi*f of the default parameters)"),
    real_param!(23, "zeroLiftAngle", params.aero.zero_lift_angle).unit(&RAD).display("deg").doc("Zero-lift angle alpha0 of the section (camber)"),
    real_param!(24, "meanPitch", params.aero.mean_pitch).unit(&RAD).display("deg").doc("Mean pitch of the chord to the flapping axis theta_w"),
    real_param!(25, "crossFlowDrag", params.aero.cross_flow_drag).doc("Post-stall cross-flow drag coefficient Cdcf"),
    real_param!(26, "stallAngleMin", params.aero.stall_angle_min).unit(&RAD).display("deg").doc("Lower stall limit of the leading-edge angle of attack"),
    real_param!(27, "stallAngleMax", params.aero.stall_angle_max).unit(&RAD).display("deg").doc("Upper stall limit of the leading-edge angle of attack"),
    real_param!(28, "separatedApparentMass", params.aero.separated_apparent_mass).doc("Factor on the apparent-mass force in separated flow"),
    real_param!(29, "gravity", params.flight.gravity).unit(&M_PER_S2).doc("Gravitational acceleration g"),
    real_param!(30, "kinematicViscosity", params.flight.kinematic_viscosity).unit(&M2_PER_S).doc("Kinematic viscosity of air nu (skin-friction Reynolds number)"),
    Variable::real_parameter(31, "frictionCoefficient", |s| s.params.aero.friction_coefficient.unwrap_or(0.0), set_friction_coefficient).field("params.aero.friction_coefficient").doc("Skin-friction drag coefficient Cdf, in [0, 1]; 0 (the start): computed as 0.89/(log10 Re)^2.58, Re = U*c/nu"),
    Variable::input(VR_CRANK_TORQUE, "crankTorque", crank_torque_start).unit(&N_M).doc("Motor torque applied to the crank (torque-driven mode; ignored when prescribedSpeed); start: the constant-speed mean load torque of the defaults"),
    Variable::output(50, "crankAngle", |o| o.snap.crank_angle).unit(&RAD).display("deg").depends(ANGLE).initial_deps(Only(&["crankAngleStart"])).doc("Crank angle t1, continuous (not wrapped to one turn)"),
    Variable::output(51, "crankSpeed", |o| o.snap.crank_speed).unit(&RAD_PER_S).display("rpm").depends(&["crankSpeed"]).initial_deps(Only(&["prescribedSpeed", "flappingFrequency", "crankSpeedStart"])).doc("Crank speed"),
    Variable::output(52, "crankAcceleration", |o| o.snap.crank_acceleration).unit(&RAD_PER_S2).depends(DRIVEN).doc("Crank acceleration"),
    Variable::output(53, "couplerAngleRight", |o| o.snap.coupler_angle_right).unit(&RAD).display("deg").depends(ANGLE).doc("Right coupler angle t2"),
    Variable::output(54, "rockerAngleRight", |o| o.snap.rocker_angle_right).unit(&RAD).display("deg").depends(ANGLE).doc("Right rocker angle t3"),
    Variable::output(55, "couplerAngleLeft", |o| o.snap.coupler_angle_left).unit(&RAD).display("deg").depends(ANGLE).doc("Left coupler angle t4"),
    Variable::output(56, "rockerAngleLeft", |o| o.snap.rocker_angle_left).unit(&RAD).display("deg").depends(ANGLE).doc("Left rocker angle t5"),
    Variable::output(57, "flapAngleRight", |o| o.snap.flap_angle_right).unit(&RAD).display("deg").depends(ANGLE).doc("Right flap angle phi_R (tip up positive)"),
    Variable::output(58, "flapAngleLeft", |o| o.snap.flap_angle_left).unit(&RAD).display("deg").depends(ANGLE).doc("Left flap angle phi_L (tip up positive)"),
    Variable::output(59, "lift", |o| o.snap.lift).unit(&N).depends(DRIVEN).doc("Total lift of both wings"),
    Variable::output(60, "thrust", |o| o.snap.thrust).unit(&N).depends(DRIVEN).doc("Total thrust of both wings"),
    Variable::output(61, "liftRight", |o| o.snap.lift_right).unit(&N).depends(DRIVEN).doc("Lift of the right wing"),
    Variable::output(62, "liftLeft", |o| o.snap.lift_left).unit(&N).depends(DRIVEN).doc("Lift of the left wing"),
    Variable::output(63, "thrustRight", |o| o.snap.thrust_right).unit(&N).depends(DRIVEN).doc("Thrust of the right wing"),
    Variable::output(64, "thrustLeft", |o| o.snap.thrust_left).unit(&N).depends(DRIVEN).doc("Thrust of the left wing"),
    Variable::output(65, "aeroTorque", |o| o.snap.load.aero).unit(&N_M).depends(DRIVEN).doc("Aerodynamic load torque at the crank"),
    Variable::output(66, "springTorque", |o| o.snap.load.spring).unit(&N_M).depends(ANGLE).doc("Load torque of the tension and torsion springs at the crank"),
    Variable::output(67, "inertiaTorque", |o| o.snap.load.inertia).unit(&N_M).depends(DRIVEN).doc("Inertia load torque at the crank (D + J_drive)*t1dd + C*t1d^2"),
    Variable::output(68, "gravityTorque", |o| o.snap.load.gravity).unit(&N_M).depends(ANGLE).doc("Gravity load torque at the crank"),
    Variable::output(69, "loadTorque", |o| o.snap.load.total).unit(&N_M).depends(DRIVEN).doc("Total load torque the motor must supply at the crank (equals crankTorque when torque-driven)"),
    Variable::output(70, "crankPower", |o| o.snap.crank_power).unit(&W).depends(DRIVEN).doc("Power delivered at the crank, loadTorque*crankSpeed"),
    Variable::output(71, "aeroPower", |o| o.snap.aero_power).unit(&W).depends(DRIVEN).doc("Power the flapping wings deliver to the air"),
    Variable::output(72, "kineticEnergy", |o| o.snap.kinetic_energy).unit(&J).depends(MOTION).doc("Kinetic energy of links and drive"),
    Variable::output(73, "potentialEnergy", |o| o.snap.potential_energy).unit(&J).depends(ANGLE).doc("Gravity potential energy (zero at O) plus tension and torsion spring energy"),
    Variable::output(74, "crankWork", |o| o.crank_work).unit(&J).depends(&["crankWork"]).initial_deps(Only(&[])).doc("Work done at the crank since the start, integral of crankTorque*crankSpeed (prescribed speed: loadTorque*crankSpeed)"),
    Variable::output(75, "aeroWork", |o| o.aero_work).unit(&J).depends(&["aeroWork"]).initial_deps(Only(&[])).doc("Work done on the air since the start, integral of aeroPower"),
    derivative!(80, "crankAngle", 0).unit(&RAD_PER_S).depends(&["crankSpeed"]).doc("Derivative of crankAngle: crankSpeed (prescribed speed: 2*pi*flappingFrequency)"),
    derivative!(81, "crankSpeed", 1).unit(&RAD_PER_S2).depends(DRIVEN).doc("Derivative of crankSpeed: crankAcceleration (prescribed speed: 0)"),
    derivative!(82, "crankWork", 2).unit(&W).depends(DRIVEN).doc("Derivative of crankWork: crankTorque*crankSpeed (prescribed speed: crankPower)"),
    derivative!(83, "aeroWork", 3).unit(&W).depends(DRIVEN).doc("Derivative of aeroWork: aeroPower"),
];

/// The FMI 3.0 arrays: the spanwise loads, one value per strip (root to tip), their
/// dimension the structural parameter `strips`. Each wing's strips sum to its `lift...` and
/// `thrust...` outputs to rounding (tests/arrays.rs).
#[rustfmt::skip]
pub static ARRAYS: &[ArrayOutput] = &[
    ArrayOutput { vr: 300, name: "stripSpan", description: "Mid-span station y of each strip from the flapping axis, root to tip (both wings)", unit: Some("m"), dimension: "strips", index: 0, depends: &[] },
    ArrayOutput { vr: 301, name: "stripLiftRight", description: "Lift of each strip of the right wing, root to tip (sums to liftRight)", unit: Some("N"), dimension: "strips", index: 1, depends: DRIVEN },
    ArrayOutput { vr: 302, name: "stripLiftLeft", description: "Lift of each strip of the left wing, root to tip (sums to liftLeft)", unit: Some("N"), dimension: "strips", index: 2, depends: DRIVEN },
    ArrayOutput { vr: 303, name: "stripThrustRight", description: "Thrust of each strip of the right wing, root to tip (sums to thrustRight)", unit: Some("N"), dimension: "strips", index: 3, depends: DRIVEN },
    ArrayOutput { vr: 304, name: "stripThrustLeft", description: "Thrust of each strip of the left wing, root to tip (sums to thrustLeft)", unit: Some("N"), dimension: "strips", index: 4, depends: DRIVEN },
];

/// `strips` is a u32 of the model: a negative value is refused when set.
fn set_strips(s: &mut Settings, v: i32) -> Result<(), String> {
    s.params.aero.strips = u32::try_from(v).map_err(|_| format!("strips must be >= 1, got {v}"))?;
    Ok(())
}

/// `frictionCoefficient` = 0 means "computed from the Reynolds number" (`None`): no wing in a
/// gas is without skin friction, so 0 is free to be the sentinel. Any other value is the
/// coefficient, checked against [0, 1] by the model (a negative one is refused there).
fn set_friction_coefficient(s: &mut Settings, v: f64) {
    s.params.aero.friction_coefficient = if v == 0.0 { None } else { Some(v) };
}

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
    fmi_export::guid::<super::VehicleFmu>()
}

#[cfg(test)]
mod tests {
    use super::*;

    // The table's consistency, units, states, setters, GUID and ranges are shared checks
    // (tests/shared_checks.rs).

    #[test]
    fn starts_come_from_the_defaults() {
        let p = flapping_wing::model::Params::default();
        assert_eq!(
            by_name("wingChord").unwrap().start_text(),
            Some(fmi_export::variables::format_real(p.aero.chord))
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
