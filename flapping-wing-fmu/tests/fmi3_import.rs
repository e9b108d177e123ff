//! The FMI 3.0 FMU through the `fmi` crate's FMI 3.0 importer (rust-fmi 0.8, feature fmi3).
//!
//! rust-fmi 0.8's FMI 3.0 schema has no `unit` and `displayUnit` on Float64 and refuses
//! unknown attributes; the description declares its units as the Reference FMUs do, through
//! TypeDefinitions (`Float64Type` with quantity, unit and display unit, each variable's
//! `declaredType`), which it reads. So the packaged FMU itself is imported, its declared
//! types checked as rust-fmi reads them, and the binary driven through rust-fmi's FMI 3.0
//! instance API: Configuration Mode with `strips`, prescribed speed, 100 doSteps, the arrays.
//! (The drive's description still has a BaseUnit with `A`, which rust-fmi 0.8 refuses:
//! dc-motor-drive-fmu/tests/import.rs asserts that.) Skipped without
//! target/fmu/fmi3/FlappingWing.fmu unless FMU_REQUIRED=1 (as scripts/test.sh sets).

use fmi::fmi3::import::Fmi3Import;
use fmi::fmi3::{CoSimulation, Common, Fmi3Model, GetSet};
use fmi::schema::fmi3::TypeDefinition;
use fmi::traits::FmiImport;

#[test]
fn the_fmi3_fmu_runs_through_rust_fmis_fmi3_import() {
    let Some(path) = fmi_check::harness::packaged_fmu3::<flapping_wing_fmu::VehicleFmu>() else {
        return;
    };
    let import = fmi::import::from_path::<Fmi3Import>(&path)
        .unwrap_or_else(|e| panic!("rust-fmi refuses FlappingWing's FMI 3.0 description: {e}"));
    // The declared types as rust-fmi reads them: the crank speed's unit and display unit.
    let md = import.model_description();
    let speed = md
        .model_variables
        .float64()
        .into_iter()
        .find(|v| v.name == "crankSpeed")
        .expect("crankSpeed");
    assert_eq!(speed.declared_type.as_deref(), Some("AngularVelocity.rpm"));
    let ty = md
        .type_definitions
        .as_ref()
        .expect("TypeDefinitions")
        .type_definitions
        .iter()
        .find_map(|t| match t {
            TypeDefinition::Float64(t)
                if Some(t.name.as_str()) == speed.declared_type.as_deref() =>
            {
                Some(t)
            }
            _ => None,
        })
        .expect("the declared type");
    assert_eq!(
        (
            ty.quantity.as_deref(),
            ty.unit.as_deref(),
            ty.display_unit.as_deref()
        ),
        (Some("AngularVelocity"), Some("rad/s"), Some("rpm"))
    );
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
}
