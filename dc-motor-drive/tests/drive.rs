//! Checks of the drive model against closed forms, the datasheet and the power identity.

use dc_motor_drive::{
    crank_torque_speed_curve, operating_point, soc_rate, try_operating_point, DriveError,
    DriveParams, OcvPoint, RPM,
};
use proptest::prelude::*;

/// Relative tolerance of the power identity: every term is a handful of flops on O(1)
/// numbers, so rounding is ~1e-15 of the largest term; 1e-12 leaves margin but would catch
/// any missing term (the smallest, friction, is ~1e-4 of the scale).
const IDENTITY_TOL: f64 = 1e-12;

fn p() -> DriveParams {
    DriveParams::default()
}

#[test]
fn defaults_validate() {
    p().validate().unwrap();
}

#[test]
fn power_identity_over_grid_including_regeneration_and_back_driving() {
    let p = p();
    let mut regen = 0;
    let mut back_driven = 0;
    let mut count = 0;
    for &soc in &[-0.5, 0.0, 0.1, 0.3, 0.5, 0.8, 1.0, 1.5] {
        for &thr in &[-1.0, 0.0, 0.05, 0.3, 0.5, 0.85, 1.0, 2.0] {
            for i in -40..=60 {
                let w = f64::from(i); // -40 .. 60 rad/s: reverse, stall, driving, overspeed
                let op = operating_point(&p, soc, thr, w);
                let res = op.power_residual();
                assert!(
                    res.abs() <= IDENTITY_TOL * op.power_scale().max(1e-300),
                    "residual {res} at soc {soc} thr {thr} w {w}: {op:?}"
                );
                assert!(op.battery_loss >= 0.0 && op.copper_loss >= 0.0);
                assert!(op.friction_loss >= 0.0 && op.gear_loss >= 0.0);
                if op.battery_current < 0.0 {
                    regen += 1;
                    assert!(op.chemical_power < 0.0);
                    assert!(soc_rate(&p, &op) > 0.0);
                }
                if op.motor_shaft_torque * op.motor_speed < 0.0 {
                    back_driven += 1;
                    // Back-driven: the crank delivers power, |M| = N |tau| / eta.
                    let expect = p.gearbox.ratio * op.motor_shaft_torque / p.gearbox.efficiency;
                    assert!((op.crank_torque - expect).abs() <= 1e-15 * expect.abs());
                }
                count += 1;
            }
        }
    }
    assert_eq!(count, 8 * 8 * 101);
    assert!(regen > 100, "grid must cover regeneration ({regen})");
    assert!(
        back_driven > 100,
        "grid must cover back-driving ({back_driven})"
    );
}

#[test]
fn electrical_relations_hold() {
    let p = p();
    let op = operating_point(&p, 0.6, 0.7, 20.0);
    let m = &p.motor;
    // V_m = R_m i_m + k w_m and V_b = V_oc - R_b i_b, i_b = d i_m.
    let v_m = m.terminal_resistance * op.motor_current + m.torque_constant * op.motor_speed;
    assert!((op.motor_voltage - v_m).abs() < 1e-14);
    assert!((op.battery_current - 0.7 * op.motor_current).abs() < 1e-15);
    assert!((op.motor_voltage - 0.7 * op.battery_voltage).abs() < 1e-15);
    assert_eq!(op.motor_speed, 45.0 * 20.0);
}

#[test]
fn motor_closed_forms_match_datasheet_within_rounding() {
    let p = p();
    // FAULHABER 1524 T 003 SR at U_N = 3 V: n0 = 10 600 min^-1, M_H = 6.95 mNm,
    // M_R = 0.08 mNm, k_n = 3577 min^-1/V.
    let n0 = p.motor_no_load_speed(3.0) / RPM;
    assert!((n0 - 10_600.0).abs() < 50.0, "no-load speed {n0} min^-1");
    let kn = 1.0 / p.motor.torque_constant / RPM;
    assert!((kn - 3577.0).abs() < 1.0, "speed constant {kn}");
    let mr = p.motor.torque_constant * p.motor.no_load_current;
    assert!((mr - 0.08e-3).abs() < 0.005e-3, "friction torque {mr}");
    // Stall torque k (U/R - I0) = 7.20 mNm with R = 1.1 Ohm; the datasheet's 6.95 mNm lies
    // inside the range R in [1.05, 1.15] Ohm that "1,1" rounds.
    let stall = |r: f64| p.motor.torque_constant * (3.0 / r - p.motor.no_load_current);
    assert!((p.motor_stall_torque(3.0) - 7.2009e-3).abs() < 1e-6);
    assert!(stall(1.15) <= 6.95e-3 && 6.95e-3 <= stall(1.05));
}

