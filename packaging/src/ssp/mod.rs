//! The coupled vehicle as an SSP 1.0 package (`target/ssp/FlappingVehicle.ssp`): the one
//! place the coupling is written down. The Python masters, libcosim, ecos and the tests all
//! read it back from the package's `SystemStructure.ssd`.
//!
//! The package holds `SystemStructure.ssd` (both components, their connectors with the units
//! of the FMUs' own modelDescription.xml, the two connections, OMSimulator's annotation of
//! the system with its fixed-step master, step and tolerance, the default experiment),
//! `resources/FlappingWing.fmu`, `resources/DcMotorDrive.fmu` and one parameter set (`.ssv`)
//! per component with the spin-up from rest. Every real crosses the file boundary in Rust's
//! shortest round-trip form (`{:?}`), which parses back to the same bits.
//!
//! `coupling` holds the components, connections and start values; `interface` reads what
//! the SSD needs of each FMU's modelDescription.xml; `connectors` checks each component's
//! connectors against it; `ssd` and `ssv` write the two kinds of document (with the shared
//! pieces of `xml_writing`); [`write_package`] zips them with the FMUs.

mod connectors;
mod coupling;
mod interface;
mod ssd;
mod ssv;
mod xml_writing;

use std::path::Path;

pub use connectors::{connectors, Connector};
pub use coupling::{
    drive_inertia, starts, tolerance, Component, Connection, End, Start, COMPONENTS, CONNECTIONS,
    EXPERIMENT, SYSTEM, THROTTLE,
};
pub use interface::{parse_model_description, read_fmu_interface, FmuInterface, FmuVariable};
pub use ssd::system_structure;
pub use ssv::{parameter_set, parameter_set_path, PARAMETER_SET};
pub use xml_writing::{decimal, real};

/// Writes `<dir>/FlappingVehicle.ssp` from the FMUs in `fmu_dir` (`<ID>.fmu`); returns its path.
pub fn write_package(fmu_dir: &Path, dir: &Path) -> Result<std::path::PathBuf, String> {
    write_package_of(fmu_dir, fmu_dir, dir)
}

/// Writes `<dir>/FlappingVehicle.ssp` with the FMI 3.0 FMUs of `fmu_dir/fmi3/` as its
/// resources: the same system, connectors, connections, parameter sets and experiment, read
/// from the FMI 2.0 FMUs of `fmu_dir` (the two standards' FMUs carry the same variables with
/// the same names, units and causalities; a test checks it). ecos runs it.
pub fn write_fmi3_package(fmu_dir: &Path, dir: &Path) -> Result<std::path::PathBuf, String> {
    write_package_of(fmu_dir, &fmu_dir.join("fmi3"), dir)
}

/// The package with the interfaces read from the FMUs of `interfaces` and the FMU files of
/// `resources` (both `<ID>.fmu`).
fn write_package_of(
    interfaces: &Path,
    resources: &Path,
    dir: &Path,
) -> Result<std::path::PathBuf, String> {
    let described = COMPONENTS.map(|c| interfaces.join(format!("{}.fmu", c.model_identifier)));
    let paths = COMPONENTS.map(|c| resources.join(format!("{}.fmu", c.model_identifier)));
    let fmus = [
        read_fmu_interface(&described[0])?,
        read_fmu_interface(&described[1])?,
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
    crate::write_zip(&out, entries)?;
    Ok(out)
}

#[cfg(test)]
mod tests;
