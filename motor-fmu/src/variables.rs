//! THE variable table of the DcMotorDrive FMU: the one source of truth for value references,
//! names, units, start values, dependencies and get/set dispatch. modelDescription.xml, the
//! GUID, the serialized FMU state and the README's variable table are all generated from it
//! (by the generic layer in `fmi2-slave`). Parameter start values are those of
//! [`DriveParams::default`].

use super::DriveOutputs;
use dc_motor_drive::{DriveError, DriveParams};
use fmi2_slave::variables::{Access, InitialDeps, Table, Unit};
use fmi2_slave::{derivative, real_param};

/// A variable of this FMU.
pub type Variable = fmi2_slave::variables::Variable<DriveParams, DriveOutputs>;

const RPM_PER_RAD_S: f64 = 60.0 / std::f64::consts::TAU;

/// Every unit used in [`VARIABLES`] (a test checks the table against it).
pub static UNITS: &[Unit] = &[
    Unit {
        display: &[("rpm", RPM_PER_RAD_S)],
        ..Unit::si("rad/s", 0, 0, -1, 0, 1)
    },
    Unit::si("1/s", 0, 0, -1, 0, 0),
    Unit::si("A", 0, 0, 0, 1, 0),
    Unit {
        factor: 3600.0,
        display: &[("mA.h", 1000.0)],
        ..Unit::si("A.h", 0, 0, 1, 1, 0)
    },
    Unit::si("V", 1, 2, -3, -1, 0),
    Unit::si("Ohm", 1, 2, -3, -2, 0),
    Unit::si("N.m", 1, 2, -2, 0, 0),
    Unit::si("N.m/A", 1, 2, -2, -1, 0),
    Unit {
        display: &[("g.cm2", 1e7)],
        ..Unit::si("kg.m2", 1, 2, 0, 0, 0)
    },
    Unit::si("W", 1, 2, -3, 0, 0),
    Unit::si("J", 1, 2, -2, 0, 0),
];

macro_rules! output {
    ($vr:expr, $name:expr, $unit:expr, $disp:expr, $desc:expr, $deps:expr, $init:expr, $get:expr) => {
        Variable {
            vr: $vr,
            name: $name,
            description: $desc,
            unit: $unit,
            display_unit: $disp,
            access: Access::RealOutput {
                get: $get,
                depends: $deps,
                initial: $init,
            },
        }
    };
}

const NONE: Option<&str> = None;
const A: Option<&str> = Some("A");
const V: Option<&str> = Some("V");
const W: Option<&str> = Some("W");
const J: Option<&str> = Some("J");
const OHM: Option<&str> = Some("Ohm");
const RAD_S: Option<&str> = Some("rad/s");
const RPM: Option<&str> = Some("rpm");
const ALL: InitialDeps = InitialDeps::AllKnowns;
/// Depends on the state of charge and both inputs (the operating point).
const DRIVE: &[&str] = &["stateOfCharge", "crankSpeed", "throttle"];

/// Start value of the input `throttle` [1]: on a fresh battery, the throttle at which the
/// drive's steady crank speed against the vehicle's mean load 0.0627 N m is 22 rad/s
/// (3.5 Hz; motor/README.md, rounded to 3 digits; a test checks 22 rad/s to 0.1 rad/s).
pub const THROTTLE_START: f64 = 0.843;

/// The value reference of the input `crankSpeed`.
pub const VR_CRANK_SPEED: u32 = 20;
/// The value reference of the input `throttle`.
pub const VR_THROTTLE: u32 = 21;

