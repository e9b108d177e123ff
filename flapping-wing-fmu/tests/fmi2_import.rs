//! The packaged FMU loaded through the `fmi` crate's FMI 2.0 importer and stepped
//! (fmi_check::harness::with_packaged_fmu: skipped without target/fmu/FlappingWing.fmu
//! unless FMU_REQUIRED=1, as scripts/test.sh sets).

use flapping_wing_fmu::VehicleFmu;
use fmi::fmi2::instance::{CoSimulation, Common};
use fmi_check::harness::{vr, with_packaged_fmu};

#[test]
fn packaged_fmu_loads_and_steps_through_the_fmi_crate() {
    let vr = vr::<VehicleFmu>;
    with_packaged_fmu::<VehicleFmu>(|inst| {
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
    });
}
