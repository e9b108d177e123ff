//! modelDescription.xml, generated from a model's variable table with quick-xml in the order
//! of the FMI 2.0 schema (fmi2ModelDescription.xsd). Model exchange and co-simulation are
//! both declared, with the same model identifier.

use quick_xml::events::{BytesDecl, BytesEnd, BytesStart, Event};
use quick_xml::Writer;

use crate::instance::{table, LOG_CATEGORIES};
use crate::model::{guid, Model};
use crate::variables::{format_real, Access, Causality, InitialDeps, Table};

pub(crate) type W = Writer<Vec<u8>>;

pub(crate) fn start(w: &mut W, name: &str, attrs: &[(&str, &str)]) -> std::io::Result<()> {
    w.write_event(Event::Start(
        BytesStart::new(name).with_attributes(attrs.iter().copied()),
    ))
}

pub(crate) fn empty(w: &mut W, name: &str, attrs: &[(&str, &str)]) -> std::io::Result<()> {
    w.write_event(Event::Empty(
        BytesStart::new(name).with_attributes(attrs.iter().copied()),
    ))
}

pub(crate) fn end(w: &mut W, name: &str) -> std::io::Result<()> {
    w.write_event(Event::End(BytesEnd::new(name)))
}

pub(crate) fn index_list(indices: impl IntoIterator<Item = usize>) -> String {
    indices
        .into_iter()
        .map(|i| i.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

/// The complete modelDescription.xml of a model.
pub fn model_description<M: Model>() -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    write_all::<M>(&mut w).expect("writing XML to memory cannot fail");
    let mut s = String::from_utf8(w.into_inner()).expect("quick-xml writes UTF-8");
    s.push('\n');
    s
}

/// Dependencies as sorted 1-based indices.
fn indices<S: Default, O>(t: &Table<S, O>, names: &[&str]) -> String {
    let mut idx: Vec<usize> = names
        .iter()
        .map(|n| t.index_of(n).expect("checked by Table::check"))
        .collect();
    idx.sort_unstable();
    index_list(idx)
}

fn write_all<M: Model>(w: &mut W) -> std::io::Result<()> {
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let guid = guid::<M>();
    let t = table::<M>();
    let vars = M::variables();
    start(
        w,
        "fmiModelDescription",
        &[
            ("fmiVersion", "2.0"),
            ("modelName", M::MODEL_IDENTIFIER),
            ("guid", &guid),
            ("description", M::DESCRIPTION),
            ("version", M::VERSION),
            ("license", M::LICENSE),
            ("generationTool", M::GENERATION_TOOL),
            ("variableNamingConvention", "flat"),
            ("numberOfEventIndicators", "0"),
        ],
    )?;
    empty(
        w,
        "ModelExchange",
        &[
            ("modelIdentifier", M::MODEL_IDENTIFIER),
            ("needsExecutionTool", "false"),
            ("completedIntegratorStepNotNeeded", "true"),
            ("canBeInstantiatedOnlyOncePerProcess", "false"),
            ("canNotUseMemoryManagementFunctions", "true"),
            ("canGetAndSetFMUstate", "true"),
            ("canSerializeFMUstate", "true"),
            ("providesDirectionalDerivative", "false"),
        ],
    )?;
    empty(
        w,
        "CoSimulation",
        &[
            ("modelIdentifier", M::MODEL_IDENTIFIER),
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

    write_units::<M>(w)?;
    write_log_categories(w, "fmi2")?;
    write_default_experiment::<M>(w)?;
    start(w, "ModelVariables", &[])?;
    for (i, v) in vars.iter().enumerate() {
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
        let bounds = M::bounds(v).attributes(v.base_type());
        for (name, value) in &bounds {
            type_attrs.push((name, value.as_str()));
        }
        if let Some(s) = &start_text {
            type_attrs.push(("start", s.as_str()));
        }
        let derivative_of = match v.access {
            Access::RealDerivative { state, .. } => t.index_of(state).map(|i| i.to_string()),
            _ => None,
        };
        if let Some(d) = &derivative_of {
            type_attrs.push(("derivative", d.as_str()));
        }
        empty(w, v.base_type().name(), &type_attrs)?;
        end(w, "ScalarVariable")?;
    }
    end(w, "ModelVariables")?;

    let knowns: Vec<usize> = vars
        .iter()
        .enumerate()
        .filter(|(_, v)| matches!(v.causality(), Causality::Parameter | Causality::Input))
        .map(|(i, _)| i + 1)
        .collect();
    start(w, "ModelStructure", &[])?;
    start(w, "Outputs", &[])?;
    for (i, v) in vars.iter().enumerate() {
        if let Access::RealOutput { depends, .. } = v.access {
            empty(
                w,
                "Unknown",
                &[
                    ("index", &(i + 1).to_string()),
                    ("dependencies", &indices(&t, depends)),
                ],
            )?;
        }
    }
    end(w, "Outputs")?;
    let derivatives: Vec<_> = vars
        .iter()
        .enumerate()
        .filter_map(|(i, v)| match v.access {
            Access::RealDerivative { depends, .. } => Some((i + 1, depends)),
            _ => None,
        })
        .collect();
    if !derivatives.is_empty() {
        start(w, "Derivatives", &[])?;
        for (index, depends) in &derivatives {
            empty(
                w,
                "Unknown",
                &[
                    ("index", &index.to_string()),
                    ("dependencies", &indices(&t, depends)),
                ],
            )?;
        }
        end(w, "Derivatives")?;
    }
    // InitialUnknowns: every calculated output and derivative (the states are outputs),
    // ordered by index; each depends on parameters and inputs only.
    start(w, "InitialUnknowns", &[])?;
    for (i, v) in vars.iter().enumerate() {
        let initial = match v.access {
            Access::RealOutput { initial, .. } => initial,
            Access::RealDerivative { .. } => InitialDeps::AllKnowns,
            _ => continue,
        };
        let deps = match initial {
            InitialDeps::AllKnowns => index_list(knowns.iter().copied()),
            InitialDeps::Only(names) => indices(&t, names),
        };
        empty(
            w,
            "Unknown",
            &[("index", &(i + 1).to_string()), ("dependencies", &deps)],
        )?;
    }
    end(w, "InitialUnknowns")?;
    end(w, "ModelStructure")?;
    end(w, "fmiModelDescription")
}

/// UnitDefinitions (the same in FMI 2.0 and 3.0).
pub(crate) fn write_units<M: Model>(w: &mut W) -> std::io::Result<()> {
    start(w, "UnitDefinitions", &[])?;
    for u in M::units() {
        start(w, "Unit", &[("name", u.name)])?;
        let exps = [
            ("kg", u.kg),
            ("m", u.m),
            ("s", u.s),
            ("A", u.a),
            ("rad", u.rad),
        ];
        let texts: Vec<(&str, String)> = exps
            .iter()
            .filter(|(_, e)| *e != 0)
            .map(|(n, e)| (*n, e.to_string()))
            .collect();
        let factor = format_real(u.factor);
        let mut attrs: Vec<(&str, &str)> = texts.iter().map(|(n, e)| (*n, e.as_str())).collect();
        if u.factor != 1.0 {
            attrs.push(("factor", &factor));
        }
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

    Ok(())
}

/// LogCategories, the status names in the descriptions with the standard's `prefix`.
pub(crate) fn write_log_categories(w: &mut W, prefix: &str) -> std::io::Result<()> {
    start(w, "LogCategories", &[])?;
    for (name, description) in LOG_CATEGORIES {
        empty(
            w,
            "Category",
            &[
                ("name", name),
                ("description", &description.replace("fmi2", prefix)),
            ],
        )?;
    }
    end(w, "LogCategories")?;

    Ok(())
}

/// DefaultExperiment (the same in FMI 2.0 and 3.0).
pub(crate) fn write_default_experiment<M: Model>(w: &mut W) -> std::io::Result<()> {
    let (t0, t1, h) = M::DEFAULT_EXPERIMENT;
    empty(
        w,
        "DefaultExperiment",
        &[
            ("startTime", &format_real(t0)),
            ("stopTime", &format_real(t1)),
            ("stepSize", &format_real(h)),
        ],
    )?;

    Ok(())
}

/// The variable table as Markdown (its copy is in docs/fmi.md).
pub fn variables_markdown<M: Model>() -> String {
    let mut s = String::from("| name | vr | type | causality | unit | start | description |\n|---|---|---|---|---|---|---|\n");
    for v in M::variables() {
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