/// Every variable, in modelDescription.xml order. The continuous states are stateOfCharge,
/// batteryEnergy, batteryLoss, copperLoss, frictionLoss, gearLoss and shaftWork, in the
/// order of their `der(...)` entries.
pub static VARIABLES: &[Variable] = &[
    Variable {
        vr: 100,
        name: "batteryCells",
        description: "Battery cells in series (pack open-circuit voltage = cells x the cell OCV table)",
        unit: None,
        display_unit: None,
        access: Access::IntegerParameter {
            get: |s| i32::try_from(s.battery.cells).unwrap_or(i32::MAX),
            set: |s, v| {
                s.battery.cells = u32::try_from(v).map_err(|_| format!("batteryCells must be >= 1, got {v}"))?;
                Ok(())
            },
        },
    },
    real_param!(0, "batteryCapacity", Some("A.h"), Some("mA.h"), "Battery capacity C (1S 240 mAh LiPo)", battery.capacity_ah),
    real_param!(1, "batteryResistance", OHM, NONE, "Internal resistance of the whole pack R_b", battery.internal_resistance),
    real_param!(2, "socStart", NONE, NONE, "State of charge at the start time, in [0, 1]", battery.initial_soc),
    real_param!(3, "torqueConstant", Some("N.m/A"), NONE, "Motor torque constant k_t = back-EMF constant k_e (FAULHABER 1524 T 003 SR)", motor.torque_constant),
    real_param!(4, "motorResistance", OHM, NONE, "Motor terminal resistance R_m", motor.terminal_resistance),
    real_param!(5, "noLoadCurrent", A, NONE, "Motor no-load current I0 (friction torque k_t*I0)", motor.no_load_current),
    real_param!(6, "rotorInertia", Some("kg.m2"), Some("g.cm2"), "Motor rotor inertia J_rotor (not in the equations: set the vehicle's driveInertia to reflectedInertia)", motor.rotor_inertia),
    real_param!(7, "gearRatio", NONE, NONE, "Gear ratio N: motorSpeed = N*crankSpeed", gearbox.ratio),
    real_param!(8, "gearEfficiency", NONE, NONE, "Gear efficiency eta, in (0, 1]", gearbox.efficiency),
    real_param!(9, "frictionSmoothingSpeed", RAD_S, RPM, "Speed scale w_s of the smooth Coulomb friction k_t*I0*tanh(motorSpeed/w_s)", motor.friction_smoothing_speed),
    real_param!(10, "cutoffVoltage", V, NONE, "Discharge cut-off voltage of one cell: the drive opens its bridge (no current, no motor torque) when the loaded battery voltage would fall below batteryCells*cutoffVoltage, or the battery is empty; 0 disables the voltage limit", battery.cutoff_voltage),
    Variable {
        vr: VR_CRANK_SPEED,
        name: "crankSpeed",
        description: "Crank speed (from the vehicle); held over a communication step, or extrapolated linearly after fmi2SetRealInputDerivatives",
        unit: RAD_S,
        display_unit: RPM,
        access: Access::RealInput { start: || 0.0 },
    },
    Variable {
        vr: VR_THROTTLE,
        name: "throttle",
        description: "Throttle = PWM duty cycle, clamped to [0, 1]; start: 22 rad/s (3.5 Hz) at the vehicle's mean load on a fresh battery",
        unit: None,
        display_unit: None,
        access: Access::RealInput { start: || THROTTLE_START },
    },
    output!(30, "crankTorque", Some("N.m"), NONE, "Torque the drive applies to the crank (connect to the vehicle's crankTorque)", DRIVE, ALL, |o| o.op.crank_torque),
    output!(31, "motorCurrent", A, NONE, "Motor (armature) current i_m; negative when generating", DRIVE, ALL, |o| o.op.motor_current),
    output!(32, "batteryCurrent", A, NONE, "Battery current i_b = duty*i_m; negative when charging", DRIVE, ALL, |o| o.op.battery_current),
    output!(33, "batteryVoltage", V, NONE, "Battery terminal voltage V_oc - R_b*i_b", DRIVE, ALL, |o| o.op.battery_voltage),
    output!(34, "openCircuitVoltage", V, NONE, "Battery open-circuit voltage V_oc(stateOfCharge)", &["stateOfCharge"], ALL, |o| o.op.open_circuit_voltage),
    output!(35, "motorVoltage", V, NONE, "Average motor terminal voltage duty*batteryVoltage", DRIVE, ALL, |o| o.op.motor_voltage),
    output!(36, "motorSpeed", RAD_S, RPM, "Motor speed gearRatio*crankSpeed", &["crankSpeed"], ALL, |o| o.op.motor_speed),
    output!(37, "reflectedInertia", Some("kg.m2"), NONE, "Rotor inertia reflected to the crank gearRatio^2*rotorInertia: set the vehicle's driveInertia to it", &[], InitialDeps::Only(&["rotorInertia", "gearRatio"]), |o| o.reflected_inertia),
    output!(38, "duty", NONE, NONE, "PWM duty cycle used: throttle clamped to [0, 1]", &["throttle"], ALL, |o| o.op.duty),
    output!(39, "chemicalPower", W, NONE, "Chemical power of the battery V_oc*i_b = der(batteryEnergy)", DRIVE, ALL, |o| o.op.chemical_power),
    output!(40, "shaftPower", W, NONE, "Mechanical power delivered to the crank crankTorque*crankSpeed = der(shaftWork)", DRIVE, ALL, |o| o.op.shaft_power),
    output!(41, "lossPower", W, NONE, "Total loss: battery + copper + friction + gear", DRIVE, ALL, |o| o.op.total_loss()),
    output!(42, "driveCutOff", NONE, NONE, "1 while the battery protection has opened the bridge (battery empty or below the cut-off voltage while discharging, or full while regenerating): no current, no motor torque; else 0", DRIVE, ALL, |o| f64::from(u8::from(o.op.cut_off))),
    output!(50, "stateOfCharge", NONE, NONE, "Battery state of charge, in [0, 1] (0 empty, 1 full; the battery protection stops discharge at 0 and charge at 1, and the output is clamped against the integrator's overshoot at those ends)", &["stateOfCharge"], InitialDeps::Only(&["socStart"]), |o| o.x[0].clamp(0.0, 1.0)),
    output!(51, "batteryEnergy", J, NONE, "Chemical energy drawn from the battery since the start, integral of V_oc*i_b", &["batteryEnergy"], InitialDeps::Only(&[]), |o| o.x[1]),
    output!(52, "batteryLoss", J, NONE, "Energy lost in the battery resistance, integral of R_b*i_b^2", &["batteryLoss"], InitialDeps::Only(&[]), |o| o.x[2]),
    output!(53, "copperLoss", J, NONE, "Energy lost in the motor winding, integral of R_m*i_m^2", &["copperLoss"], InitialDeps::Only(&[]), |o| o.x[3]),
    output!(54, "frictionLoss", J, NONE, "Energy lost in motor friction, integral of friction torque x motorSpeed", &["frictionLoss"], InitialDeps::Only(&[]), |o| o.x[4]),
    output!(55, "gearLoss", J, NONE, "Energy lost in the gearbox", &["gearLoss"], InitialDeps::Only(&[]), |o| o.x[5]),
    output!(56, "shaftWork", J, NONE, "Work delivered to the crank, integral of crankTorque*crankSpeed", &["shaftWork"], InitialDeps::Only(&[]), |o| o.x[6]),
    derivative!(80, "stateOfCharge", Some("1/s"), "Derivative of stateOfCharge: -batteryCurrent/(3600*batteryCapacity)", DRIVE, 0),
    derivative!(81, "batteryEnergy", W, "Derivative of batteryEnergy: chemicalPower", DRIVE, 1),
    derivative!(82, "batteryLoss", W, "Derivative of batteryLoss: R_b*i_b^2", DRIVE, 2),
    derivative!(83, "copperLoss", W, "Derivative of copperLoss: R_m*i_m^2", DRIVE, 3),
    derivative!(84, "frictionLoss", W, "Derivative of frictionLoss: friction torque x motorSpeed", DRIVE, 4),
    derivative!(85, "gearLoss", W, "Derivative of gearLoss: gear loss power", DRIVE, 5),
    derivative!(86, "shaftWork", W, "Derivative of shaftWork: shaftPower", DRIVE, 6),
];