#[test]
fn drive_stall_torque_and_no_load_speed_match_closed_forms() {
    let p = p();
    let (n, eta, k) = (
        p.gearbox.ratio,
        p.gearbox.efficiency,
        p.motor.torque_constant,
    );
    let rt = p.motor.terminal_resistance + p.battery.internal_resistance;
    // Just above empty: at 0 the battery protection opens the bridge (tested below).
    for &soc in &[1e-9, 0.42, 1.0] {
        let v = p.open_circuit_voltage(soc);
        let stall = n * eta * k * v / rt;
        assert!((p.stall_torque(soc) - stall).abs() <= 1e-15 * stall);
        // tanh(w/w_s) = 1 to double precision at w/w_s ~ 100, so the closed form is exact.
        let w0 = (v - rt * p.motor.no_load_current) / (k * n);
        let w = p.no_load_crank_speed(soc);
        assert!((w - w0).abs() <= 1e-9 * w0, "soc {soc}: {w} vs {w0}");
        assert!(crank_torque_speed_curve(&p, soc, 1.0, w).abs() < 1e-12);
    }
    // Fresh battery: 0.70 * 45 * 2.67e-3 * 4.2 / 1.18 = 0.2994 N m at the crank.
    assert!((p.stall_torque(1.0) - 0.29935).abs() < 1e-4);
}

#[test]
fn gear_ratio_gives_margin_above_3_5_hz_at_mean_load() {
    let p = p();
    let mean_load = 0.0627;
    let target = 2.0 * std::f64::consts::PI * 3.5;
    let w = p.steady_crank_speed(1.0, 1.0, mean_load);
    // Hand calculation in the README: 27.3 rad/s.
    assert!((w - 27.34).abs() < 0.05, "full-throttle speed {w}");
    assert!(w > target && w < 30.0);
    let op = operating_point(&p, 1.0, 1.0, w);
    assert!((op.crank_torque - mean_load).abs() < 1e-9);
    // Motor below its maximum speed 13 000 min^-1.
    assert!(op.motor_speed / RPM < 13_000.0);
    // A throttle below 1 reaches 22 rad/s: 0.8 is not enough, 0.9 is more than enough.
    let w_part = p.steady_crank_speed(1.0, 0.8, mean_load);
    assert!(w_part < target, "throttle 0.8 gives {w_part}");
    assert!(p.steady_crank_speed(1.0, 0.9, mean_load) > target);
    // At full throttle 3.5 Hz holds down to SOC 0.1 (3.55 V); the empty cell (3.5 V) gives
    // 21.5 rad/s: the needed 22 x 45 x 2.67e-3 + 1.18 x 0.7755 = 3.558 V is above it.
    assert!(p.steady_crank_speed(0.1, 1.0, mean_load) > target);
    let w_empty = p.steady_crank_speed(1e-9, 1.0, mean_load);
    assert!((w_empty - 21.50).abs() < 0.05, "empty battery: {w_empty}");
    // At state of charge 0 the battery protection opens the bridge: no torque, no speed.
    assert_eq!(p.steady_crank_speed(0.0, 1.0, mean_load), 0.0);
}

#[test]
fn ocv_interpolation_hits_table_points_is_monotone_and_clamps() {
    let p = p();
    for pt in &p.battery.ocv_table {
        assert_eq!(p.open_circuit_voltage(pt.soc), pt.voltage);
    }
    // Midpoint of the (0.30, 3.8) - (0.55, 3.9) segment.
    assert!((p.open_circuit_voltage(0.425) - 3.85).abs() < 1e-12);
    let mut prev = f64::NEG_INFINITY;
    for i in 0..=1000 {
        let v = p.open_circuit_voltage(f64::from(i) / 1000.0);
        assert!(v > prev, "not strictly increasing at {i}");
        prev = v;
    }
    assert_eq!(p.open_circuit_voltage(-3.0), 3.5);
    assert_eq!(p.open_circuit_voltage(7.0), 4.2);
    assert_eq!(p.open_circuit_voltage(f64::NAN), 3.5);
    assert_eq!(p.open_circuit_voltage(f64::INFINITY), 4.2);
    let mut two = p.clone();
    two.battery.cells = 2;
    assert_eq!(two.open_circuit_voltage(1.0), 8.4);
}

