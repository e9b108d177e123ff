//! The coupled vehicle as an SSP 1.0 package (`target/ssp/FlappingVehicle.ssp`): the one
//! place the coupling is written down. The Python masters, libcosim, ecos and the tests all
//! read it back from the package's `SystemStructure.ssd`.
//!
//! The package holds `SystemStructure.ssd` (both components, their connectors with the units
//! of the FMUs' own modelDescription.xml, the two connections, the default experiment),
//! `resources/FlappingWing.fmu`, `resources/DcMotorDrive.fmu` and one parameter set (`.ssv`)
//! per component with the spin-up from rest. Every real crosses the file boundary in Rust's
//! shortest round-trip form (`{:?}`), which parses back to the same bits.

use std::collections::BTreeMap;
use std::io::{Read, Write};
use std::path::Path;

use quick_xml::events::attributes::Attribute;
use quick_xml::events::{BytesDecl, Event};
use quick_xml::{Reader, Writer};

/// A component of the system: its instance name and the FMU it instantiates.
#[derive(Debug, Clone, Copy)]
pub struct Component {
    /// Instance name (the SSD's `Component/@name`).
    pub name: &'static str,
    /// The FMU's model identifier: `resources/<ID>.fmu`.
    pub model_identifier: &'static str,
}

/// One end of a connection: component name and variable name.
#[derive(Debug, Clone, Copy)]
pub struct End {
    /// Component name.
    pub element: &'static str,
    /// Variable (connector) name.
    pub connector: &'static str,
}

/// An output-to-input connection.
#[derive(Debug, Clone, Copy)]
pub struct Connection {
    /// The output.
    pub from: End,
    /// The input it feeds.
    pub to: End,
}

/// A start value of the spin-up from rest.
#[derive(Debug, Clone, Copy)]
pub struct Start {
    /// Component name.
    pub element: &'static str,
    /// Parameter or input name.
    pub name: &'static str,
    /// Value, in the variable's unit.
    pub value: f64,
}

/// The system's name (the package is `<NAME>.ssp`).
pub const SYSTEM: &str = "FlappingVehicle";

/// The vehicle and its drive.
pub const COMPONENTS: [Component; 2] = [
    Component {
        name: "vehicle",
        model_identifier: "FlappingWing",
    },
    Component {
        name: "motor",
        model_identifier: "DcMotorDrive",
    },
];

/// The drive's torque drives the crank; the crank's speed loads the drive.
pub const CONNECTIONS: [Connection; 2] = [
    Connection {
        from: End {
            element: "motor",
            connector: "crankTorque",
        },
        to: End {
            element: "vehicle",
            connector: "crankTorque",
        },
    },
    Connection {
        from: End {
            element: "vehicle",
            connector: "crankSpeed",
        },
        to: End {
            element: "motor",
            connector: "crankSpeed",
        },
    },
];

/// Default experiment: start [s], stop [s], communication step [s] (fixed-step Jacobi).
pub const EXPERIMENT: (f64, f64, f64) = (0.0, 5.0, 1e-3);

/// Throttle of the delivered run: 22 rad/s (3.5 Hz) at the constant-speed mean load on a
/// fresh battery (`flapping-design drive` uses the same).
pub const THROTTLE: f64 = 0.843;

/// The vehicle's `driveInertia` [kg m^2]: the drive's rotor inertia reflected to the crank,
/// computed by the same function the DcMotorDrive FMU evaluates for its `reflectedInertia`
/// output (the drive crate's defaults, which are the FMU's parameter start values).
pub fn drive_inertia() -> f64 {
    dc_motor_drive::DriveParams::default().reflected_inertia()
}

/// The start values of the spin-up from rest.
pub fn starts() -> Vec<Start> {
    vec![
        Start {
            element: "vehicle",
            name: "crankSpeedStart",
            value: 0.0,
        },
        Start {
            element: "vehicle",
            name: "driveInertia",
            value: drive_inertia(),
        },
        Start {
            element: "motor",
            name: "throttle",
            value: THROTTLE,
        },
    ]
}

/// A real in its shortest round-trip form (reads back to the same bits).
pub fn real(x: f64) -> Result<String, String> {
    if x.is_finite() {
        Ok(format!("{x:?}"))
    } else {
        Err(format!("{x} cannot be written to an SSP file"))
    }
}

