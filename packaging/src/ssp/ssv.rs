//! The parameter sets (`resources/<component>.ssv`): each component's start values of the
//! spin-up from rest, with their units.

use quick_xml::Writer;

use super::connectors::Connector;
use super::coupling::{starts, Start};
use super::interface::FmuInterface;
use super::xml_writing::{decl, real, used_units, write_units, NS_SSC, NS_SSV};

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
