//! The hostile host against DcMotorDrive: the bad inputs of issue 9 and the battery that
//! ends (the random call sequences and the NaN-input blob are shared checks, tests/shared_checks.rs).

use dc_motor_drive_fmu::DriveFmu;
use fmi_check::harness::{get_reals, initializing};
use fmi_export::instance::Instance;

fn instance(reals: &[(&str, f64)]) -> Instance<DriveFmu> {
    initializing::<DriveFmu>(reals).0
}

#[test]
fn out_of_range_parameters_are_refused_naming_the_fmu_variable() {
    for (name, x) in [
        ("gearRatio", 1e300),
        ("rotorInertia", 1e300),
        ("torqueConstant", 1e300),
        ("batteryCapacity", 1e300),
        ("cutoffVoltage", f64::NAN),
        ("cutoffVoltage", 6.0),
    ] {
        let e = instance(&[(name, x)])
            .exit_initialization_mode()
            .unwrap_err();
        assert!(
            e.message.contains(&format!("`{name}`")),
            "{name}: {}",
            e.message
        );
    }
}

fn get(i: &mut Instance<DriveFmu>, names: &[&str]) -> Vec<f64> {
    get_reals(i, names)
}

/// An hour stalled at full throttle empties the battery: stateOfCharge stops at 0 (it
/// reached -8 before), the bridge opens (driveCutOff = 1, no current, no torque), and the
/// chemical energy still equals the losses plus the shaft work.
#[test]
fn an_hour_stalled_empties_the_battery_and_stops_at_zero() {
    let mut i = instance(&[("crankSpeed", 0.0), ("throttle", 1.0)]);
    i.exit_initialization_mode().unwrap();
    let h = 10.0;
    for k in 0..360 {
        i.do_step(k as f64 * h, h).unwrap();
        let soc = get(&mut i, &["stateOfCharge"])[0];
        assert!(
            (0.0..=1.0).contains(&soc),
            "t = {} s: {soc}",
            (k + 1) as f64 * h
        );
    }
    let v = get(
        &mut i,
        &[
            "stateOfCharge",
            "driveCutOff",
            "motorCurrent",
            "batteryCurrent",
            "crankTorque",
        ],
    );
    assert_eq!(v[0], 0.0);
    assert_eq!(v[1..], [1.0, 0.0, 0.0, 0.0]);
    let e = get(
        &mut i,
        &[
            "batteryEnergy",
            "batteryLoss",
            "copperLoss",
            "frictionLoss",
            "gearLoss",
            "shaftWork",
        ],
    );
    let residual = e[0] - e[1..].iter().sum::<f64>();
    assert!(residual.abs() <= 1e-9 * e[0], "{residual} of {}", e[0]);
    // The pack held 240 mAh between 4.2 V and 3.5 V: the chemical energy drawn is the
    // integral of V_oc dq, between 3.5 and 4.2 V x 864 C.
    assert!(e[0] > 3.5 * 864.0 && e[0] < 4.2 * 864.0, "{}", e[0]);
}

/// A blob with an invalid parameter and a recomputed checksum is refused by content, naming
/// the FMU variable (the NaN input is a shared check).
#[test]
fn a_blob_with_an_invalid_parameter_and_a_valid_checksum_is_refused() {
    use fmi_export::serialize::{decode, encode};
    let mut i = instance(&[]);
    i.exit_initialization_mode().unwrap();
    let mut core = i.core().clone();
    core.settings.gearbox.ratio = 1e300;
    let e = decode::<DriveFmu>(&encode(&core)).unwrap_err();
    assert!(e.contains("`gearRatio`"), "{e}");
}