/// What the SSD needs of a variable of an FMU's modelDescription.xml.
#[derive(Debug, Clone, PartialEq)]
pub struct FmuVariable {
    /// `causality` (FMI 2.0 default: local).
    pub causality: String,
    /// The type element: Real, Integer, Boolean, String or Enumeration.
    pub kind: String,
    /// The Real's unit, if any.
    pub unit: Option<String>,
}

/// The parts of a modelDescription.xml the SSD copies: variables by name, and each unit's
/// BaseUnit attributes by unit name.
#[derive(Debug, Default, Clone)]
pub struct FmuInterface {
    /// Variables by name.
    pub variables: BTreeMap<String, FmuVariable>,
    /// Unit name -> BaseUnit attributes (kg, m, s, A, K, mol, cd, rad, factor, offset).
    pub units: BTreeMap<String, Vec<(String, String)>>,
}

fn attrs(e: &quick_xml::events::BytesStart) -> Result<BTreeMap<String, String>, String> {
    e.attributes()
        .map(|a| {
            let a = a.map_err(|e| e.to_string())?;
            let v = a
                .normalized_value(quick_xml::XmlVersion::Implicit1_0)
                .map_err(|e| e.to_string())?;
            Ok((a.key.as_ref().to_string(), v.into_owned()))
        })
        .collect()
}

/// Reads the variables and units of a modelDescription.xml.
pub fn parse_model_description(xml: &str) -> Result<FmuInterface, String> {
    let mut reader = Reader::from_str(xml);
    let mut out = FmuInterface::default();
    let mut variable: Option<(String, String)> = None;
    let mut unit: Option<String> = None;
    loop {
        let event = reader.read_event().map_err(|e| e.to_string())?;
        let (start, is_start) = match &event {
            Event::Start(e) => (e, true),
            Event::Empty(e) => (e, false),
            Event::End(e) => {
                match e.name().as_ref() {
                    "ScalarVariable" => variable = None,
                    "Unit" => unit = None,
                    _ => {}
                }
                continue;
            }
            Event::Eof => break,
            _ => continue,
        };
        let a = attrs(start)?;
        match start.name().as_ref() {
            "ScalarVariable" => {
                let name = a
                    .get("name")
                    .ok_or("ScalarVariable without a name")?
                    .clone();
                let causality = a
                    .get("causality")
                    .cloned()
                    .unwrap_or_else(|| "local".into());
                if is_start {
                    variable = Some((name, causality));
                }
            }
            kind @ ("Real" | "Integer" | "Boolean" | "String" | "Enumeration") => {
                if let Some((name, causality)) = &variable {
                    out.variables.insert(
                        name.clone(),
                        FmuVariable {
                            causality: causality.clone(),
                            kind: kind.to_string(),
                            unit: a.get("unit").cloned(),
                        },
                    );
                }
            }
            "Unit" => {
                let name = a.get("name").ok_or("Unit without a name")?.clone();
                out.units.insert(name.clone(), Vec::new());
                if is_start {
                    unit = Some(name);
                }
            }
            "BaseUnit" => {
                if let Some(u) = &unit {
                    out.units.insert(u.clone(), a.into_iter().collect());
                }
            }
            _ => {}
        }
    }
    Ok(out)
}

/// Reads modelDescription.xml from an FMU (a zip).
pub fn read_fmu_interface(fmu: &Path) -> Result<FmuInterface, String> {
    let file = std::fs::File::open(fmu).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut zip = zip::ZipArchive::new(file).map_err(|e| format!("{}: {e}", fmu.display()))?;
    let mut xml = String::new();
    zip.by_name("modelDescription.xml")
        .map_err(|e| format!("{}: modelDescription.xml: {e}", fmu.display()))?
        .read_to_string(&mut xml)
        .map_err(|e| format!("{}: modelDescription.xml: {e}", fmu.display()))?;
    parse_model_description(&xml).map_err(|e| format!("{}: {e}", fmu.display()))
}

/// A connector of the SSD: name, SSP kind and the variable it stands for.
#[derive(Debug, Clone, PartialEq)]
pub struct Connector {
    /// Variable name.
    pub name: String,
    /// SSP connector kind: input, output or parameter.
    pub kind: &'static str,
    /// The FMU variable.
    pub variable: FmuVariable,
}