#[test]
fn soc_rate_sign_and_magnitude() {
    let mut p = p();
    p.battery.capacity_ah = 1.0;
    let mut op = operating_point(&p, 0.5, 0.5, 10.0);
    op.battery_current = 1.0;
    assert_eq!(soc_rate(&p, &op), -1.0 / 3600.0);
    // 1 A for one hour empties 1 A h.
    assert!((1.0 + 3600.0 * soc_rate(&p, &op)).abs() < 1e-15);
    op.battery_current = -0.5;
    assert_eq!(soc_rate(&p, &op), 0.5 / 3600.0);
    // Default pack: 240 mAh = 864 C.
    let d = DriveParams::default();
    assert_eq!(d.capacity_coulomb(), 864.0);
    let op = operating_point(&d, 1.0, 1.0, 20.0);
    assert!((soc_rate(&d, &op) + op.battery_current / 864.0).abs() < 1e-18);
}

#[test]
fn reflected_inertia_is_n_squared_j() {
    let p = p();
    assert!((p.reflected_inertia() - 2025.0 * 0.53e-7).abs() < 1e-18);
}

#[test]
fn throttle_and_inputs_are_made_safe() {
    let p = p();
    assert_eq!(
        operating_point(&p, 0.5, 1.7, 10.0),
        operating_point(&p, 0.5, 1.0, 10.0)
    );
    assert_eq!(
        operating_point(&p, 0.5, -0.2, 10.0),
        operating_point(&p, 0.5, 0.0, 10.0)
    );
    assert_eq!(
        operating_point(&p, 0.5, f64::NAN, 10.0),
        operating_point(&p, 0.5, 0.0, 10.0)
    );
    for bad in [f64::NAN, f64::INFINITY, f64::NEG_INFINITY] {
        let op = operating_point(&p, bad, bad, bad);
        let json = serde_json::to_value(op).unwrap();
        for (k, v) in json.as_object().unwrap() {
            // Every field is a finite number but the cut-off flag.
            match v.as_bool() {
                Some(_) => {}
                None => assert!(v.as_f64().unwrap().is_finite(), "{k} not finite for {bad}"),
            }
        }
        assert_eq!(op.crank_speed, 0.0);
        assert!(matches!(
            try_operating_point(&p, 0.5, 0.5, bad),
            Err(DriveError::NonFiniteInput {
                input: "crank_speed",
                ..
            })
        ));
        assert!(matches!(
            try_operating_point(&p, bad, 0.5, 1.0),
            Err(DriveError::NonFiniteInput { input: "soc", .. })
        ));
    }
    // Duty 0 shorts the motor: braking torque, no battery current.
    let op = operating_point(&p, 0.5, 0.0, 20.0);
    assert_eq!(op.battery_current, 0.0);
    assert!(op.crank_torque < 0.0);
}

fn field_of(p: &DriveParams) -> String {
    match p.validate() {
        Err(DriveError::InvalidParameter { field, .. }) => field,
        other => panic!("expected an invalid parameter, got {other:?}"),
    }
}

