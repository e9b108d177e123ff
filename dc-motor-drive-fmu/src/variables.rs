//! THE variable table of the DcMotorDrive FMU: the one source of truth for value references,
//! names, units, start values, dependencies and get/set dispatch. modelDescription.xml, the
//! GUID, the serialized FMU state and the variable table of docs/fmi.md are all generated from it
//! (by the generic layer in `fmi-export`). Parameter start values are those of
//! [`DriveParams::default`].

use super::DriveOutputs;
use dc_motor_drive::{DriveError, DriveParams};
use fmi_export::units::display::{G_CM2, MA_H, RPM};
use fmi_export::units::*;
use fmi_export::variables::{InitialDeps::Only, Table, Unit};
use fmi_export::{derivative, real_param};

/// A variable of this FMU.
pub type Variable = fmi_export::variables::Variable<DriveParams, DriveOutputs>;

/// Every unit used in [`VARIABLES`], with its display units, in modelDescription.xml order
/// (a shared check says each is used and no other is).
pub static UNITS: &[Unit] = &[
    RAD_PER_S.with_display(&[RPM]),
    PER_S,
    A,
    A_H.with_display(&[MA_H]),
    V,
    OHM,
    N_M,
    N_M_PER_A,
    KG_M2.with_display(&[G_CM2]),
    W,
    J,
];

/// Depends on the state of charge and both inputs (the operating point).
const DRIVE: &[&str] = &["stateOfCharge", "crankSpeed", "throttle"];

/// Start value of the input `throttle` [1]: on a fresh battery, the throttle at which the
/// drive's steady crank speed against the vehicle's mean load 0.0627 N m is 22 rad/s
/// (3.5 Hz; dc-motor-drive/README.md, rounded to 3 digits; a test checks 22 rad/s to 0.1 rad/s).
pub const THROTTLE_START: f64 = 0.843;

/// The value reference of the input `crankSpeed`.
pub const VR_CRANK_SPEED: u32 = 20;
/// The value reference of the input `throttle`.
pub const VR_THROTTLE: u32 = 21;

