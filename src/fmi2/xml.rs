//! modelDescription.xml, generated from the variable table with quick-xml in the order of the
//! FMI 2.0 schema (fmi2ModelDescription.xsd).

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;

use super::instance::LOG_CATEGORIES;
use super::variables::{self, format_real, Access, Causality, InitialDeps, VARIABLES};

/// The model identifier: the name of the shared library and of the .fmu.
pub const MODEL_IDENTIFIER: &str = "FlappingWing";

/// The default experiment: start, stop and step size [s].
pub const DEFAULT_EXPERIMENT: (f64, f64, f64) = (0.0, 2.0, 1e-3);

type W = Writer<Vec<u8>>;

fn start(w: &mut W, name: &str, attrs: &[(&str, &str)]) -> std::io::Result<()> {
    w.write_event(Event::Start(
        BytesStart::new(name).with_attributes(attrs.iter().copied()),
    ))
}

fn empty(w: &mut W, name: &str, attrs: &[(&str, &str)]) -> std::io::Result<()> {
    w.write_event(Event::Empty(
        BytesStart::new(name).with_attributes(attrs.iter().copied()),
    ))
}

fn end(w: &mut W, name: &str) -> std::io::Result<()> {
    w.write_event(Event::End(BytesEnd::new(name)))
}

fn index_list(indices: impl IntoIterator<Item = usize>) -> String {
    indices
        .into_iter()
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

/// The complete modelDescription.xml.
pub fn model_description() -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    write_all(&mut w).expect("writing XML to memory cannot fail");
    let mut s = String::from_utf8(w.into_inner()).expect("quick-xml writes UTF-8");
    s.push('\n');
    s
}

