//! What the SSD copies of an FMU's modelDescription.xml: each variable's causality, type and
//! unit, and each unit's BaseUnit, read from the XML text or from the FMU (a zip).

use std::collections::BTreeMap;
use std::io::Read;
use std::path::Path;

use quick_xml::events::Event;
use quick_xml::Reader;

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

/// The attributes of an element, by name, values normalized.
pub(super) fn attrs(e: &quick_xml::events::BytesStart) -> Result<BTreeMap<String, String>, String> {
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
