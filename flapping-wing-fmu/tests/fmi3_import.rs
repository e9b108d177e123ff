//! The FMI 3.0 FMU through the `fmi` crate's FMI 3.0 importer (rust-fmi 0.8, feature fmi3).
//!
//! rust-fmi 0.8 cannot read this FMU's modelDescription.xml: its FMI 3.0 schema has no `unit`
//! and `displayUnit` on Float64 (the standard has them; the Reference FMUs put their units in
//! TypeDefinitions instead) and no `A` on BaseUnit, and it refuses unknown attributes. The
//! test asserts that refusal, so that it fails (and this file is revisited) when rust-fmi
//! reads the standard's attributes; then it imports a copy of the
//! FMU without the units and drives the binary through rust-fmi's FMI 3.0 instance API:
//! Configuration Mode with `strips`, prescribed speed, 100 doSteps, the arrays. Skipped without
//! target/fmu/fmi3/FlappingWing.fmu unless FMU_REQUIRED=1 (as scripts/test.sh sets).

use std::io::{Read, Write};

use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet};

/// The XML without its ` unit="…"` and ` displayUnit="…"` attributes and its
/// UnitDefinitions: what rust-fmi 0.8's schema can read.
fn without_units(x: &str) -> String {
    let mut out = String::with_capacity(x.len());
    let mut rest = x;
    while let Some((i, n)) = [" unit=\"", " displayUnit=\""]
        .iter()
        .filter_map(|p| rest.find(p).map(|i| (i, p.len())))
        .min()
    {
        out.push_str(&rest[..i]);
        let value = &rest[i + n..];
        rest = &value[value.find('"').map_or(value.len(), |e| e + 1)..];
    }
    out.push_str(rest);
    match (
        out.find("<UnitDefinitions>"),
        out.find("</UnitDefinitions>"),
    ) {
        (Some(a), Some(b)) => format!("{}{}", &out[..a], &out[b + "</UnitDefinitions>".len()..]),
        _ => out,
    }
}

#[test]
fn the_fmi3_fmu_runs_through_rust_fmis_fmi3_import() {
    let path = std::path::Path::new(env!("CARGO_MANIFEST_DIR"))
        .join("../target/fmu/fmi3/FlappingWing.fmu");
    if !path.is_file() {
        assert!(
            std::env::var("FMU_REQUIRED").as_deref() != Ok("1"),
            "{} is missing; run `cargo run --release -p packaging`",
            path.display()
        );
        return;
    }
    let why = match fmi::import::from_path::<Fmi3Import>(&path) {
        Ok(_) => panic!("rust-fmi now reads the units: import the FMU itself here"),
        Err(e) => e.to_string(),
    };
    assert!(why.contains("unit") || why.contains("\"A\""), "{why}");

    // A copy without the units.
    let copy = std::env::temp_dir().join(format!("fmi3-import-{}.fmu", std::process::id()));
    {
        let mut zin = zip::ZipArchive::new(std::fs::File::open(&path).unwrap()).unwrap();
        let mut zout = zip::ZipWriter::new(std::fs::File::create(&copy).unwrap());
        let opts = zip::write::SimpleFileOptions::default();
        for i in 0..zin.len() {
            let mut f = zin.by_index(i).unwrap();
            let name = f.name().unwrap().to_string();
            let mut bytes = Vec::new();
            f.read_to_end(&mut bytes).unwrap();
            if name == "modelDescription.xml" {
                bytes = without_units(std::str::from_utf8(&bytes).unwrap()).into_bytes();
            }
            zout.start_file(name.as_str(), opts).unwrap();
            zout.write_all(&bytes).unwrap();
        }
        zout.finish().unwrap();
    }
    let import = fmi::import::from_path::<Fmi3Import>(&copy)
        .unwrap_or_else(|e| panic!("rust-fmi refuses the copy without units: {e}"));
    let mut inst = import
        .instantiate_cs("rust-fmi", false, true, false, false, &[])
        .expect("instantiates");
    let (strips, prescribed) = (100, 200);
    inst.enter_configuration_mode().unwrap();
    inst.set_uint64(&[strips], &[7]).unwrap();
    inst.exit_configuration_mode().unwrap();
    inst.set_boolean(&[prescribed], &[true]).unwrap();
    inst.enter_initialization_mode(None, 0.0, None).unwrap();
    inst.exit_initialization_mode().unwrap();
    let h = 1e-3;
    let (mut event, mut stop, mut early, mut last) = (false, false, false, 0.0);
    for k in 0..100 {
        inst.do_step(
            k as f64 * h,
            h,
            true,
            &mut event,
            &mut stop,
            &mut early,
            &mut last,
        )
        .unwrap();
    }
    let vr = |n: &str| {
        flapping_wing_fmu::variables::by_name(n)
            .map(|v| v.vr)
            .unwrap_or_else(|| panic!("{n}"))
    };
    let mut v = [0.0; 3];
    inst.get_float64(
        &[vr("crankAngle"), vr("crankSpeed"), vr("liftRight")],
        &mut v,
    )
    .unwrap();
    let w = std::f64::consts::TAU * 3.5;
    assert!((v[0] - w * 0.1).abs() < 1e-12, "{v:?}");
    assert_eq!(v[1], w);
    assert!((last - 0.1).abs() < 1e-12, "lastSuccessfulTime {last}");
    let mut strip = [0.0; 7];
    inst.get_float64(&[301], &mut strip).unwrap();
    let (sum, scale) = (
        strip.iter().sum::<f64>(),
        strip.iter().map(|x| x.abs()).sum::<f64>(),
    );
    assert!((sum - v[2]).abs() <= 1e-12 * scale, "{sum} vs {}", v[2]);
    let _ = std::fs::remove_file(&copy);
}
