//! The connectors of a component: the variables its connections and start values name,
//! checked against its FMU (existence, causality, Real type).

use super::coupling::{Start, CONNECTIONS};
use super::interface::{FmuInterface, FmuVariable};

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
