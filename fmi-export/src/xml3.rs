//! The FMI 3.0 modelDescription.xml, generated from the same variable table as the FMI 2.0
//! one, in the order of the FMI 3.0 schema (fmi3ModelDescription.xsd): model exchange and
//! co-simulation with the same model identifier, the table's variables as Float64, Int32
//! and Boolean elements, and the model structure by value reference. Units are declared as
//! the Reference FMUs declare them: a `Float64Type` with quantity and unit (and display
//! unit) per unit the variables use, each variable naming its type in `declaredType`.

use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;

use crate::instance::table;
use crate::model::{token, Model};
use crate::variables::{Access, BaseType, Causality, InitialDeps, Table, Variable};
use crate::xml::{
    empty, end, start, write_default_experiment, write_log_categories, write_units, W,
};

/// The complete FMI 3.0 modelDescription.xml of a model.
pub fn model_description<M: Model>() -> String {
    let mut w = Writer::new_with_indent(Vec::new(), b' ', 2);
    write_all::<M>(&mut w).expect("writing XML to memory cannot fail");
    let mut s = String::from_utf8(w.into_inner()).expect("quick-xml writes UTF-8");
    s.push('\n');
    s
}

/// Value references of named variables, sorted, space-separated.
fn vrs_of<S: Default, O>(t: &Table<S, O>, names: &[&str]) -> String {
    let mut vrs: Vec<u32> = names
        .iter()
        .map(|n| t.by_name(n).expect("checked by Table::check").vr)
        .collect();
    vrs.sort_unstable();
    list(vrs)
}

fn list(vrs: impl IntoIterator<Item = u32>) -> String {
    vrs.into_iter()
        .map(|v| v.to_string())
        .collect::<Vec<_>>()
        .join(" ")
}

/// The element name of a variable in FMI 3.0 (a structural parameter is a UInt64).
fn element<S, O>(v: &Variable<S, O>) -> &'static str
where
    S: Default,
{
    match v.base_type() {
        _ if v.structural => "UInt64",
        BaseType::Real => "Float64",
        BaseType::Integer => "Int32",
        BaseType::Boolean => "Boolean",
    }
}

/// The TypeDefinitions: one `Float64Type` per (unit, display unit) the variables and arrays
/// use, in the order of [`Model::units`] (a unit's plain type first, then one per display
/// unit in its order), as (type name, unit, display unit). The type is named after the
/// unit's quantity, `Angle`, and with a display unit `Angle.deg`.
pub fn declared_types<M: Model>() -> Vec<(String, &'static str, Option<&'static str>)> {
    let used: Vec<(Option<&str>, Option<&str>)> = M::variables()
        .iter()
        .map(|v| (v.unit, v.display_unit))
        .chain(M::arrays().iter().map(|a| (a.unit, None)))
        .collect();
    let mut types = Vec::new();
    for u in M::units() {
        let displays = std::iter::once(None).chain(u.display.iter().map(|(d, _)| Some(*d)));
        for d in displays {
            if used.contains(&(Some(u.name), d)) {
                let name = match d {
                    Some(d) => format!("{}.{d}", u.quantity),
                    None => u.quantity.to_owned(),
                };
                types.push((name, u.name, d));
            }
        }
    }
    types
}

/// The `declaredType` of a variable of `unit` shown in `display`.
fn declared_type(
    types: &[(String, &'static str, Option<&'static str>)],
    unit: &str,
    display: Option<&str>,
) -> String {
    types
        .iter()
        .find(|(_, u, d)| *u == unit && *d == display)
        .map(|(n, _, _)| n.clone())
        .expect("declared_types has every (unit, display unit) used")
}

fn write_type_definitions(
    w: &mut W,
    types: &[(String, &'static str, Option<&'static str>)],
    units: &[crate::variables::Unit],
) -> std::io::Result<()> {
    start(w, "TypeDefinitions", &[])?;
    for (name, unit, display) in types {
        let quantity = units
            .iter()
            .find(|u| u.name == *unit)
            .expect("a declared type's unit is the model's")
            .quantity;
        let mut attrs = vec![
            ("name", name.as_str()),
            ("quantity", quantity),
            ("unit", unit),
        ];
        if let Some(d) = display {
            attrs.push(("displayUnit", d));
        }
        empty(w, "Float64Type", &attrs)?;
    }
    end(w, "TypeDefinitions")
}