#[test]
fn validation_errors_name_their_fields() {
    type Mutation = Box<dyn Fn(&mut DriveParams)>;
    let cases: Vec<(&str, Mutation)> = vec![
        ("battery.cells", Box::new(|p| p.battery.cells = 0)),
        (
            "battery.capacity_ah",
            Box::new(|p| p.battery.capacity_ah = 0.0),
        ),
        (
            "battery.capacity_ah",
            Box::new(|p| p.battery.capacity_ah = f64::NAN),
        ),
        (
            "battery.internal_resistance",
            Box::new(|p| p.battery.internal_resistance = -0.1),
        ),
        (
            "battery.initial_soc",
            Box::new(|p| p.battery.initial_soc = 1.01),
        ),
        (
            "battery.initial_soc",
            Box::new(|p| p.battery.initial_soc = f64::NAN),
        ),
        (
            "battery.ocv_table",
            Box::new(|p| p.battery.ocv_table.truncate(1)),
        ),
        (
            "battery.ocv_table[2].soc",
            Box::new(|p| p.battery.ocv_table[2].soc = 0.2),
        ),
        (
            "battery.ocv_table[3].voltage",
            Box::new(|p| p.battery.ocv_table[3].voltage = 0.0),
        ),
        (
            "battery.ocv_table[1].soc",
            Box::new(|p| p.battery.ocv_table[1].soc = f64::INFINITY),
        ),
        (
            "battery.ocv_table[0].soc",
            Box::new(|p| p.battery.ocv_table[0].soc = 0.1),
        ),
        (
            "battery.ocv_table[5].soc",
            Box::new(|p| p.battery.ocv_table[5].soc = 0.95),
        ),
        (
            "motor.torque_constant",
            Box::new(|p| p.motor.torque_constant = 0.0),
        ),
        (
            "motor.terminal_resistance",
            Box::new(|p| p.motor.terminal_resistance = -1.0),
        ),
        (
            "motor.no_load_current",
            Box::new(|p| p.motor.no_load_current = -1e-3),
        ),
        (
            "motor.rotor_inertia",
            Box::new(|p| p.motor.rotor_inertia = f64::INFINITY),
        ),
        (
            "motor.nominal_voltage",
            Box::new(|p| p.motor.nominal_voltage = 0.0),
        ),
        (
            "motor.friction_smoothing_speed",
            Box::new(|p| p.motor.friction_smoothing_speed = 0.0),
        ),
        ("gearbox.ratio", Box::new(|p| p.gearbox.ratio = 0.0)),
        (
            "gearbox.efficiency",
            Box::new(|p| p.gearbox.efficiency = 0.0),
        ),
        (
            "gearbox.efficiency",
            Box::new(|p| p.gearbox.efficiency = 1.2),
        ),
    ];
    for (field, set) in cases {
        let mut q = p();
        set(&mut q);
        assert_eq!(field_of(&q), field);
        let msg = q.validate().unwrap_err().to_string();
        assert!(msg.contains(field) && msg.contains("must be"), "{msg}");
    }
    // Boundary values that are allowed.
    let mut q = p();
    q.gearbox.efficiency = 1.0;
    q.motor.no_load_current = 0.0;
    q.battery.initial_soc = 0.0;
    q.battery.ocv_table[0] = OcvPoint {
        soc: -0.1,
        voltage: 3.4,
    };
    q.validate().unwrap();
}

#[test]
fn serde_json_round_trip() {
    let p = p();
    let json = serde_json::to_string_pretty(&p).unwrap();
    let back: DriveParams = serde_json::from_str(&json).unwrap();
    assert_eq!(back, p);
    assert!(json.contains("\"capacity_ah\": 0.24"));
    // Unknown fields are refused rather than silently ignored.
    let bad = json.replace("\"ratio\"", "\"gear_ratio\"");
    assert!(serde_json::from_str::<DriveParams>(&bad).is_err());
    let op = operating_point(&p, 0.7, 0.9, 21.0);
    // serde_json's default float parser may be off by one ulp; compare field by field.
    let back: dc_motor_drive::Operating =
        serde_json::from_str(&serde_json::to_string(&op).unwrap()).unwrap();
    let (a, b) = (
        serde_json::to_value(op).unwrap(),
        serde_json::to_value(back).unwrap(),
    );
    for (k, x) in a.as_object().unwrap() {
        if x.is_boolean() {
            assert_eq!(x, &b[k], "{k}");
            continue;
        }
        let (x, y) = (x.as_f64().unwrap(), b[k].as_f64().unwrap());
        assert!(
            (x - y).abs() <= 4.0 * f64::EPSILON * x.abs(),
            "{k}: {x} vs {y}"
        );
    }
}