/// The connectors of `component`: the variables of its connections and of its start values,
/// in that order, checked against the FMU (existence, causality, Real type, matching units).
pub fn connectors(
    component: &str,
    fmu: &FmuInterface,
    starts: &[Start],
) -> Result<Vec<Connector>, String> {
    let mut out: Vec<Connector> = Vec::new();
    let mut add = |name: &str, wanted: &[&str]| -> Result<(), String> {
        let v = fmu
            .variables
            .get(name)
            .ok_or_else(|| format!("{component}: the FMU has no variable {name}"))?;
        if !wanted.contains(&v.causality.as_str()) {
            return Err(format!(
                "{component}.{name}: causality {} is not one of {wanted:?}",
                v.causality
            ));
        }
        if v.kind != "Real" {
            return Err(format!("{component}.{name}: type {} is not Real", v.kind));
        }
        if out.iter().any(|c| c.name == name) {
            return Ok(());
        }
        let kind = match v.causality.as_str() {
            "input" => "input",
            "output" => "output",
            _ => "parameter",
        };
        out.push(Connector {
            name: name.to_string(),
            kind,
            variable: v.clone(),
        });
        Ok(())
    };
    for c in &CONNECTIONS {
        if c.from.element == component {
            add(c.from.connector, &["output"])?;
        }
        if c.to.element == component {
            add(c.to.connector, &["input"])?;
        }
    }
    for s in starts.iter().filter(|s| s.element == component) {
        add(s.name, &["parameter", "input"])?;
    }
    Ok(out)
}

type W = Writer<Vec<u8>>;
type XmlResult = std::io::Result<()>;

fn decl(w: &mut W) -> XmlResult {
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
}

const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
/// libcosim reads the fixed step from this annotation of the default experiment.
const NS_OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";

fn write_units(w: &mut W, tag: &str, units: &BTreeMap<String, Vec<(String, String)>>) -> XmlResult {
    if units.is_empty() {
        return Ok(());
    }
    w.create_element(tag).write_inner_content(|w| {
        for (name, base) in units {
            w.create_element("ssc:Unit")
                .with_attribute(("name", name.as_str()))
                .write_inner_content(|w| {
                    w.create_element("ssc:BaseUnit")
                        .with_attributes(base.iter().map(|(k, v)| (k.as_str(), v.as_str())))
                        .write_empty()?;
                    Ok(())
                })?;
        }
        Ok(())
    })?;
    Ok(())
}

/// The units `names` refer to, with their BaseUnit from the FMUs.
fn used_units<'a>(
    names: impl IntoIterator<Item = &'a str>,
    fmus: &[&FmuInterface],
) -> Result<BTreeMap<String, Vec<(String, String)>>, String> {
    let mut out = BTreeMap::new();
    for n in names {
        let base = fmus
            .iter()
            .find_map(|f| f.units.get(n))
            .ok_or_else(|| format!("unit {n} is not defined by the FMUs"))?;
        out.insert(n.to_string(), base.clone());
    }
    Ok(out)
}

/// The parameter set (`.ssv`) of `component`.
pub fn parameter_set(
    component: &str,
    connectors: &[Connector],
    fmu: &FmuInterface,
) -> Result<String, String> {
    let starts: Vec<Start> = starts()
        .into_iter()
        .filter(|s| s.element == component)
        .collect();
    let values: Vec<(Start, String, Option<String>)> = starts
        .iter()
        .map(|s| {
            let unit = connectors
                .iter()
                .find(|c| c.name == s.name)
                .and_then(|c| c.variable.unit.clone());
            Ok((*s, real(s.value)?, unit))
        })
        .collect::<Result<_, String>>()?;
    let units = used_units(values.iter().filter_map(|(_, _, u)| u.as_deref()), &[fmu])?;
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    let io = |e: std::io::Error| e.to_string();
    decl(&mut w).map_err(io)?;
    w.create_element("ssv:ParameterSet")
        .with_attributes([
            ("xmlns:ssv", NS_SSV),
            ("xmlns:ssc", NS_SSC),
            ("version", "1.0"),
            ("name", PARAMETER_SET),
        ])
        .write_inner_content(|w| {
            w.create_element("ssv:Parameters")
                .write_inner_content(|w| {
                    for (s, text, unit) in &values {
                        w.create_element("ssv:Parameter")
                            .with_attribute(("name", s.name))
                            .write_inner_content(|w| {
                                let mut e = w
                                    .create_element("ssv:Real")
                                    .with_attribute(("value", text.as_str()));
                                if let Some(u) = unit {
                                    e = e.with_attribute(("unit", u.as_str()));
                                }
                                e.write_empty()?;
                                Ok(())
                            })?;
                    }
                    Ok(())
                })?;
            write_units(w, "ssv:Units", &units)
        })
        .map_err(io)?;
    String::from_utf8(w.into_inner()).map_err(|e| e.to_string())
}

