//! The packaged FMU loaded through the `fmi` crate's FMI 2.0 importer and stepped.
//! Needs `target/fmu/FlappingWing.fmu` (`cargo run --release -p packaging`); without it the
//! test is skipped, unless FMU_REQUIRED=1 (as scripts/test.sh sets) makes it fail.

use flapping_wing_fmu::variables;
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiImport;

fn vr(name: &str) -> u32 {
    variables::by_name(name).unwrap().vr
}

#[test]
fn packaged_fmu_loads_and_steps_through_the_fmi_crate() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/fmu/FlappingWing.fmu");
    if !path.is_file() {
        assert!(
            std::env::var("FMU_REQUIRED").as_deref() != Ok("1"),
            "{} is missing; run `cargo run --release -p packaging`",
            path.display()
        );
        eprintln!("{} not built; skipped", path.display());
        return;
    }
    let import: Fmi2Import =
        fmi::import::from_path(&path).expect("the FMU unpacks and its modelDescription parses");
    assert_eq!(import.model_description().guid, variables::guid());
    let mut inst = import
        .instantiate_cs("importer", false, true)
        .expect("instantiates");
    inst.setup_experiment(None, 0.0, Some(1.0)).unwrap();
    inst.set_boolean(&[vr("prescribedSpeed")], &[1]).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let h = 1e-3;
    for k in 0..100 {
        inst.do_step(k as f64 * h, h, true).unwrap();
    }
    let mut v = [0.0; 3];
    inst.get_real(&[vr("crankAngle"), vr("crankSpeed"), vr("lift")], &mut v)
        .unwrap();
    let w = std::f64::consts::TAU * 3.5;
    assert!((v[0] - w * 0.1).abs() < 1e-12, "{v:?}");
    assert_eq!(v[1], w);
    assert!(v[2].is_finite());
    assert!(
        inst.get_real(&[999], &mut v[..1]).is_err(),
        "a bad value reference is an error"
    );
    // The error put the instance in the error state, where fmi2Terminate is not allowed
    // (FMI 2.0.4, 2.1.3); fmi2Reset leaves it.
    assert!(inst.terminate().is_err());
    inst.reset().unwrap();
}
