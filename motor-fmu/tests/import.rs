//! The packaged FMU loaded through the `fmi` crate's FMI 2.0 importer and stepped.
//! Needs `target/fmu/DcMotorDrive.fmu` (`cargo run --release -p packaging`); without it the
//! test is skipped, unless FMU_REQUIRED=1 (as scripts/test.sh sets) makes it fail.

use dc_motor_drive_fmu::variables::{guid, vr};
use fmi::fmi2::import::Fmi2Import;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi::traits::FmiImport;

#[test]
fn packaged_fmu_loads_and_steps_through_the_fmi_crate() {
    let path =
        std::path::Path::new(env!("CARGO_MANIFEST_DIR")).join("../target/fmu/DcMotorDrive.fmu");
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
    assert_eq!(import.model_description().guid, guid());
    let mut inst = import
        .instantiate_cs("importer", false, true)
        .expect("instantiates");
    inst.setup_experiment(None, 0.0, Some(1.0)).unwrap();
    inst.set_real(&[vr("throttle")], &[1.0]).unwrap();
    inst.enter_initialization_mode().unwrap();
    inst.exit_initialization_mode().unwrap();
    let h = 1e-2;
    for k in 0..10 {
        inst.do_step(f64::from(k) * h, h, true).unwrap();
    }
    let mut v = [0.0; 3];
    inst.get_real(
        &[vr("crankTorque"), vr("stateOfCharge"), vr("copperLoss")],
        &mut v,
    )
    .unwrap();
    assert!(
        v[0] > 0.29 && v[0] < 0.2994,
        "stall torque sags from 0.2994 N m: {v:?}"
    );
    assert!(v[1] < 1.0 && v[2] > 0.0, "{v:?}");
    assert!(inst.get_real(&[999], &mut v[..1]).is_err());
    // The error put the instance in the error state, where fmi2Terminate is not allowed
    // (FMI 2.0.4, 2.1.3); fmi2Reset leaves it.
    assert!(inst.terminate().is_err());
    inst.reset().unwrap();
}
