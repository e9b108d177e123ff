//! The SSP writer against a small modelDescription.xml.

use quick_xml::Writer;

use super::*;

const MD: &str = r#"<?xml version="1.0"?>
<fmiModelDescription>
  <UnitDefinitions>
<Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
<Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
  </UnitDefinitions>
  <ModelVariables>
<ScalarVariable name="crankTorque" valueReference="1" causality="output"><Real unit="N.m"/></ScalarVariable>
<ScalarVariable name="crankSpeed" valueReference="2" causality="input"><Real unit="rad/s" start="0"/></ScalarVariable>
<ScalarVariable name="throttle" valueReference="3" causality="input"><Real start="0.843"/></ScalarVariable>
<ScalarVariable name="flag" valueReference="4" causality="parameter"><Boolean start="false"/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#;

#[test]
fn reads_variables_and_units() {
    let f = parse_model_description(MD).unwrap();
    assert_eq!(f.variables["crankTorque"].causality, "output");
    assert_eq!(f.variables["crankSpeed"].unit.as_deref(), Some("rad/s"));
    assert_eq!(f.variables["throttle"].unit, None);
    assert_eq!(f.variables["flag"].kind, "Boolean");
    assert_eq!(
        f.units["N.m"],
        vec![
            ("kg".to_string(), "1".to_string()),
            ("m".into(), "2".into()),
            ("s".into(), "-2".into())
        ]
    );
}

#[test]
fn motor_connectors_follow_the_connection_list() {
    let f = parse_model_description(MD).unwrap();
    let cs = connectors("motor", &f, &starts()).unwrap();
    let names: Vec<(&str, &str)> = cs.iter().map(|c| (c.name.as_str(), c.kind)).collect();
    assert_eq!(
        names,
        [
            ("crankTorque", "output"),
            ("crankSpeed", "input"),
            ("throttle", "input")
        ]
    );
}

#[test]
fn a_connection_to_a_missing_or_wrong_variable_is_an_error() {
    let mut f = parse_model_description(MD).unwrap();
    f.variables.get_mut("crankTorque").unwrap().causality = "input".into();
    let e = connectors("motor", &f, &starts()).unwrap_err();
    assert!(
        e.contains("motor.crankTorque") && e.contains("causality"),
        "{e}"
    );
    f.variables.remove("crankTorque");
    let e = connectors("motor", &f, &starts()).unwrap_err();
    assert!(e.contains("no variable crankTorque"), "{e}");
}

#[test]
fn reals_read_back_bit_identical() {
    for x in [drive_inertia(), THROTTLE, 1e-3, 0.1 + 0.2, 5.0, 0.0, 1e-300] {
        let text = real(x).unwrap();
        assert_eq!(
            text.parse::<f64>().unwrap().to_bits(),
            x.to_bits(),
            "{text}"
        );
    }
    assert!(real(f64::NAN).is_err());
    // The drive's N^2 J_rotor is not the decimal 1.07325e-4 (one ulp apart).
    assert_eq!(real(drive_inertia()).unwrap(), "0.00010732499999999999");
}

#[test]
fn the_parameter_set_escapes_and_carries_units() {
    let f = parse_model_description(MD).unwrap();
    let cs = connectors("motor", &f, &starts()).unwrap();
    let ssv = parameter_set("motor", &cs, &f).unwrap();
    assert!(ssv.contains(r#"<ssv:Parameter name="throttle">"#), "{ssv}");
    assert!(ssv.contains(r#"<ssv:Real value="0.843"/>"#), "{ssv}");
    // Attribute values are escaped by the writer.
    let mut w = Writer::new(Vec::new());
    w.create_element("a")
        .with_attribute(("b", "x<\"&'"))
        .write_empty()
        .unwrap();
    assert_eq!(
        String::from_utf8(w.into_inner()).unwrap(),
        r#"<a b="x&lt;&quot;&amp;&apos;"/>"#
    );
}
