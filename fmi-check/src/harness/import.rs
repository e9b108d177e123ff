//! The packaged FMU from the outside: the symbols its shared object exports, and the FMU
//! loaded and stepped through the `fmi` crate's FMI 2.0 importer.
//!
//! Both need the build of `cargo run --release -p packaging`; without it they are skipped,
//! unless FMU_REQUIRED=1 (as scripts/test.sh sets) makes them fail.

use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{Common, InstanceCS};
use fmi::traits::FmiImport;

use fmi_export::model::Model;

/// Fails when FMU_REQUIRED=1, else says what was skipped.
fn missing(what: &str) {
    assert!(
        std::env::var("FMU_REQUIRED").as_deref() != Ok("1"),
        "{what} is missing; run `cargo run --release -p packaging`"
    );
    eprintln!("{what} not built; skipped");
}

/// The target directory (CARGO_TARGET_DIR or the workspace's target/).
fn target_dir() -> std::path::PathBuf {
    std::env::var_os("CARGO_TARGET_DIR")
        .map(std::path::PathBuf::from)
        .unwrap_or_else(|| super::workspace_file("target"))
}

/// The shared object `lib<cdylib>.so` (release first, then debug) exports exactly the 44
/// FMI 2.0 functions of [`EXPORTED`](fmi_export::exports::EXPORTED) and the 75 FMI 3.0 functions
/// of [`exports3::EXPORTED`](fmi_export::exports3::EXPORTED), read with `nm -D`.
pub fn exported_symbols_are_the_fmi_functions(cdylib: &str) {
    let target = target_dir();
    let candidates = [
        target.join(format!("release/lib{cdylib}.so")),
        target.join(format!("debug/lib{cdylib}.so")),
    ];
    let Some(so) = candidates.iter().find(|p| p.is_file()) else {
        return missing(&format!("lib{cdylib}.so under {}", target.display()));
    };
    let out = std::process::Command::new("nm")
        .args(["-D", "--defined-only"])
        .arg(so)
        .output()
        .expect("nm runs");
    let mut syms: Vec<String> = String::from_utf8_lossy(&out.stdout)
        .lines()
        .filter_map(|l| l.split_whitespace().nth(2).map(str::to_owned))
        .collect();
    syms.sort();
    assert_eq!(fmi_export::exports::EXPORTED.len(), 44);
    assert_eq!(fmi_export::exports3::EXPORTED.len(), 75);
    let mut expected: Vec<String> = fmi_export::exports::EXPORTED
        .iter()
        .chain(fmi_export::exports3::EXPORTED)
        .map(|s| s.to_string())
        .collect();
    expected.sort();
    assert_eq!(syms, expected, "{}", so.display());
    eprintln!(
        "{}: {} symbols, the fmi2* and fmi3* functions",
        so.display(),
        syms.len()
    );
}

/// The packaged FMI 3.0 FMU, target/fmu/fmi3/<MODEL_IDENTIFIER>.fmu, for a test that
/// imports it; `None` (skipped, or failing when FMU_REQUIRED=1) when it is not built.
pub fn packaged_fmu3<M: Model>() -> Option<std::path::PathBuf> {
    let path = super::workspace_file(&format!("target/fmu/fmi3/{}.fmu", M::MODEL_IDENTIFIER));
    if path.is_file() {
        Some(path)
    } else {
        missing(&path.display().to_string());
        None
    }
}

/// Loads target/fmu/<MODEL_IDENTIFIER>.fmu through the importer (its modelDescription
/// parses and carries this table's GUID), instantiates it for co-simulation, sets up the
/// experiment from 0 to 1 s and hands the instance to `body`; then checks that a bad value
/// reference is an error that puts the instance in the error state, where fmi2Terminate is
/// not allowed (FMI 2.0.4, 2.1.3), and that fmi2Reset leaves it.
pub fn with_packaged_fmu<M: Model>(body: impl FnOnce(&mut InstanceCS)) {
    let path = super::workspace_file(&format!("target/fmu/{}.fmu", M::MODEL_IDENTIFIER));
    if !path.is_file() {
        return missing(&path.display().to_string());
    }
    let import: Fmi2Import =
        fmi::import::from_path(&path).expect("the FMU unpacks and its modelDescription parses");
    assert_eq!(import.model_description().guid, fmi_export::guid::<M>());
    let mut inst = import
        .instantiate_cs("importer", false, true)
        .expect("instantiates");
    inst.setup_experiment(None, 0.0, Some(1.0)).unwrap();
    body(&mut inst);
    let mut v = [0.0];
    assert!(
        inst.get_real(&[999], &mut v).is_err(),
        "a bad value reference is an error"
    );
    assert!(inst.terminate().is_err());
    inst.reset().unwrap();
}
