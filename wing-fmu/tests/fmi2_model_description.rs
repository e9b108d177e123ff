//! The checked-in modelDescription.xml and README variable table are what the table
//! generates; regenerate them with
//! `cargo run --release -p packaging -- --write-model-description modelDescription/modelDescription.xml`
//! and `--print-variables`.

use flapping_wing_fmu::{variables, VehicleFmu};
use fmi2_slave::xml;

#[test]
fn checked_in_model_description_is_up_to_date() {
    let path = concat!(
        env!("CARGO_MANIFEST_DIR"),
        "/../modelDescription/modelDescription.xml"
    );
    let checked_in =
        std::fs::read_to_string(path).expect("modelDescription/modelDescription.xml exists");
    let generated = xml::model_description::<VehicleFmu>();
    assert!(
        checked_in == generated,
        "modelDescription/modelDescription.xml differs from what the variable table generates; run \
         `cargo run --release -p packaging -- --write-model-description modelDescription/modelDescription.xml`"
    );
}

#[test]
fn readme_variable_table_is_up_to_date() {
    let readme = std::fs::read_to_string(concat!(env!("CARGO_MANIFEST_DIR"), "/../README.md"))
        .expect("README.md exists");
    let table = xml::variables_markdown::<VehicleFmu>();
    assert!(
        readme.contains(&table),
        "README.md's variable table differs from the table; paste `cargo run -q --release -p packaging -- --print-variables`"
    );
}

#[test]
fn xml_carries_the_guid_and_every_variable_in_order() {
    let x = xml::model_description::<VehicleFmu>();
    assert!(x.contains(&format!("guid=\"{}\"", variables::guid())));
    let mut at = 0;
    for v in variables::VARIABLES {
        let needle = format!("name=\"{}\" valueReference=\"{}\"", v.name, v.vr);
        let found = x[at..]
            .find(&needle)
            .unwrap_or_else(|| panic!("{} missing or out of order", v.name));
        at += found;
    }
    for d in ["crankAngle", "crankSpeed", "crankWork", "aeroWork"] {
        let state = variables::table().index_of(d).unwrap();
        assert!(
            x.contains(&format!("derivative=\"{state}\"")),
            "der({d}) declares its state"
        );
    }
}

#[test]
fn xml_elements_are_in_schema_order() {
    let x = xml::model_description::<VehicleFmu>();
    let order = [
        "<ModelExchange",
        "<CoSimulation",
        "<UnitDefinitions>",
        "<LogCategories>",
        "<DefaultExperiment",
        "<ModelVariables>",
        "<ModelStructure>",
        "<Outputs>",
        "<Derivatives>",
        "<InitialUnknowns>",
    ];
    let pos: Vec<usize> = order
        .iter()
        .map(|e| x.find(e).unwrap_or_else(|| panic!("{e} missing")))
        .collect();
    assert!(pos.windows(2).all(|w| w[0] < w[1]), "{pos:?}");
}