/// Every variable, in modelDescription.xml order. The continuous states are stateOfCharge,
/// batteryEnergy, batteryLoss, copperLoss, frictionLoss, gearLoss and shaftWork, in the
/// order of their `der(...)` entries.
#[rustfmt::skip]
pub static VARIABLES: &[Variable] = &[
    Variable::integer_parameter(100, "batteryCells", |s| i32::try_from(s.battery.cells).unwrap_or(i32::MAX), set_cells).field("battery.cells").doc("Battery cells in series (pack open-circuit voltage = cells x the cell OCV table)"),
    real_param!(0, "batteryCapacity", battery.capacity_ah).unit(&A_H).display("mA.h").doc("Battery capacity C (1S 240 mAh LiPo)"),
    real_param!(1, "batteryResistance", battery.internal_resistance).unit(&OHM).doc("Internal resistance of the whole pack R_b"),
    real_param!(2, "socStart", battery.initial_soc).doc("State of charge at the start time, in [0, 1]"),
    real_param!(3, "torqueConstant", motor.torque_constant).unit(&N_M_PER_A).doc("Motor torque constant k_t = back-EMF constant k_e (FAULHABER 1524 T 003 SR)"),
    real_param!(4, "motorResistance", motor.terminal_resistance).unit(&OHM).doc("Motor terminal resistance R_m"),
    real_param!(5, "noLoadCurrent", motor.no_load_current).unit(&A).doc("Motor no-load current I0 (friction torque k_t*I0)"),
    real_param!(6, "rotorInertia", motor.rotor_inertia).unit(&KG_M2).display("g.cm2").doc("Motor rotor inertia J_rotor (not in the equations: set the vehicle's driveInertia to reflectedInertia)"),
    real_param!(7, "gearRatio", gearbox.ratio).doc("Gear ratio N: motorSpeed = N*crankSpeed"),
    real_param!(8, "gearEfficiency", gearbox.efficiency).doc("Gear efficiency eta, in (0, 1]"),
    real_param!(9, "frictionSmoothingSpeed", motor.friction_smoothing_speed).unit(&RAD_PER_S).display("rpm").doc("Speed scale w_s of the smooth Coulomb friction k_t*I0*tanh(motorSpeed/w_s)"),
    real_param!(10, "cutoffVoltage", battery.cutoff_voltage).unit(&V).doc("Discharge cut-off voltage of one cell: the drive opens its bridge (no current, no motor torque) when the loaded battery voltage would fall below batteryCells*cutoffVoltage, or the battery is empty; 0 disables the voltage limit"),
    Variable::input(VR_CRANK_SPEED, "crankSpeed", || 0.0).unit(&RAD_PER_S).display("rpm").doc("Crank speed (from the vehicle); held over a communication step, or extrapolated linearly after fmi2SetRealInputDerivatives"),
    Variable::input(VR_THROTTLE, "throttle", || THROTTLE_START).doc("Throttle = PWM duty cycle, clamped to [0, 1]; start: 22 rad/s (3.5 Hz) at the vehicle's mean load on a fresh battery"),
    Variable::output(30, "crankTorque", |o| o.op.crank_torque).unit(&N_M).depends(DRIVE).doc("Torque the drive applies to the crank (connect to the vehicle's crankTorque)"),
    Variable::output(31, "motorCurrent", |o| o.op.motor_current).unit(&A).depends(DRIVE).doc("Motor (armature) current i_m; negative when generating"),
    Variable::output(32, "batteryCurrent", |o| o.op.battery_current).unit(&A).depends(DRIVE).doc("Battery current i_b = duty*i_m; negative when charging"),
    Variable::output(33, "batteryVoltage", |o| o.op.battery_voltage).unit(&V).depends(DRIVE).doc("Battery terminal voltage V_oc - R_b*i_b"),
    Variable::output(34, "openCircuitVoltage", |o| o.op.open_circuit_voltage).unit(&V).depends(&["stateOfCharge"]).doc("Battery open-circuit voltage V_oc(stateOfCharge)"),
    Variable::output(35, "motorVoltage", |o| o.op.motor_voltage).unit(&V).depends(DRIVE).doc("Average motor terminal voltage duty*batteryVoltage"),
    Variable::output(36, "motorSpeed", |o| o.op.motor_speed).unit(&RAD_PER_S).display("rpm").depends(&["crankSpeed"]).doc("Motor speed gearRatio*crankSpeed"),
    Variable::output(37, "reflectedInertia", |o| o.reflected_inertia).unit(&KG_M2).initial_deps(Only(&["rotorInertia", "gearRatio"])).doc("Rotor inertia reflected to the crank gearRatio^2*rotorInertia: set the vehicle's driveInertia to it"),
    Variable::output(38, "duty", |o| o.op.duty).depends(&["throttle"]).doc("PWM duty cycle used: throttle clamped to [0, 1]"),
    Variable::output(39, "chemicalPower", |o| o.op.chemical_power).unit(&W).depends(DRIVE).doc("Chemical power of the battery V_oc*i_b = der(batteryEnergy)"),
    Variable::output(40, "shaftPower", |o| o.op.shaft_power).unit(&W).depends(DRIVE).doc("Mechanical power delivered to the crank crankTorque*crankSpeed = der(shaftWork)"),
    Variable::output(41, "lossPower", |o| o.op.total_loss()).unit(&W).depends(DRIVE).doc("Total loss: battery + copper + friction + gear"),
    Variable::output(42, "driveCutOff", |o| f64::from(u8::from(o.op.cut_off))).depends(DRIVE).doc("1 while the battery protection has opened the bridge (battery empty or below the cut-off voltage while discharging, or full while regenerating): no current, no motor torque; else 0"),
    Variable::output(50, "stateOfCharge", |o| o.x[0].clamp(0.0, 1.0)).depends(&["stateOfCharge"]).initial_deps(Only(&["socStart"])).doc("Battery state of charge, in [0, 1] (0 empty, 1 full; the battery protection stops discharge at 0 and charge at 1, and the output is clamped against the integrator's overshoot at those ends)"),
    Variable::output(51, "batteryEnergy", |o| o.x[1]).unit(&J).depends(&["batteryEnergy"]).initial_deps(Only(&[])).doc("Chemical energy drawn from the battery since the start, integral of V_oc*i_b"),
    Variable::output(52, "batteryLoss", |o| o.x[2]).unit(&J).depends(&["batteryLoss"]).initial_deps(Only(&[])).doc("Energy lost in the battery resistance, integral of R_b*i_b^2"),
    Variable::output(53, "copperLoss", |o| o.x[3]).unit(&J).depends(&["copperLoss"]).initial_deps(Only(&[])).doc("Energy lost in the motor winding, integral of R_m*i_m^2"),
    Variable::output(54, "frictionLoss", |o| o.x[4]).unit(&J).depends(&["frictionLoss"]).initial_deps(Only(&[])).doc("Energy lost in motor friction, integral of friction torque x motorSpeed"),
    Variable::output(55, "gearLoss", |o| o.x[5]).unit(&J).depends(&["gearLoss"]).initial_deps(Only(&[])).doc("Energy lost in the gearbox"),
    Variable::output(56, "shaftWork", |o| o.x[6]).unit(&J).depends(&["shaftWork"]).initial_deps(Only(&[])).doc("Work delivered to the crank, integral of crankTorque*crankSpeed"),
    derivative!(80, "stateOfCharge", 0).unit(&PER_S).depends(DRIVE).doc("Derivative of stateOfCharge: -batteryCurrent/(3600*batteryCapacity)"),
    derivative!(81, "batteryEnergy", 1).unit(&W).depends(DRIVE).doc("Derivative of batteryEnergy: chemicalPower"),
    derivative!(82, "batteryLoss", 2).unit(&W).depends(DRIVE).doc("Derivative of batteryLoss: R_b*i_b^2"),
    derivative!(83, "copperLoss", 3).unit(&W).depends(DRIVE).doc("Derivative of copperLoss: R_m*i_m^2"),
    derivative!(84, "frictionLoss", 4).unit(&W).depends(DRIVE).doc("Derivative of frictionLoss: friction torque x motorSpeed"),
    derivative!(85, "gearLoss", 5).unit(&W).depends(DRIVE).doc("Derivative of gearLoss: gear loss power"),
    derivative!(86, "shaftWork", 6).unit(&W).depends(DRIVE).doc("Derivative of shaftWork: shaftPower"),
];

/// `batteryCells` is a u32 of the model: a negative value is refused when set.
fn set_cells(s: &mut DriveParams, v: i32) -> Result<(), String> {
    s.battery.cells =
        u32::try_from(v).map_err(|_| format!("batteryCells must be >= 1, got {v}"))?;
    Ok(())
}

/// A validation error in the FMU's terms, e.g. "invalid parameter `gearEfficiency`
/// (gearbox.efficiency): must be finite and in (0, 1], got 1.5": the parameter is the one
/// whose [`field`](fmi_export::variables::Variable::field) is the error's (the OCV table and
/// the nominal voltage are not parameters of the FMU).
pub fn explain(e: &DriveError) -> String {
    match e {
        DriveError::InvalidParameter {
            field,
            condition,
            value,
        } => match table().parameter_of_field(field) {
            Some(v) => format!(
                "invalid parameter `{}` ({field}): must be {condition}, got {value}",
                v.name
            ),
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
    fmi_export::guid::<super::DriveFmu>()
}

#[cfg(test)]
mod tests {
    use super::*;
    use fmi_export::variables::{format_real, Access};

    /// The table's consistency, units, states, GUID and ranges are shared checks
    /// (tests/shared_checks.rs); the model reads its inputs in this order.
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