fn write_all(w: &mut W) -> std::io::Result<()> {
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let guid = variables::guid();
    let version = env!("CARGO_PKG_VERSION");
    let tool = format!("flapping-wing {version}");
    start(
        w,
        "fmiModelDescription",
        &[
            ("fmiVersion", "2.0"),
            ("modelName", MODEL_IDENTIFIER),
            ("guid", &guid),
            ("description", "Flapping-wing micro air vehicle (Madangopal, Khan, Agrawal 2005): crank-driven four-bar wings, rigid-link dynamics, DeLaurier strip aerodynamics, tension springs"),
            ("version", version),
            ("license", "MIT OR Apache-2.0"),
            ("generationTool", &tool),
            ("variableNamingConvention", "flat"),
            ("numberOfEventIndicators", "0"),
        ],
    )?;
    empty(
        w,
        "CoSimulation",
        &[
            ("modelIdentifier", MODEL_IDENTIFIER),
            ("needsExecutionTool", "false"),
            ("canHandleVariableCommunicationStepSize", "true"),
            ("canInterpolateInputs", "true"),
            ("maxOutputDerivativeOrder", "0"),
            ("canRunAsynchronuously", "false"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canNotUseMemoryManagementFunctions", "true"),
            ("canGetAndSetFMUstate", "true"),
            ("canSerializeFMUstate", "true"),
            ("providesDirectionalDerivative", "false"),
        ],
    )?;

    start(w, "UnitDefinitions", &[])?;
    for u in variables::UNITS {
        start(w, "Unit", &[("name", u.name)])?;
        let exps = [("kg", u.kg), ("m", u.m), ("s", u.s), ("rad", u.rad)];
        let texts: Vec<(&str, String)> = exps
            .iter()
            .filter(|(_, e)| *e != 0)
            .map(|(n, e)| (*n, e.to_string()))
            .collect();
        let attrs: Vec<(&str, &str)> = texts.iter().map(|(n, e)| (*n, e.as_str())).collect();
        empty(w, "BaseUnit", &attrs)?;
        for (name, factor) in u.display {
            empty(
                w,
                "DisplayUnit",
                &[("name", name), ("factor", &format_real(*factor))],
            )?;
        }
        end(w, "Unit")?;
    }
    end(w, "UnitDefinitions")?;

    start(w, "LogCategories", &[])?;
    for (name, description) in LOG_CATEGORIES {
        empty(
            w,
            "Category",
            &[("name", name), ("description", description)],
        )?;
    }
    end(w, "LogCategories")?;

    let (t0, t1, h) = DEFAULT_EXPERIMENT;
    empty(
        w,
        "DefaultExperiment",
        &[
            ("startTime", &format_real(t0)),
            ("stopTime", &format_real(t1)),
            ("stepSize", &format_real(h)),
        ],
    )?;

    start(w, "ModelVariables", &[])?;
    for (i, v) in VARIABLES.iter().enumerate() {
        w.write_event(Event::Comment(quick_xml::events::BytesText::new(&format!(
            " index {} ",
            i + 1
        ))))?;
        let vr = v.vr.to_string();
        let mut attrs = vec![
            ("name", v.name),
            ("valueReference", vr.as_str()),
            ("description", v.description),
            ("causality", v.causality_name()),
            ("variability", v.variability()),
        ];
        if let Some(initial) = v.initial() {
            attrs.push(("initial", initial));
        }
        start(w, "ScalarVariable", &attrs)?;
        let start_text = v.start_text();
        let mut type_attrs = Vec::new();
        if let Some(u) = v.unit {
            type_attrs.push(("unit", u));
        }
        if let Some(d) = v.display_unit {
            type_attrs.push(("displayUnit", d));
        }
        if let Some(s) = &start_text {
            type_attrs.push(("start", s.as_str()));
        }
        empty(w, v.base_type().name(), &type_attrs)?;
        end(w, "ScalarVariable")?;
    }
    end(w, "ModelVariables")?;

    let input = variables::index_of("crankTorque").expect("the table has crankTorque");
    let knowns: Vec<usize> = VARIABLES
        .iter()
        .enumerate()
        .filter(|(_, v)| v.causality() != Causality::Output)
        .map(|(i, _)| i + 1)
        .collect();
    start(w, "ModelStructure", &[])?;
    start(w, "Outputs", &[])?;
    for (i, v) in VARIABLES.iter().enumerate() {
        if let Access::RealOutput { feedthrough, .. } = v.access {
            let deps = if feedthrough {
                input.to_string()
            } else {
                String::new()
            };
            empty(
                w,
                "Unknown",
                &[("index", &(i + 1).to_string()), ("dependencies", &deps)],
            )?;
        }
    }
    end(w, "Outputs")?;
    start(w, "InitialUnknowns", &[])?;
    for (i, v) in VARIABLES.iter().enumerate() {
        if let Access::RealOutput { initial, .. } = v.access {
            let deps = match initial {
                InitialDeps::AllKnowns => index_list(knowns.iter().copied()),
                InitialDeps::Only(names) => {
                    let mut idx: Vec<usize> = names
                        .iter()
                        .map(|n| variables::index_of(n).expect("checked by a test"))
                        .collect();
                    idx.sort_unstable();
                    index_list(idx)
                }
            };
            empty(
                w,
                "Unknown",
                &[("index", &(i + 1).to_string()), ("dependencies", &deps)],
            )?;
        }
    }
    end(w, "InitialUnknowns")?;
    end(w, "ModelStructure")?;
    end(w, "fmiModelDescription")
}

/// The variable table as Markdown (for the README and the FMU's documentation).
pub fn variables_markdown() -> String {
    let mut s = String::from("| name | vr | type | causality | unit | start | description |\n|---|---|---|---|---|---|---|\n");
    for v in VARIABLES {
        let unit = match (v.unit, v.display_unit) {
            (Some(u), Some(d)) => format!("{u} ({d})"),
            (Some(u), None) => u.to_owned(),
            _ => String::new(),
        };
        s.push_str(&format!(
            "| `{}` | {} | {} | {} | {} | {} | {} |\n",
            v.name,
            v.vr,
            v.base_type().name(),
            v.causality_name(),
            unit,
            v.start_text().unwrap_or_default(),
            v.description
        ));
    }
    s
}