/// The name of every component's parameter set: hosts that select parameter sets by name
/// (ecos' `init(parameter_set=...)`, libcosim's named sets) apply both with it.
pub const PARAMETER_SET: &str = "spinUpFromRest";

/// The path of a component's parameter set inside the package.
pub fn parameter_set_path(component: &str) -> String {
    format!("resources/{component}.ssv")
}

/// `SystemStructure.ssd` for the FMUs' interfaces (in the order of [`COMPONENTS`]).
pub fn system_structure(fmus: &[FmuInterface; 2]) -> Result<String, String> {
    let all_starts = starts();
    let conns: Vec<Vec<Connector>> = COMPONENTS
        .iter()
        .zip(fmus)
        .map(|(c, f)| connectors(c.name, f, &all_starts))
        .collect::<Result<_, _>>()?;
    for c in &CONNECTIONS {
        let unit = |e: &End| {
            let i = COMPONENTS
                .iter()
                .position(|k| k.name == e.element)
                .ok_or_else(|| format!("no component {}", e.element))?;
            Ok::<_, String>(fmus[i].variables[e.connector].unit.clone())
        };
        let (a, b) = (unit(&c.from)?, unit(&c.to)?);
        if a != b {
            return Err(format!(
                "{}.{} ({a:?}) -> {}.{} ({b:?}): units differ",
                c.from.element, c.from.connector, c.to.element, c.to.connector
            ));
        }
    }
    let units = used_units(
        conns
            .iter()
            .flatten()
            .filter_map(|c| c.variable.unit.as_deref()),
        &[&fmus[0], &fmus[1]],
    )?;
    let (t0, t1, h) = EXPERIMENT;
    let (t0, t1, h) = (real(t0)?, real(t1)?, real(h)?);
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    let io = |e: std::io::Error| e.to_string();
    decl(&mut w).map_err(io)?;
    w.create_element("ssd:SystemStructureDescription")
        .with_attributes([
            ("xmlns:ssd", NS_SSD),
            ("xmlns:ssc", NS_SSC),
            ("xmlns:ssv", NS_SSV),
            ("xmlns:osp", NS_OSP),
            ("version", "1.0"),
            ("name", SYSTEM),
            ("generationTool", concat!("packaging ", env!("CARGO_PKG_VERSION"))),
        ])
        .write_inner_content(|w| {
            w.create_element("ssd:System")
                .with_attributes([
                    ("name", SYSTEM),
                    (
                        "description",
                        "Flapping-wing vehicle driven from rest by the battery, DC motor and gearbox",
                    ),
                ])
                .write_inner_content(|w| {
                    w.create_element("ssd:Elements").write_inner_content(|w| {
                        for (c, cs) in COMPONENTS.iter().zip(&conns) {
                            let source = format!("resources/{}.fmu", c.model_identifier);
                            w.create_element("ssd:Component")
                                .with_attributes([
                                    ("name", c.name),
                                    ("type", "application/x-fmu-sharedlibrary"),
                                    ("source", source.as_str()),
                                ])
                                .write_inner_content(|w| {
                                    w.create_element("ssd:Connectors").write_inner_content(|w| {
                                        for k in cs {
                                            w.create_element("ssd:Connector")
                                                .with_attributes([
                                                    ("name", k.name.as_str()),
                                                    ("kind", k.kind),
                                                ])
                                                .write_inner_content(|w| {
                                                    let mut e = w.create_element("ssc:Real");
                                                    if let Some(u) = &k.variable.unit {
                                                        e = e.with_attribute(Attribute::from((
                                                            "unit",
                                                            u.as_str(),
                                                        )));
                                                    }
                                                    e.write_empty()?;
                                                    Ok(())
                                                })?;
                                        }
                                        Ok(())
                                    })?;
                                    let ssv = parameter_set_path(c.name);
                                    w.create_element("ssd:ParameterBindings")
                                        .write_inner_content(|w| {
                                            w.create_element("ssd:ParameterBinding")
                                                .with_attribute(("source", ssv.as_str()))
                                                .write_empty()?;
                                            Ok(())
                                        })?;
                                    Ok(())
                                })?;
                        }
                        Ok(())
                    })?;
                    w.create_element("ssd:Connections").write_inner_content(|w| {
                        for c in &CONNECTIONS {
                            w.create_element("ssd:Connection")
                                .with_attributes([
                                    ("startElement", c.from.element),
                                    ("startConnector", c.from.connector),
                                    ("endElement", c.to.element),
                                    ("endConnector", c.to.connector),
                                ])
                                .write_empty()?;
                        }
                        Ok(())
                    })?;
                    Ok(())
                })?;
            write_units(w, "ssd:Units", &units)?;
            w.create_element("ssd:DefaultExperiment")
                .with_attributes([("startTime", t0.as_str()), ("stopTime", t1.as_str())])
                .write_inner_content(|w| {
                    w.create_element("ssd:Annotations").write_inner_content(|w| {
                        w.create_element("ssc:Annotation")
                            .with_attribute(("type", "com.opensimulationplatform"))
                            .write_inner_content(|w| {
                                w.create_element("osp:Algorithm").write_inner_content(|w| {
                                    w.create_element("osp:FixedStepAlgorithm")
                                        .with_attribute(("baseStepSize", h.as_str()))
                                        .write_empty()?;
                                    Ok(())
                                })?;
                                Ok(())
                            })?;
                        Ok(())
                    })?;
                    Ok(())
                })?;
            Ok(())
        })
        .map_err(io)?;
    String::from_utf8(w.into_inner()).map_err(|e| e.to_string())
}

