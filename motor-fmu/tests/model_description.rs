//! The checked-in modelDescription/DcMotorDrive.xml and the README's DcMotorDrive variable
//! table are what the table generates; regenerate them with
//! `cargo run --release -p packaging -- --model DcMotorDrive --write-model-description modelDescription/DcMotorDrive.xml`
//! and `cargo run -q --release -p packaging -- --model DcMotorDrive --print-variables`.

use dc_motor_drive_fmu::{variables, DriveFmu};
use fmi2_slave::xml;

fn workspace_file(name: &str) -> String {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("..")
        .join(name);
    std::fs::read_to_string(&path).unwrap_or_else(|e| panic!("{}: {e}", path.display()))
}

#[test]
fn checked_in_model_description_is_up_to_date() {
    let checked_in = workspace_file("modelDescription/DcMotorDrive.xml");
    assert!(
        checked_in == xml::model_description::<DriveFmu>(),
        "modelDescription/DcMotorDrive.xml differs from what the variable table generates; run \
         `cargo run --release -p packaging -- --model DcMotorDrive --write-model-description modelDescription/DcMotorDrive.xml`"
    );
}

#[test]
fn readme_variable_table_is_up_to_date() {
    let readme = workspace_file("README.md");
    assert!(
        readme.contains(&xml::variables_markdown::<DriveFmu>()),
        "README.md's DcMotorDrive variable table differs from the table; paste \
         `cargo run -q --release -p packaging -- --model DcMotorDrive --print-variables`"
    );
}

#[test]
fn xml_carries_the_guid_units_and_every_variable_in_order() {
    let x = xml::model_description::<DriveFmu>();
    assert!(x.contains(&format!("guid=\"{}\"", variables::guid())));
    assert!(x.contains("<ModelExchange modelIdentifier=\"DcMotorDrive\""));
    assert!(x.contains("<CoSimulation modelIdentifier=\"DcMotorDrive\""));
    assert!(
        x.contains("<BaseUnit s=\"1\" A=\"1\" factor=\"3600\"/>"),
        "A.h"
    );
    let mut at = 0;
    for v in variables::VARIABLES {
        let needle = format!("name=\"{}\" valueReference=\"{}\"", v.name, v.vr);
        at += x[at..]
            .find(&needle)
            .unwrap_or_else(|| panic!("{} missing or out of order", v.name));
    }
    for s in variables::table().state_names() {
        let i = variables::table().index_of(s).unwrap();
        assert!(x.contains(&format!("derivative=\"{i}\"")), "der({s})");
    }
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
