//! Parameter files and validation: every rejected set names its field and condition.

use flapping_wing::model::params::{Format, WingMount};
use flapping_wing::model::{ParamError, Params, Vehicle};

fn rejects(edit: impl FnOnce(&mut Params), field: &str, needle: &str) {
    let mut p = Params::default();
    edit(&mut p);
    match p.validate() {
        Err(ParamError::Invalid {
            field: f,
            condition,
        }) => {
            assert_eq!(f, field, "condition: {condition}");
            assert!(
                condition.contains(needle),
                "{field}: `{condition}` lacks `{needle}`"
            );
            assert!(Vehicle::new(p).is_err());
        }
        other => panic!("expected Invalid for {field}, got {other:?}"),
    }
}

#[test]
fn defaults_are_valid() {
    Params::default().validate().unwrap();
}

/// A change to the defaults, the field the error must name and a part of its condition.
type Case = (fn(&mut Params), &'static str, &'static str);

#[test]
/// The ranges are checked first (src/model/ranges.rs): a non-positive length is refused for
/// its published interval.
fn non_positive_lengths_masses_and_chord_are_rejected() {
    #[rustfmt::skip] // one case a row
    let cases: [Case; 13] = [
        (|p| p.geometry.crank_length = 0.0,     "geometry.crank_length",   "must be in (0, 10], got 0"),
        (|p| p.geometry.coupler_length = -0.02, "geometry.coupler_length", "must be in (0, 10]"),
        (|p| p.geometry.rocker_length = 0.0,    "geometry.rocker_length",  "must be in (0, 10]"),
        (|p| p.geometry.wing_length = -1.0,     "geometry.wing_length",    "must be in (0, 10]"),
        (|p| p.masses.crank = 0.0,              "masses.crank",            "must be in (0, 100]"),
        (|p| p.masses.coupler = -1e-3,          "masses.coupler",          "must be in (0, 100]"),
        (|p| p.masses.rocker = 0.0,             "masses.rocker",           "must be in (0, 100]"),
        (|p| p.masses.wing = 0.0,               "masses.wing",             "must be in (0, 100]"),
        (|p| p.aero.chord = 0.0,                "aero.chord",              "must be in (0, 10]"),
        (|p| p.flight.speed = 0.0,              "flight.speed",            "must be in (0, 100]"),
        (|p| p.drive.frequency = 0.0,           "drive.frequency",         "must be in (0, 1000]"),
        (|p| p.spring.stiffness = -1.0,         "spring.stiffness",        "must be in [0, 1000000]"),
        (|p| p.drive.inertia = -1e-4,           "drive.inertia",           "must be in [0, 100]"),
    ];
    for (edit, field, needle) in cases {
        rejects(edit, field, needle);
    }
}

#[test]
fn nan_and_infinity_are_rejected() {
    #[rustfmt::skip] // one case a row
    let cases: [Case; 6] = [
        (|p| p.flight.speed = f64::NAN,                     "flight.speed",              "must be finite"),
        (|p| p.geometry.pivot_x = f64::INFINITY,            "geometry.pivot_x",          "must be finite"),
        (|p| p.aero.twist_rate = f64::NEG_INFINITY,         "aero.twist_rate",           "must be finite"),
        (|p| p.spring.free_length = f64::NAN,               "spring.free_length",        "must be finite"),
        (|p| p.geometry.mount = WingMount::Angle(f64::NAN), "geometry.mount",            "must be finite"),
        (|p| p.aero.friction_coefficient = Some(f64::NAN),  "aero.friction_coefficient", "must be finite"),
    ];
    for (edit, field, needle) in cases {
        rejects(edit, field, needle);
    }
}

#[test]
fn fewer_than_one_strip_is_rejected() {
    rejects(
        |p| p.aero.strips = 0,
        "aero.strips",
        "must be in [1, 1000], got 0",
    );
}

#[test]
fn a_loop_that_cannot_close_is_rejected() {
    // The text's dx, dy = 0.15, 0.1 m: |OC| = 0.18 m is far beyond l2 + l3 = 0.035 m.
    rejects(
        |p| {
            p.geometry.pivot_x = 0.15;
            p.geometry.pivot_y = 0.1;
        },
        "geometry",
        "|OC| + l1",
    );
    // Too close: the loop cannot reach the folded position.
    rejects(
        |p| {
            p.geometry.pivot_x = 0.008;
            p.geometry.pivot_y = 0.0;
        },
        "geometry",
        "||OC| - l1|",
    );
}

#[test]
fn a_linkage_that_is_not_a_crank_rocker_is_rejected() {
    // Ground shorter than the crank: it closes everywhere (a drag link), but is no crank-rocker.
    rejects(
        |p| {
            p.geometry.crank_length = 0.006;
            p.geometry.coupler_length = 0.016;
            p.geometry.rocker_length = 0.015;
            p.geometry.pivot_x = 0.004;
            p.geometry.pivot_y = 0.0;
        },
        "geometry.crank_length",
        "not a Grashof crank-rocker",
    );
}

#[test]
fn inconsistent_aero_constants_are_rejected() {
    rejects(
        |p| {
            p.aero.stall_angle_min = 0.3;
            p.aero.stall_angle_max = 0.2;
        },
        "aero.stall_angle_min",
        "must be < aero.stall_angle_max",
    );
    rejects(
        |p| p.flight.axis_angle = 2.0,
        "flight.axis_angle",
        "|theta_a| < pi/2",
    );
    rejects(
        |p| p.flight.kinematic_viscosity = 1.0,
        "aero.friction_coefficient",
        "too small",
    );
}

#[test]
fn json_and_toml_round_trip() {
    let mut p = Params::default();
    p.spring.stiffness = 375.1;
    p.geometry.mount = WingMount::Angle(0.7);
    p.aero.friction_coefficient = Some(0.01);
    for f in [Format::Json, Format::Toml] {
        let text = p.to_string_as(f);
        assert_eq!(Params::from_str_as(&text, f).unwrap(), p, "{text}");
    }
}

#[test]
fn partial_files_take_defaults_and_unknown_fields_are_errors() {
    let p = Params::from_str_as("[spring]\nstiffness = 100.0\n", Format::Toml).unwrap();
    assert_eq!(p.spring.stiffness, 100.0);
    assert_eq!(p.geometry, Params::default().geometry);
    let e = Params::from_str_as(r#"{"spring": {"stifness": 1.0}}"#, Format::Json).unwrap_err();
    assert!(
        matches!(&e, ParamError::Parse(m) if m.contains("stifness")),
        "{e}"
    );
    // Values read from a file are validated too.
    let e = Params::from_str_as("[aero]\nstrips = 0\n", Format::Toml).unwrap_err();
    assert!(matches!(e, ParamError::Invalid { .. }));
}

#[test]
fn files_load_and_save_by_extension() {
    let dir = std::env::temp_dir().join(format!("fw-params-{}", std::process::id()));
    std::fs::create_dir_all(&dir).unwrap();
    let p = Params::default();
    for name in ["p.json", "p.toml"] {
        let path = dir.join(name);
        p.save(&path).unwrap();
        assert_eq!(Params::load(&path).unwrap(), p);
    }
    let e = Params::load(&dir.join("p.yaml")).unwrap_err();
    assert!(e.to_string().contains("expected .json or .toml"), "{e}");
    let e = Params::load(&dir.join("missing.json")).unwrap_err();
    assert!(matches!(e, ParamError::File { .. }), "{e}");
    std::fs::remove_dir_all(&dir).unwrap();
}