proptest! {
    #[test]
    fn identity_and_nonnegative_losses_everywhere(
        soc in -1.0f64..2.0,
        thr in -0.5f64..1.5,
        w in -200.0f64..200.0,
        eta in 0.05f64..=1.0,
        ratio in 1.0f64..200.0,
    ) {
        let mut p = DriveParams::default();
        p.gearbox.efficiency = eta;
        p.gearbox.ratio = ratio;
        let op = operating_point(&p, soc, thr, w);
        prop_assert!(op.power_residual().abs() <= IDENTITY_TOL * op.power_scale().max(1e-300));
        prop_assert!(op.gear_loss >= 0.0 && op.friction_loss >= 0.0);
        prop_assert!(op.battery_loss >= 0.0 && op.copper_loss >= 0.0);
    }
}

/// Prints the design numbers quoted in the README (run with --nocapture).
#[test]
fn design_numbers() {
    let p = p();
    let load = 0.0627;
    let target = 2.0 * std::f64::consts::PI * 3.5;
    let w = p.steady_crank_speed(1.0, 1.0, load);
    let op = operating_point(&p, 1.0, 1.0, w);
    println!("full throttle, SOC 1: w = {w:.4} rad/s, {op:#?}");
    // Throttle for 22 rad/s at the mean load, fresh battery (bisection).
    let (mut lo, mut hi) = (0.0, 1.0);
    for _ in 0..60 {
        let mid = 0.5 * (lo + hi);
        if p.steady_crank_speed(1.0, mid, load) < target {
            lo = mid
        } else {
            hi = mid
        }
    }
    let op = operating_point(&p, 1.0, hi, target);
    println!("throttle {hi:.4} for 22 rad/s: {op:#?}");
    assert!(hi > 0.8 && hi < 0.9);
    assert!((op.crank_torque - load).abs() < 1e-6);
    println!(
        "stall torque {:.5} N m, no-load {:.3} rad/s, J_refl {:.4e}",
        p.stall_torque(1.0),
        p.no_load_crank_speed(1.0),
        p.reflected_inertia()
    );
}

/// The battery ends: at state of charge 0, or when the loaded voltage would fall below the
/// cut-off, or full while regenerating, the bridge opens: no current, no motor torque, the
/// crank feels only the back-driven friction, and the power identity still closes.
#[test]
fn battery_protection_opens_the_bridge_and_keeps_the_power_balance() {
    let p = p();
    assert_eq!(p.battery.cutoff_voltage, 3.0);
    let mut low = p.clone();
    low.battery.cutoff_voltage = 4.1; // above the OCV at half charge (3.9 V)
    for (params, soc, thr, w) in [
        (&p, 0.0, 1.0, 10.0),
        (&p, -0.2, 0.85, 22.0),
        (&low, 0.5, 1.0, 5.0),
        (&p, 1.0, 0.1, 60.0), // back-EMF above the duty voltage: would regenerate
    ] {
        let op = operating_point(params, soc, thr, w);
        assert!(op.cut_off, "{soc} {thr} {w}: {op:?}");
        assert_eq!(
            (
                op.motor_current,
                op.battery_current,
                op.electromagnetic_torque
            ),
            (0.0, 0.0, 0.0)
        );
        assert_eq!(op.chemical_power, 0.0);
        assert!(op.crank_torque <= 0.0, "friction only: {}", op.crank_torque);
        assert!(op.power_residual().abs() <= 1e-12 * op.power_scale().max(1e-30));
        assert_eq!(soc_rate(params, &op), 0.0);
    }
    // Just above empty, at the default cut-off, the drive still drives.
    let op = operating_point(&p, 1e-6, 1.0, 10.0);
    assert!(!op.cut_off && op.crank_torque > 0.0, "{op:?}");
    // A full battery still drives; it only refuses charge.
    assert!(!operating_point(&p, 1.0, 1.0, 10.0).cut_off);
}

#[test]
fn out_of_range_parameters_are_refused() {
    let mut big = p();
    big.gearbox.ratio = 1e300;
    let e = big.validate().unwrap_err().to_string();
    assert!(e.contains("gearbox.ratio"), "{e}");
    let mut cut = p();
    cut.battery.cutoff_voltage = f64::NAN;
    assert!(cut
        .validate()
        .unwrap_err()
        .to_string()
        .contains("battery.cutoff_voltage"));
    let mut r = p();
    r.motor.rotor_inertia = 1e300;
    assert!(r
        .validate()
        .unwrap_err()
        .to_string()
        .contains("motor.rotor_inertia"));
}
