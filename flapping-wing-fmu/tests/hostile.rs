//! The hostile host against FlappingWing: the bad-input table of issue 9 as tests (each once
//! hung or killed the host). The random call sequences and the NaN-input blob are shared
//! checks (tests/shared_checks.rs).

use flapping_wing_fmu::VehicleFmu;
use fmi_check::harness::{initializing, Captured};
use fmi_export::instance::Instance;
use fmi_export::types::Fmi2Status;

fn instance() -> (Instance<VehicleFmu>, Captured) {
    initializing::<VehicleFmu>(&[])
}

fn vr(name: &str) -> u32 {
    fmi_check::harness::vr::<VehicleFmu>(name)
}

/// Exit initialisation with one parameter set: the message, if refused.
fn exit_with(name: &str, real: Option<f64>, int: Option<i32>) -> Result<(), String> {
    let (mut i, _) = instance();
    if let Some(x) = real {
        i.set_real(&[vr(name)], &[x]).map_err(|f| f.message)?;
    }
    if let Some(n) = int {
        i.set_integer(&[vr(name)], &[n]).map_err(|f| f.message)?;
    }
    i.exit_initialization_mode().map_err(|f| f.message)
}

#[test]
fn out_of_range_parameters_are_refused_naming_the_fmu_variable() {
    for (name, real, int) in [
        ("strips", None, Some(1_000_000_000)),
        ("strips", None, Some(i32::MAX)),
        ("strips", None, Some(1_000_000)),
        ("strips", None, Some(1001)),
        ("suctionEfficiency", Some(1e300), None),
        ("suctionEfficiency", Some(1.01), None),
        ("frictionCoefficient", Some(1e300), None),
        ("crossFlowDrag", Some(1e300), None),
        ("separatedApparentMass", Some(2.0), None),
        ("wingChord", Some(1e300), None),
        ("airDensity", Some(1e6), None),
        ("flightSpeed", Some(1e6), None),
        ("flappingFrequency", Some(1e9), None),
        ("springStiffness", Some(1e300), None),
        ("wingMass", Some(1e300), None),
        ("driveInertia", Some(1e300), None),
        ("crankSpeedStart", Some(1e300), None),
        ("crankAngleStart", Some(1e300), None),
        // Issue 26: the ranges that were missing.
        ("torsionStiffness", Some(-1.0), None),
        ("torsionStiffness", Some(1e300), None),
        ("flappingAxisAngle", Some(std::f64::consts::FRAC_PI_2), None),
        ("flappingAxisAngle", Some(-2.0), None),
        ("torsionNeutralRight", Some(4.0), None),
        ("torsionNeutralLeft", Some(-std::f64::consts::PI), None),
        ("frictionCoefficient", Some(-0.01), None),
    ] {
        let e = exit_with(name, real, int).expect_err(name);
        assert!(e.contains(&format!("`{name}`")), "{name}: {e}");
    }
    // The limits themselves are valid.
    exit_with("strips", None, Some(1000)).unwrap();
    exit_with("suctionEfficiency", Some(1.0), None).unwrap();
    exit_with("frictionCoefficient", Some(1.0), None).unwrap();
    exit_with("torsionStiffness", Some(1e3), None).unwrap();
    exit_with("torsionNeutralLeft", Some(std::f64::consts::PI), None).unwrap();
}

#[test]
fn every_range_field_names_a_variable_that_sets_it() {
    use flapping_wing::model::ranges::RANGES;
    use flapping_wing_fmu::names::variable_of;
    use flapping_wing_fmu::settings::Settings;
    use fmi_export::variables::Access;
    for r in RANGES {
        let name = variable_of(r.field).unwrap_or_else(|| panic!("{} has no variable", r.field));
        let v = flapping_wing_fmu::variables::by_name(name).unwrap();
        let Access::RealParameter { set, .. } = v.access else {
            panic!("{name}")
        };
        let mut s = Settings::default();
        set(&mut s, 0.123_456);
        assert_eq!(
            (r.get)(&s.params),
            0.123_456,
            "{name} does not set {}",
            r.field
        );
    }
}

/// A step of 1e9 s and a torque of 1e12 N m end in fmi2Discard within the work budget, at
/// the last accepted time, and the instance can be reset.
#[test]
fn calls_that_blocked_now_discard_within_the_budget() {
    for (torque, h) in [(None, 1e9), (Some(1e12), 10.0), (Some(-1e12), 1.0)] {
        let (mut i, log) = instance();
        i.exit_initialization_mode().unwrap();
        if let Some(u) = torque {
            i.set_real(&[vr("crankTorque")], &[u]).unwrap();
        }
        let f = i.do_step(0.0, h).expect_err("discarded");
        assert_eq!(f.status, Fmi2Status::Discard, "{}", f.message);
        let t = i
            .real_status(fmi_export::types::Fmi2StatusKind::LastSuccessfulTime)
            .unwrap();
        assert!(t >= 0.0 && t < h, "{t}");
        assert!(
            f.message.contains("work budget exhausted") || f.message.contains("failed"),
            "{}",
            f.message
        );
        drop(log);
        i.reset().unwrap();
    }
}

/// A blob with an out-of-range parameter and a recomputed checksum is refused by content,
/// naming the FMU variable (the NaN input is a shared check).
#[test]
fn a_blob_with_an_invalid_parameter_and_a_valid_checksum_is_refused() {
    use fmi_export::serialize::{decode, encode};
    let (mut i, _) = instance();
    i.exit_initialization_mode().unwrap();
    let mut core = i.core().clone();
    core.settings.params.aero.strips = 1_000_000_000;
    let e = decode::<VehicleFmu>(&encode(&core)).unwrap_err();
    assert!(e.contains("`strips`"), "{e}");
}