/// Writes `<dir>/FlappingVehicle.ssp` from the FMUs in `fmu_dir` (`<ID>.fmu`); returns its path.
pub fn write_package(fmu_dir: &Path, dir: &Path) -> Result<std::path::PathBuf, String> {
    let paths = COMPONENTS.map(|c| fmu_dir.join(format!("{}.fmu", c.model_identifier)));
    let fmus = [
        read_fmu_interface(&paths[0])?,
        read_fmu_interface(&paths[1])?,
    ];
    let mut entries: Vec<(String, Vec<u8>)> = vec![(
        "SystemStructure.ssd".into(),
        system_structure(&fmus)?.into_bytes(),
    )];
    let all_starts = starts();
    for ((c, f), p) in COMPONENTS.iter().zip(&fmus).zip(&paths) {
        let cs = connectors(c.name, f, &all_starts)?;
        entries.push((
            parameter_set_path(c.name),
            parameter_set(c.name, &cs, f)?.into_bytes(),
        ));
        let bytes = std::fs::read(p).map_err(|e| format!("{}: {e}", p.display()))?;
        entries.push((format!("resources/{}.fmu", c.model_identifier), bytes));
    }
    std::fs::create_dir_all(dir).map_err(|e| format!("{}: {e}", dir.display()))?;
    let out = dir.join(format!("{SYSTEM}.ssp"));
    let file = std::fs::File::create(&out).map_err(|e| format!("{}: {e}", out.display()))?;
    let mut zip = zip::ZipWriter::new(file);
    let opts = zip::write::SimpleFileOptions::default()
        .compression_method(zip::CompressionMethod::Deflated);
    for (name, bytes) in entries {
        zip.start_file(name.as_str(), opts)
            .map_err(|e| format!("zip {name}: {e}"))?;
        zip.write_all(&bytes)
            .map_err(|e| format!("zip {name}: {e}"))?;
    }
    zip.finish().map_err(|e| format!("zip: {e}"))?;
    Ok(out)
}

#[cfg(test)]
mod tests {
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
}
