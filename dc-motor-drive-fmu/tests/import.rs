//! The packaged FMU loaded through the `fmi` crate's FMI 2.0 importer and stepped
//! (fmi_check::harness::with_packaged_fmu: skipped without target/fmu/DcMotorDrive.fmu
//! unless FMU_REQUIRED=1, as scripts/test.sh sets), and the FMI 3.0 FMU refused by its
//! FMI 3.0 importer for the one thing of the standard that rust-fmi 0.8's schema lacks.

use dc_motor_drive_fmu::variables::vr;
use dc_motor_drive_fmu::DriveFmu;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi_check::harness::with_packaged_fmu;

#[test]
fn packaged_fmu_loads_and_steps_through_the_fmi_crate() {
    with_packaged_fmu::<DriveFmu>(|inst| {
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
    });
}

/// rust-fmi 0.8 reads units through TypeDefinitions (FlappingWing's FMI 3.0 FMU imports:
/// flapping-wing-fmu/tests/fmi3_import.rs), but its FMI 3.0 BaseUnit has an attribute `a`
/// where the standard's schema has `A` (ampere), and it refuses unknown attributes: the
/// drive's units A, A.h, V, Ohm and N.m/A all have one. This asserts today's refusal, so that
/// it fails when rust-fmi reads `A`; then import the FMU here and step it as above.
#[test]
fn rust_fmi_refuses_the_fmi3_fmu_for_the_ampere_of_its_base_units() {
    use fmi::fmi3::import::Fmi3Import;
    let Some(path) = fmi_check::harness::packaged_fmu3::<DriveFmu>() else {
        return;
    };
    let x = fmi_export::xml3::model_description::<DriveFmu>();
    assert!(
        x.contains("<BaseUnit s=\"1\" A=\"1\" factor=\"3600\"/>"),
        "A.h"
    );
    let why = match fmi::import::from_path::<Fmi3Import>(&path) {
        Ok(_) => panic!("rust-fmi now reads BaseUnit's `A`: import and step the FMU here"),
        Err(e) => e.to_string(),
    };
    eprintln!("rust-fmi 0.8 refuses DcMotorDrive's FMI 3.0 description: {why}");
    assert!(why.contains("\"A\""), "refused for another reason: {why}");
}
