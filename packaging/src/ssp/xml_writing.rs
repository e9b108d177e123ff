//! What the SSD and the SSV write alike: the XML declaration, the SSP namespaces, reals in
//! their shortest round-trip form (also as `xs:decimal`), and the unit definitions copied from the FMUs.

use std::collections::BTreeMap;

use quick_xml::events::{BytesDecl, Event};
use quick_xml::Writer;

use super::interface::FmuInterface;

/// A real in its shortest round-trip form (reads back to the same bits).
pub fn real(x: f64) -> Result<String, String> {
    if x.is_finite() {
        Ok(format!("{x:?}"))
    } else {
        Err(format!("{x} cannot be written to an SSP file"))
    }
}

/// A real as an `xs:decimal` (no exponent: 1e-8 is `0.00000001`), in the shortest digits
/// that read back to the same bits.
pub fn decimal(x: f64) -> Result<String, String> {
    if x.is_finite() {
        Ok(format!("{x}"))
    } else {
        Err(format!("{x} cannot be written to an SSP file"))
    }
}

pub(super) type W = Writer<Vec<u8>>;
pub(super) type XmlResult = std::io::Result<()>;

/// Writes the XML declaration (version 1.0, UTF-8).
pub(super) fn decl(w: &mut W) -> XmlResult {
    w.write_event(Event::Decl(BytesDecl::new("1.0", Some("UTF-8"), None)))
}

pub(super) const NS_SSD: &str = "http://ssp-standard.org/SSP1/SystemStructureDescription";
pub(super) const NS_SSC: &str = "http://ssp-standard.org/SSP1/SystemStructureCommon";
pub(super) const NS_SSV: &str = "http://ssp-standard.org/SSP1/SystemStructureParameterValues";
/// libcosim reads the fixed step from this annotation of the default experiment.
pub(super) const NS_OSP: &str = "http://opensimulationplatform.com/SSP/OSPAnnotations";
/// OMSimulator's annotations (`oms:`; OMSimulator matches the prefix, not the namespace).
pub(super) const NS_OMS: &str =
    "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd";

/// Writes the `<tag>` list of `ssc:Unit` elements (nothing if `units` is empty).
pub(super) fn write_units(
    w: &mut W,
    tag: &str,
    units: &BTreeMap<String, Vec<(String, String)>>,
) -> XmlResult {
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
pub(super) fn used_units<'a>(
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
