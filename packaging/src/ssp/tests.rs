//! The SSP writer against a small modelDescription.xml.

use std::collections::BTreeMap;

use quick_xml::events::Event;
use quick_xml::{Reader, Writer};

use super::interface::attrs;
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

/// The vehicle's side of the coupling, for a whole SSD.
const VEHICLE_MD: &str = r#"<?xml version="1.0"?>
<fmiModelDescription>
  <UnitDefinitions>
<Unit name="N.m"><BaseUnit kg="1" m="2" s="-2"/></Unit>
<Unit name="rad/s"><BaseUnit s="-1" rad="1"/></Unit>
  </UnitDefinitions>
  <ModelVariables>
<ScalarVariable name="crankTorque" valueReference="1" causality="input"><Real unit="N.m" start="0"/></ScalarVariable>
<ScalarVariable name="crankSpeed" valueReference="2" causality="output"><Real unit="rad/s"/></ScalarVariable>
<ScalarVariable name="crankSpeedStart" valueReference="3" causality="parameter"><Real unit="rad/s" start="20"/></ScalarVariable>
<ScalarVariable name="driveInertia" valueReference="4" causality="parameter"><Real start="1e-4"/></ScalarVariable>
  </ModelVariables>
</fmiModelDescription>"#;

/// Every element of `xml` as (path of element names from the root, attributes), in document
/// order.
fn elements(xml: &str) -> Vec<(Vec<String>, BTreeMap<String, String>)> {
    let mut reader = Reader::from_str(xml);
    let (mut path, mut out) = (Vec::new(), Vec::new());
    loop {
        match reader.read_event().unwrap() {
            Event::Start(e) => {
                path.push(e.name().as_ref().to_string());
                out.push((path.clone(), attrs(&e).unwrap()));
            }
            Event::Empty(e) => {
                let mut p = path.clone();
                p.push(e.name().as_ref().to_string());
                out.push((p, attrs(&e).unwrap()));
            }
            Event::End(_) => {
                path.pop();
            }
            Event::Eof => break,
            _ => {}
        }
    }
    out
}

#[test]
fn the_system_carries_omsimulators_fixed_step_master_at_the_experiments_step() {
    let fmus = [
        parse_model_description(VEHICLE_MD).unwrap(),
        parse_model_description(MD).unwrap(),
    ];
    let ssd = system_structure(&fmus).unwrap();
    let els = elements(&ssd);
    let root = "ssd:SystemStructureDescription";
    assert_eq!(
        els[0].1["xmlns:oms"],
        "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"
    );
    // OMSimulator takes the system's type from the first ssc:Annotation of the system's
    // ssd:Annotations only: it must be OpenModelica's.
    let sys = [root, "ssd:System", "ssd:Annotations", "ssc:Annotation"];
    let first = els
        .iter()
        .find(|(p, _)| p == &sys)
        .expect("the system has an ssc:Annotation");
    assert_eq!(first.1["type"], "org.openmodelica", "{ssd}");
    let master_path = [
        root,
        "ssd:System",
        "ssd:Annotations",
        "ssc:Annotation",
        "oms:Annotations",
        "oms:SimulationInformation",
        "oms:FixedStepMaster",
    ];
    let masters: Vec<_> = els.iter().filter(|(p, _)| p == &master_path).collect();
    assert_eq!(masters.len(), 1, "{ssd}");
    let m = &masters[0].1;
    assert_eq!(m["description"], "oms-ma");
    let (_, t1, h) = EXPERIMENT;
    assert_eq!(m["stepSize"].parse::<f64>().unwrap().to_bits(), h.to_bits());
    let tol = m["relativeTolerance"].parse::<f64>().unwrap();
    assert_eq!(tol.to_bits(), 1e-8_f64.to_bits());
    assert_eq!(tol, ode_solver::Options::default().rtol);
    // xs:decimal (oms.xsd's type of both): no exponent.
    assert_eq!(m["relativeTolerance"], "0.00000001");
    assert!(!m["stepSize"].contains(['e', 'E']), "{}", m["stepSize"]);
    // The step is the default experiment's, which libcosim reads from the OSP annotation.
    let osp = els
        .iter()
        .find(|(p, _)| p.last().map(String::as_str) == Some("osp:FixedStepAlgorithm"))
        .unwrap();
    assert_eq!(osp.1["baseStepSize"].parse::<f64>().unwrap(), h);
    let exp = els
        .iter()
        .find(|(p, _)| p == &[root, "ssd:DefaultExperiment"])
        .unwrap();
    assert_eq!(exp.1["stopTime"].parse::<f64>().unwrap(), t1);
}

#[test]
fn decimals_have_no_exponent_and_read_back_bit_identical() {
    for x in [
        1e-8,
        1e-3,
        drive_inertia(),
        0.1 + 0.2,
        5.0,
        0.0,
        1e-300,
        1e21,
    ] {
        let text = decimal(x).unwrap();
        assert!(!text.contains(['e', 'E']), "{text}");
        assert_eq!(
            text.parse::<f64>().unwrap().to_bits(),
            x.to_bits(),
            "{text}"
        );
    }
    assert_eq!(decimal(1e-3).unwrap(), "0.001");
    assert!(decimal(f64::INFINITY).is_err());
}