/// The FMU parameter behind each dotted field of [`DriveParams`] that
/// [`DriveParams::validate`] can name (the OCV table and the nominal voltage are not
/// parameters of the FMU).
const FIELDS: &[(&str, &str)] = &[
    ("battery.cells", "batteryCells"),
    ("battery.capacity_ah", "batteryCapacity"),
    ("battery.internal_resistance", "batteryResistance"),
    ("battery.initial_soc", "socStart"),
    ("motor.torque_constant", "torqueConstant"),
    ("motor.terminal_resistance", "motorResistance"),
    ("motor.no_load_current", "noLoadCurrent"),
    ("motor.rotor_inertia", "rotorInertia"),
    ("motor.friction_smoothing_speed", "frictionSmoothingSpeed"),
    ("gearbox.ratio", "gearRatio"),
    ("gearbox.efficiency", "gearEfficiency"),
    ("battery.cutoff_voltage", "cutoffVoltage"),
];

/// A validation error in the FMU's terms, e.g. "invalid parameter `gearEfficiency`
/// (gearbox.efficiency): must be finite and in (0, 1], got 1.5".
pub fn explain(e: &DriveError) -> String {
    match e {
        DriveError::InvalidParameter {
            field,
            condition,
            value,
        } => match FIELDS.iter().find(|(f, _)| f == field) {
            Some((_, name)) => {
                format!("invalid parameter `{name}` ({field}): must be {condition}, got {value}")
            }
            None => e.to_string(),
        },
        other => other.to_string(),
    }
}