fn write_all<M: Model>(w: &mut W) -> std::io::Result<()> {
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))?;
    let token = token::<M>();
    let t = table::<M>();
    let vars = M::variables();
    start(
        w,
        "fmiModelDescription",
        &[
            ("fmiVersion", "3.0"),
            ("modelName", M::MODEL_IDENTIFIER),
            ("instantiationToken", &token),
            ("description", M::DESCRIPTION),
            ("version", M::VERSION),
            ("license", M::LICENSE),
            ("generationTool", M::GENERATION_TOOL),
            ("variableNamingConvention", "flat"),
        ],
    )?;
    let common = [
        ("modelIdentifier", M::MODEL_IDENTIFIER),
        ("needsExecutionTool", "false"),
        ("canBeInstantiatedOnlyOncePerProcess", "false"),
        ("canGetAndSetFMUState", "true"),
        ("canSerializeFMUState", "true"),
        ("providesDirectionalDerivatives", "false"),
        ("providesAdjointDerivatives", "false"),
        ("providesPerElementDependencies", "false"),
    ];
    let mut me = common.to_vec();
    me.extend([
        ("needsCompletedIntegratorStep", "false"),
        ("providesEvaluateDiscreteStates", "false"),
    ]);
    empty(w, "ModelExchange", &me)?;
    let mut cs = common.to_vec();
    cs.extend([
        ("canHandleVariableCommunicationStepSize", "true"),
        ("maxOutputDerivativeOrder", "0"),
        ("providesIntermediateUpdate", "false"),
        ("mightReturnEarlyFromDoStep", "false"),
        ("canReturnEarlyAfterIntermediateUpdate", "false"),
        ("hasEventMode", "false"),
        ("providesEvaluateDiscreteStates", "false"),
    ]);
    empty(w, "CoSimulation", &cs)?;
    write_units::<M>(w)?;
    let types = declared_types::<M>();
    write_type_definitions(w, &types, M::units())?;
    write_log_categories(w, "fmi3")?;
    write_default_experiment::<M>(w)?;

    start(w, "ModelVariables", &[])?;
    empty(
        w,
        "Float64",
        &[
            ("name", "time"),
            ("valueReference", &M::TIME_VR.to_string()),
            ("description", "Simulation time [s]"),
            ("causality", "independent"),
            ("variability", "continuous"),
        ],
    )?;
    for v in vars {
        let vr = v.vr.to_string();
        let causality = if v.structural {
            "structuralParameter"
        } else {
            v.causality_name()
        };
        let mut attrs = vec![
            ("name", v.name),
            ("valueReference", vr.as_str()),
            ("description", v.description),
            ("causality", causality),
            ("variability", v.variability()),
        ];
        if let Some(initial) = v.initial() {
            attrs.push(("initial", initial));
        }
        let declared = v.unit.map(|u| declared_type(&types, u, v.display_unit));
        if let Some(t) = &declared {
            attrs.push(("declaredType", t.as_str()));
        }
        let bounds = M::bounds(v).attributes(v.base_type());
        for (name, value) in &bounds {
            attrs.push((name, value.as_str()));
        }
        let start_text = v.start_text();
        if let Some(s) = &start_text {
            attrs.push(("start", s.as_str()));
        }
        let derivative_of = match v.access {
            Access::RealDerivative { state, .. } => t.by_name(state).map(|s| s.vr.to_string()),
            _ => None,
        };
        if let Some(d) = &derivative_of {
            attrs.push(("derivative", d.as_str()));
        }
        empty(w, element(v), &attrs)?;
    }
    for a in M::arrays() {
        let vr = a.vr.to_string();
        let mut attrs = vec![
            ("name", a.name),
            ("valueReference", vr.as_str()),
            ("description", a.description),
            ("causality", "output"),
            ("variability", "continuous"),
            ("initial", "calculated"),
        ];
        let declared = a.unit.map(|u| declared_type(&types, u, None));
        if let Some(t) = &declared {
            attrs.push(("declaredType", t.as_str()));
        }
        start(w, "Float64", &attrs)?;
        let dim = t
            .by_name(a.dimension)
            .expect("an array's dimension is a variable of the table")
            .vr
            .to_string();
        empty(w, "Dimension", &[("valueReference", &dim)])?;
        end(w, "Float64")?;
    }
    end(w, "ModelVariables")?;

    let knowns = list(
        vars.iter()
            .filter(|v| matches!(v.causality(), Causality::Parameter | Causality::Input))
            .map(|v| v.vr),
    );
    start(w, "ModelStructure", &[])?;
    for v in vars {
        if let Access::RealOutput { depends, .. } = v.access {
            empty(
                w,
                "Output",
                &[
                    ("valueReference", &v.vr.to_string()),
                    ("dependencies", &vrs_of(&t, depends)),
                ],
            )?;
        }
    }
    for a in M::arrays() {
        empty(
            w,
            "Output",
            &[
                ("valueReference", &a.vr.to_string()),
                ("dependencies", &vrs_of(&t, a.depends)),
            ],
        )?;
    }
    for v in vars {
        if let Access::RealDerivative { depends, .. } = v.access {
            empty(
                w,
                "ContinuousStateDerivative",
                &[
                    ("valueReference", &v.vr.to_string()),
                    ("dependencies", &vrs_of(&t, depends)),
                ],
            )?;
        }
    }
    // InitialUnknowns: every calculated output and derivative, in table order; each
    // depends on parameters and inputs only.
    for v in vars {
        let initial = match v.access {
            Access::RealOutput { initial, .. } => initial,
            Access::RealDerivative { .. } => InitialDeps::AllKnowns,
            _ => continue,
        };
        let deps = match initial {
            InitialDeps::AllKnowns => knowns.clone(),
            InitialDeps::Only(names) => vrs_of(&t, names),
        };
        empty(
            w,
            "InitialUnknown",
            &[
                ("valueReference", &v.vr.to_string()),
                ("dependencies", &deps),
            ],
        )?;
    }
    for a in M::arrays() {
        empty(
            w,
            "InitialUnknown",
            &[
                ("valueReference", &a.vr.to_string()),
                ("dependencies", &knowns),
            ],
        )?;
    }
    end(w, "ModelStructure")?;
    end(w, "fmiModelDescription")
}
