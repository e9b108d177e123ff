//! DcMotorDrive's own results through the exported C functions, called in-process as a host
//! calls them (fmi_check::harness::Hosted). The checks every FMU passes are in tests/shared_checks.rs.

use std::ffi::c_int;

use dc_motor_drive_fmu::types::*;
use dc_motor_drive_fmu::DriveFmu;
use fmi_check::harness::Hosted;
use fmi_export::exports::*;

type Drive = Hosted<DriveFmu>;

/// Instantiate, initialise with a parameter, step at a constant crank speed, read outputs.
#[test]
fn co_simulation_through_the_c_functions() {
    let s = Drive::co_simulation();
    assert_eq!(s.setup(), Fmi2Status::Ok);
    assert_eq!(s.set_integer("batteryCells", 1), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(
        s.exit_initialization_mode(),
        Fmi2Status::Ok,
        "{}",
        s.messages()
    );
    let (w, h) = (22.0, 1e-3);
    assert_eq!(s.set_real("crankSpeed", w), Fmi2Status::Ok);
    for k in 0..100 {
        assert_eq!(s.step(f64::from(k) * h, h), Fmi2Status::Ok);
    }
    let [torque, speed, soc, work, inertia] = s.get(&[
        "crankTorque",
        "motorSpeed",
        "stateOfCharge",
        "shaftWork",
        "reflectedInertia",
    ])[..] else {
        unreachable!()
    };
    assert!(torque > 0.05 && torque < 0.08, "{torque}");
    assert_eq!(speed, 45.0 * 22.0);
    assert!(soc < 1.0 && soc > 0.9999, "{soc}");
    // The torque falls by 6e-5 relative over the 0.1 s as the open-circuit voltage sags.
    assert!((work - torque * w * 0.1).abs() < 1e-4 * work, "{work}");
    assert!((inertia - 45.0 * 45.0 * 0.53e-7).abs() < 1e-18);
    let mut t = 0.0;
    // SAFETY: live instance.
    let status = unsafe {
        fmi2GetRealStatus::<DriveFmu>(s.c, Fmi2StatusKind::LastSuccessfulTime as c_int, &mut t)
    };
    assert_eq!(status, Fmi2Status::Ok);
    assert!((t - 0.1).abs() < 1e-15);
}

#[test]
fn invalid_parameter_is_refused_at_exit_with_its_fmu_name() {
    let s = Drive::co_simulation();
    assert_eq!(s.set_real("gearEfficiency", 1.5), Fmi2Status::Ok);
    assert_eq!(s.enter_initialization_mode(), Fmi2Status::Ok);
    assert_eq!(s.exit_initialization_mode(), Fmi2Status::Error);
    assert!(
        s.messages().contains("invalid parameter `gearEfficiency` (gearbox.efficiency): must be finite and in (0, 1], got 1.5"),
        "{}",
        s.messages()
    );
}

/// Model exchange: the host sets the states and reads the derivatives.
#[test]
fn model_exchange_derivatives_through_the_c_functions() {
    let s = Drive::model_exchange();
    s.init(&[]);
    // SAFETY: live instance; arrays of the lengths passed.
    unsafe {
        let mut info = std::mem::zeroed::<Fmi2EventInfo>();
        assert_eq!(
            fmi2NewDiscreteStates::<DriveFmu>(s.c, &mut info),
            Fmi2Status::Ok
        );
        assert_eq!(fmi2EnterContinuousTimeMode::<DriveFmu>(s.c), Fmi2Status::Ok);
        let mut x = [0.0; 7];
        assert_eq!(
            fmi2GetContinuousStates::<DriveFmu>(s.c, x.as_mut_ptr(), 7),
            Fmi2Status::Ok
        );
        assert_eq!(x, [1.0, 0.0, 0.0, 0.0, 0.0, 0.0, 0.0]);
        x[0] = 0.5;
        assert_eq!(
            fmi2SetContinuousStates::<DriveFmu>(s.c, x.as_ptr(), 7),
            Fmi2Status::Ok
        );
        assert_eq!(s.set_real("crankSpeed", 22.0), Fmi2Status::Ok);
        let mut dx = [0.0; 7];
        assert_eq!(
            fmi2GetDerivatives::<DriveFmu>(s.c, dx.as_mut_ptr(), 7),
            Fmi2Status::Ok
        );
        let p = dc_motor_drive::DriveParams::default();
        let op = dc_motor_drive::operating_point(&p, 0.5, 0.843, 22.0);
        assert_eq!(dx[0], dc_motor_drive::soc_rate(&p, &op));
        assert_eq!(dx[1], op.chemical_power);
        assert_eq!(dx[6], op.shaft_power);
        let losses: f64 = dx[2..6].iter().sum();
        assert!((dx[1] - losses - dx[6]).abs() < 1e-14 * dx[1]);
    }
}
