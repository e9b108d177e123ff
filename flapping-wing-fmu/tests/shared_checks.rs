//! The checks every FMU passes, FMI 2.0 and FMI 3.0 (fmi_check::harness: the variable table, the checked-in
//! modelDescription/modelDescription.xml and the table in docs/fmi.md, the GUID, the exported
//! symbols, the C-API state machine, FMU states and random call sequences), on FlappingWing.
//! Regenerate the checked-in files with `cargo run --release -p packaging`.

use flapping_wing_fmu::VehicleFmu;
use fmi_check::harness::{check_model, check_model3, Fixture};

const FIXTURE: Fixture = Fixture {
    model_description: "modelDescription/modelDescription.xml",
    regenerate: "cargo run --release -p packaging -- --write-model-description modelDescription/modelDescription.xml",
    model_description3: "modelDescription/fmi3/FlappingWing.xml",
    regenerate3: "cargo run --release -p packaging -- --write-fmi3-model-description modelDescription/fmi3/FlappingWing.xml",
    print_variables: "cargo run -q --release -p packaging -- --print-variables",
    cdylib: "flapping_wing_cdylib",
    states: &["crankAngle", "crankSpeed", "crankWork", "aeroWork"],
    ranges: ["100", "0..=34, 40, 50..=75, 80..=83", "200"],
    parameters: &[("springStiffness", 100.0)],
    inputs: |t| vec![0.06 + 0.02 * libm::sin(7.0 * t)],
    vary: ("wingChord", [0.12, 0.16, 0.2]),
    sequences: 48,
};

#[test]
fn passes_the_shared_fmi2_checks() {
    check_model::<VehicleFmu>(&FIXTURE);
}

#[test]
fn passes_the_shared_fmi3_checks() {
    check_model3::<VehicleFmu>(&FIXTURE);
}
