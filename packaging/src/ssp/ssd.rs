//! `SystemStructure.ssd`: the components with their connectors and parameter bindings, the
//! connections (units checked equal at both ends), OMSimulator's annotation of the system
//! (fixed-step master, step, tolerance), the units and the default experiment with libcosim's
//! fixed-step annotation.

use quick_xml::events::attributes::Attribute;
use quick_xml::Writer;

use super::connectors::{connectors, Connector};
use super::coupling::{
    starts, tolerance, Component, End, COMPONENTS, CONNECTIONS, EXPERIMENT, SYSTEM,
};
use super::interface::FmuInterface;
use super::ssv::parameter_set_path;
use super::xml_writing::{
    decimal, decl, real, used_units, write_units, XmlResult, NS_OMS, NS_OSP, NS_SSC, NS_SSD,
    NS_SSV, W,
};

/// `SystemStructure.ssd` for the FMUs' interfaces (in the order of [`COMPONENTS`]).
pub fn system_structure(fmus: &[FmuInterface; 2]) -> Result<String, String> {
    let all_starts = starts();
    let conns: Vec<Vec<Connector>> = COMPONENTS
        .iter()
        .zip(fmus)
        .map(|(c, f)| connectors(c.name, f, &all_starts))
        .collect::<Result<_, _>>()?;
    check_connection_units(fmus)?;
    let units = used_units(
        conns
            .iter()
            .flatten()
            .filter_map(|c| c.variable.unit.as_deref()),
        &[&fmus[0], &fmus[1]],
    )?;
    let (t0, t1, h) = EXPERIMENT;
    let (oms_h, oms_tol) = (decimal(h)?, decimal(tolerance())?);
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
            ("xmlns:oms", NS_OMS),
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
                            write_component(w, c, cs)?;
                        }
                        Ok(())
                    })?;
                    write_connections(w)?;
                    write_openmodelica_annotation(w, &oms_h, &oms_tol)
                })?;
            write_units(w, "ssd:Units", &units)?;
            write_default_experiment(w, &t0, &t1, &h)
        })
        .map_err(io)?;
    String::from_utf8(w.into_inner()).map_err(|e| e.to_string())
}

/// Both ends of every connection have the same unit (or none).
fn check_connection_units(fmus: &[FmuInterface; 2]) -> Result<(), String> {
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
    Ok(())
}

/// `ssd:Component`: the FMU in `resources/`, its connectors and its parameter binding.
fn write_component(w: &mut W, c: &Component, cs: &[Connector]) -> XmlResult {
    let source = format!("resources/{}.fmu", c.model_identifier);
    w.create_element("ssd:Component")
        .with_attributes([
            ("name", c.name),
            ("type", "application/x-fmu-sharedlibrary"),
            ("source", source.as_str()),
        ])
        .write_inner_content(|w| {
            w.create_element("ssd:Connectors")
                .write_inner_content(|w| {
                    for k in cs {
                        w.create_element("ssd:Connector")
                            .with_attributes([("name", k.name.as_str()), ("kind", k.kind)])
                            .write_inner_content(|w| {
                                let mut e = w.create_element("ssc:Real");
                                if let Some(u) = &k.variable.unit {
                                    e = e.with_attribute(Attribute::from(("unit", u.as_str())));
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
    Ok(())
}

/// `ssd:Connections`: [`CONNECTIONS`] in order.
fn write_connections(w: &mut W) -> XmlResult {
    w.create_element("ssd:Connections")
        .write_inner_content(|w| {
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
}

/// The system's `ssd:Annotations`: OMSimulator's, which it reads the system's type from (a
/// co-simulation system with the fixed-step master `oms-ma`: step every FMU, then pass the
/// values along the connections in dependency order) with the step `h` [s] and the FMUs'
/// relative tolerance `tol`, both `xs:decimal`. OMSimulator reads only the first
/// `ssc:Annotation` here, so this one must stay first.
fn write_openmodelica_annotation(w: &mut W, h: &str, tol: &str) -> XmlResult {
    w.create_element("ssd:Annotations")
        .write_inner_content(|w| {
            w.create_element("ssc:Annotation")
                .with_attribute(("type", "org.openmodelica"))
                .write_inner_content(|w| {
                    w.create_element("oms:Annotations")
                        .write_inner_content(|w| {
                            w.create_element("oms:SimulationInformation")
                                .write_inner_content(|w| {
                                    w.create_element("oms:FixedStepMaster")
                                        .with_attributes([
                                            ("description", "oms-ma"),
                                            ("stepSize", h),
                                            ("relativeTolerance", tol),
                                        ])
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
}

/// `ssd:DefaultExperiment` from `t0` to `t1` [s], with libcosim's fixed step `h` [s].
fn write_default_experiment(w: &mut W, t0: &str, t1: &str, h: &str) -> XmlResult {
    w.create_element("ssd:DefaultExperiment")
        .with_attributes([("startTime", t0), ("stopTime", t1)])
        .write_inner_content(|w| {
            w.create_element("ssd:Annotations")
                .write_inner_content(|w| {
                    w.create_element("ssc:Annotation")
                        .with_attribute(("type", "com.opensimulationplatform"))
                        .write_inner_content(|w| {
                            w.create_element("osp:Algorithm").write_inner_content(|w| {
                                w.create_element("osp:FixedStepAlgorithm")
                                    .with_attribute(("baseStepSize", h))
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
}