/// The table with its lookups.
pub fn table() -> Table<DriveParams, DriveOutputs> {
    Table(VARIABLES)
}

/// The variable with this name.
pub fn by_name(name: &str) -> Option<&'static Variable> {
    table().by_name(name)
}

/// The value reference of the variable with this name (panics on an unknown name: for
/// tests and examples with literal names).
pub fn vr(name: &str) -> u32 {
    by_name(name)
        .unwrap_or_else(|| panic!("no variable `{name}`"))
        .vr
}

/// The GUID of this FMU (a hash of the table).
pub fn guid() -> String {
    fmi2_slave::guid::<super::DriveFmu>()
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi2_slave::variables::format_real;

    /// The table's consistency, units, states, GUID and ranges are shared checks
    /// (tests/fmi2.rs); the model reads its inputs in this order.
    #[test]
    fn inputs_are_in_the_order_the_model_reads_them() {
        let inputs: Vec<_> = table().inputs().iter().map(|v| v.name).collect();
        assert_eq!(
            inputs,
            ["crankSpeed", "throttle"],
            "the model reads u[0], u[1]"
        );
    }

    #[test]
    fn battery_cells_set_the_cell_count() {
        let mut s = DriveParams::default();
        let Access::IntegerParameter { get, set } = by_name("batteryCells").unwrap().access else {
            panic!("batteryCells is an Integer parameter")
        };
        set(&mut s, 3).unwrap();
        assert_eq!(get(&s), 3);
        assert_eq!(s.battery.cells, 3);
        assert!(set(&mut s, -1).is_err());
    }

    #[test]
    fn starts_come_from_the_defaults() {
        let p = DriveParams::default();
        let start = |n: &str| by_name(n).unwrap().start_text();
        assert_eq!(
            start("batteryCapacity"),
            Some(format_real(p.battery.capacity_ah))
        );
        assert_eq!(start("batteryCells"), Some(p.battery.cells.to_string()));
        assert_eq!(start("socStart"), Some(format_real(p.battery.initial_soc)));
        assert_eq!(
            start("torqueConstant"),
            Some(format_real(p.motor.torque_constant))
        );
        assert_eq!(start("gearRatio"), Some(format_real(p.gearbox.ratio)));
        assert_eq!(start("crankSpeed").as_deref(), Some("0"));
        assert_eq!(start("throttle").as_deref(), Some("0.843"));
        assert_eq!(start("crankTorque"), None);
    }

    /// Every parameter the FMU exposes is named in the FMU's terms when it is invalid.
    #[test]
    fn every_parameter_has_its_validation_name() {
        for v in VARIABLES {
            let mut s = DriveParams::default();
            match v.access {
                Access::RealParameter { set, .. } => set(&mut s, f64::NAN),
                Access::IntegerParameter { set, .. } => set(&mut s, 0).unwrap(),
                _ => continue,
            }
            let e = explain(&s.validate().unwrap_err());
            assert!(
                e.starts_with(&format!("invalid parameter `{}` (", v.name)),
                "{}: {e}",
                v.name
            );
        }
    }
}
