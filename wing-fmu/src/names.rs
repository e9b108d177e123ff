//! The FMU variable behind each model parameter, so that a refused parameter set names the
//! variable the host set (`wingChord`), not the model's field (`aero.chord`).

use flapping_wing::model::ParamError;

/// (model field, FMU variable). A test checks each pair against the variable table.
pub static FIELD_TO_VARIABLE: &[(&str, &str)] = &[
    ("drive.frequency", "flappingFrequency"),
    ("geometry.crank_length", "crankLength"),
    ("geometry.coupler_length", "couplerLength"),
    ("geometry.rocker_length", "rockerLength"),
    ("geometry.wing_length", "wingLength"),
    ("geometry.pivot_x", "pivotX"),
    ("geometry.pivot_y", "pivotY"),
    ("masses.crank", "crankMass"),
    ("masses.coupler", "couplerMass"),
    ("masses.rocker", "rockerMass"),
    ("masses.wing", "wingMass"),
    ("drive.inertia", "driveInertia"),
    ("aero.chord", "wingChord"),
    ("flight.speed", "flightSpeed"),
    ("flight.air_density", "airDensity"),
    ("flight.axis_angle", "flappingAxisAngle"),
    ("aero.twist_rate", "twistRate"),
    ("aero.strips", "strips"),
    ("aero.suction_efficiency", "suctionEfficiency"),
    ("spring.stiffness", "springStiffness"),
    ("spring.free_length", "springFreeLength"),
    ("spring.attachment", "springAttachment"),
    ("aero.zero_lift_angle", "zeroLiftAngle"),
    ("aero.mean_pitch", "meanPitch"),
    ("aero.cross_flow_drag", "crossFlowDrag"),
    ("aero.stall_angle_min", "stallAngleMin"),
    ("aero.stall_angle_max", "stallAngleMax"),
    ("aero.separated_apparent_mass", "separatedApparentMass"),
    ("flight.gravity", "gravity"),
    ("flight.kinematic_viscosity", "kinematicViscosity"),
    ("aero.friction_coefficient", "frictionCoefficient"),
];

/// The FMU variable of a model field, if it has one.
pub fn variable_of(field: &str) -> Option<&'static str> {
    FIELD_TO_VARIABLE
        .iter()
        .find(|(f, _)| *f == field)
        .map(|(_, v)| *v)
}

/// A parameter error as the host should read it: the FMU variable first, the model field
/// in parentheses (`geometry` for the linkage as a whole names its length variables).
pub fn explain(e: &ParamError) -> String {
    match e {
        ParamError::Invalid { field, condition } => match variable_of(field) {
            Some(v) => format!("invalid parameter `{v}` (model field {field}): {condition}"),
            None if field == "geometry" => format!("invalid linkage (crankLength, couplerLength, rockerLength, pivotX, pivotY): {condition}"),
            None => e.to_string(),
        },
        _ => e.to_string(),
    }
}
