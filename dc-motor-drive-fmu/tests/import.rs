//! The packaged FMU loaded through the `fmi` crate's FMI 2.0 importer and stepped
//! (fmi_slave::harness::with_packaged_fmu: skipped without target/fmu/DcMotorDrive.fmu
//! unless FMU_REQUIRED=1, as scripts/test.sh sets).

use dc_motor_drive_fmu::variables::vr;
use dc_motor_drive_fmu::DriveFmu;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi_slave::harness::with_packaged_fmu;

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
