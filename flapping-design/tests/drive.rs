//! The `drive` subcommand: the motor-curve steady state against an independent evaluation,
//! and a short monolithic run (5 strips per wing, 0.5 s) with its files and energy balance.

use std::f64::consts::PI;
use std::process::Command;

use dc_motor_drive::{crank_torque_speed_curve, DriveParams};
use flapping_design::cmd::drive::{brent, coupled_params, steady_state, DEFAULT_THROTTLE};
use flapping_design::output::read_csv;
use flapping_wing::model::cycle::constant_speed_cycle;
use flapping_wing::model::{Params, Vehicle};
use serde_json::Value;

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

/// Mean load torque of the constant-speed cycle at `freq`, computed here from the model.
fn mean_load(p: &Params, freq: f64) -> f64 {
    let mut q = p.clone();
    q.drive.frequency = freq;
    constant_speed_cycle(&Vehicle::new(q).unwrap(), 360)
        .summary
        .mean_load
}

#[test]
fn brent_finds_the_dottie_number() {
    let (x, n) = brent(|x: f64| Ok(libm::cos(x) - x), 0.0, 1.0, 1e-15, 100).unwrap();
    assert!((x - 0.739_085_133_215_160_6).abs() < 1e-14, "{x}");
    assert!(n < 15, "{n} evaluations");
    assert!(brent(|x: f64| Ok(x * x + 1.0), -1.0, 1.0, 1e-12, 100).is_err());
}

#[test]
fn default_steady_state_is_3_5_hz_and_balances_the_torques() {
    let m = DriveParams::default();
    let p = coupled_params(&Params::default(), &m);
    let ss = steady_state(&p, &m, 1.0, DEFAULT_THROTTLE, 360).unwrap();
    // The motor README: throttle 0.843 gives 22 rad/s at the 3.5 Hz mean load.
    assert!(
        (ss.frequency - 3.5).abs() < 2e-3,
        "f* = {} Hz",
        ss.frequency
    );
    let w = 2.0 * PI * ss.frequency;
    let load = mean_load(&p, ss.frequency);
    let motor = crank_torque_speed_curve(&m, 1.0, DEFAULT_THROTTLE, w);
    assert!(
        (load - motor).abs() <= 1e-9 * motor,
        "{load} vs {motor} N m"
    );
    // A root, not a flat spot: the balance changes sign 1e-6 Hz either side.
    let g = |fr: f64| {
        mean_load(&p, fr) - crank_torque_speed_curve(&m, 1.0, DEFAULT_THROTTLE, 2.0 * PI * fr)
    };
    assert!(g(ss.frequency - 1e-6) < 0.0 && g(ss.frequency + 1e-6) > 0.0);
    // The constant-speed means at f* are those of the cycle, and the drive's powers balance.
    assert!((ss.cycle.mean_load - load).abs() < 1e-15);
    assert!(ss.drive.power_residual().abs() < 1e-12 * ss.drive.power_scale());
}

#[test]
fn drive_short_run_files_energy_balance_and_steady_state() {
    let dir = tempfile::tempdir().unwrap();
    let params = dir.path().join("p.json");
    std::fs::write(&params, r#"{"aero": {"strips": 5}}"#).unwrap();
    let out = dir.path().join("out");
    let o = Command::new(env!("CARGO_BIN_EXE_flapping-design"))
        .args(["drive", "--t-end", "0.5", "--window", "0.5", "-p"])
        .arg(&params)
        .arg("-o")
        .arg(&out)
        .output()
        .expect("binary runs");
    assert!(o.status.success(), "{}", String::from_utf8_lossy(&o.stderr));
    let s: Value = serde_json::from_slice(&o.stdout).unwrap();
    let saved: Value =
        serde_json::from_str(&std::fs::read_to_string(out.join("drive.json")).unwrap()).unwrap();
    assert_eq!(saved, s);
    let png = std::fs::read(out.join("drive.png")).unwrap();
    assert_eq!(&png[1..4], b"PNG");
    assert!(png.len() > 20_000);

    let t = read_csv(&out.join("drive.csv")).unwrap();
    assert_eq!(t.rows.len(), 501);
    let c = |n: &str| t.column(n).unwrap_or_else(|| panic!("column {n}"));
    let (r0, r1) = (&t.rows[0], &t.rows[500]);
    assert_eq!(r0[c("crank_speed_rad_s")], 0.0, "starts from rest");
    assert!((r1[c("time_s")] - 0.5).abs() < 1e-15);

    // Energy balance: the battery's energy is the aerodynamic work plus the losses plus the
    // change of stored mechanical energy. The drive's power identity is exact and the
    // vehicle's crank power equals the strip power exactly, so the residual is the
    // integrator's: about 3e-13 J of 1.6 J at rtol 1e-10 (measured); bound 1e-9 J.
    let m = &s["monolithic"];
    let e = f(&m["battery_energy_J"]);
    assert!(e > 1.0 && e < 2.5, "battery energy {e} J");
    let parts = f(&m["aero_work_J"])
        + f(&m["battery_loss_J"])
        + f(&m["copper_loss_J"])
        + f(&m["friction_loss_J"])
        + f(&m["gear_loss_J"])
        + f(&m["stored_energy_change_J"]);
    assert!((e - parts - f(&m["energy_residual_J"])).abs() < 1e-12);
    assert!(f(&m["max_abs_energy_residual_J"]) < 1e-9, "{m}");
    assert!(f(&m["max_abs_shaft_residual_J"]) < 1e-9, "{m}");
    // The CSV's running residual is the same quantity at every row.
    for r in &t.rows {
        assert!(r[c("energy_residual_J")].abs() < 1e-9);
        assert!(r[c("battery_energy_J")] >= 0.0);
    }
    // Stored energy at 0.5 s is the kinetic energy of the spun-up crank and rotor.
    let stored = r1[c("kinetic_energy_J")] + r1[c("potential_energy_J")]
        - r0[c("kinetic_energy_J")]
        - r0[c("potential_energy_J")];
    assert!((stored - f(&m["stored_energy_change_J"])).abs() < 1e-15);
    // The state of charge falls by the charge drawn.
    let dsoc = r0[c("state_of_charge")] - r1[c("state_of_charge")];
    assert!(dsoc > 0.0 && dsoc < 1e-3, "{dsoc}");

    // The steady state of the 5-strip vehicle, checked independently here.
    let ss = &s["steady_state"];
    let fs = f(&ss["frequency_Hz"]);
    let dm = DriveParams::default();
    let mut p = Params::default();
    p.aero.strips = 5;
    let p = coupled_params(&p, &dm);
    let load = mean_load(&p, fs);
    let motor = crank_torque_speed_curve(&dm, 1.0, DEFAULT_THROTTLE, 2.0 * PI * fs);
    assert!((load - motor).abs() <= 1e-9 * motor, "{load} vs {motor}");
    assert!((f(&ss["motor_crank_torque_Nm"]) - motor).abs() <= 1e-12 * motor);
    // The periodic orbit sits within 2 % of the constant-speed prediction.
    let fp = f(&s["periodic_orbit"]["frequency_Hz"]);
    assert!((fp / fs - 1.0).abs() < 0.02, "{fp} vs {fs}");
}
