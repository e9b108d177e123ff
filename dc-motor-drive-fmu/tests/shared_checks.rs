//! The checks every FMU passes, FMI 2.0 and FMI 3.0 (fmi_check::harness: the variable table, the checked-in
//! modelDescription/DcMotorDrive.xml and the table in docs/fmi.md, the GUID, the exported symbols,
//! the C-API state machine, FMU states and random call sequences), and what of the
//! model description is DcMotorDrive's own. Regenerate the checked-in files with
//! `cargo run --release -p packaging`.

use dc_motor_drive_fmu::{variables, DriveFmu};
use fmi_check::harness::{check_model, check_model3, Fixture};
use fmi_export::xml;

const FIXTURE: Fixture = Fixture {
    model_description: "modelDescription/DcMotorDrive.xml",
    regenerate: "cargo run --release -p packaging -- --model DcMotorDrive --write-model-description modelDescription/DcMotorDrive.xml",
    model_description3: "modelDescription/fmi3/DcMotorDrive.xml",
    regenerate3: "cargo run --release -p packaging -- --model DcMotorDrive --write-fmi3-model-description modelDescription/fmi3/DcMotorDrive.xml",
    print_variables: "cargo run -q --release -p packaging -- --model DcMotorDrive --print-variables",
    cdylib: "dc_motor_drive_cdylib",
    states: &[
        "stateOfCharge",
        "batteryEnergy",
        "batteryLoss",
        "copperLoss",
        "frictionLoss",
        "gearLoss",
        "shaftWork",
    ],
    ranges: ["100", "0..=10, 20..=21, 30..=42, 50..=56, 80..=86", "none"],
    parameters: &[("batteryResistance", 0.1)],
    inputs: |t| vec![22.0 + 2.0 * libm::sin(7.0 * t), 0.843],
    vary: ("gearRatio", [40.0, 45.0, 50.0]),
    sequences: 96,
};

#[test]
fn passes_the_shared_fmi2_checks() {
    check_model::<DriveFmu>(&FIXTURE);
}

#[test]
fn capacity_is_in_ampere_hours_and_the_experiment_lasts_5_s() {
    let x = xml::model_description::<DriveFmu>();
    assert!(
        x.contains("<BaseUnit s=\"1\" A=\"1\" factor=\"3600\"/>"),
        "A.h"
    );
    assert!(x.contains("<DefaultExperiment startTime=\"0\" stopTime=\"5\" stepSize=\"0.001\"/>"));
}

/// The names the co-simulation scripts use.
#[test]
fn contract_names_are_present() {
    let contract = "crankSpeed throttle batteryCells batteryCapacity batteryResistance socStart \
        torqueConstant motorResistance noLoadCurrent rotorInertia gearRatio gearEfficiency \
        crankTorque motorCurrent batteryCurrent batteryVoltage openCircuitVoltage motorVoltage \
        stateOfCharge motorSpeed reflectedInertia batteryEnergy batteryLoss copperLoss \
        frictionLoss gearLoss shaftWork";
    for n in contract.split_whitespace() {
        assert!(variables::by_name(n).is_some(), "{n} missing");
    }
}

#[test]
fn passes_the_shared_fmi3_checks() {
    check_model3::<DriveFmu>(&FIXTURE);
}
