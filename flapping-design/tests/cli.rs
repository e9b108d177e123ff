//! End-to-end runs of every subcommand on small problems, checking the files and their
//! contents.

use std::path::Path;
use std::process::Command;

use flapping_design::output::read_csv;
use serde_json::Value;

fn run(args: &[&str]) -> Value {
    let out = Command::new(env!("CARGO_BIN_EXE_flapping-design"))
        .args(args)
        .output()
        .expect("binary runs");
    assert!(
        out.status.success(),
        "{args:?} failed: {}",
        String::from_utf8_lossy(&out.stderr)
    );
    serde_json::from_slice(&out.stdout).expect("stdout is JSON")
}

fn png(path: &Path) {
    let bytes = std::fs::read(path).unwrap_or_else(|e| panic!("{}: {e}", path.display()));
    assert_eq!(&bytes[1..4], b"PNG", "{}", path.display());
    assert!(
        bytes.len() > 10_000,
        "{} is suspiciously small",
        path.display()
    );
}

fn f(v: &Value) -> f64 {
    v.as_f64().unwrap_or_else(|| panic!("not a number: {v}"))
}

#[test]
fn cycle_writes_all_columns_and_the_paper_means() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().to_str().unwrap();
    let s = run(&[
        "cycle",
        "--samples",
        "36",
        "-o",
        o,
        "--spring",
        "200,0.03,0.08",
    ]);
    let t = read_csv(&dir.path().join("cycle.csv")).unwrap();
    assert_eq!(t.rows.len(), 36);
    let c = |n: &str| t.column(n).unwrap_or_else(|| panic!("column {n}"));
    // Components add up to the totals (same expression as the model, to rounding).
    for r in &t.rows {
        let sum = r[c("load_inertia_Nm")] + r[c("load_gravity_Nm")] + r[c("load_aero_Nm")];
        assert!((sum - r[c("load_total_no_spring_Nm")]).abs() < 1e-12);
        let with = r[c("load_total_no_spring_Nm")] + r[c("load_spring_Nm")];
        assert!((with - r[c("load_total_with_spring_Nm")]).abs() < 1e-12);
        let sides = r[c("load_spring_right_Nm")] + r[c("load_spring_left_Nm")];
        assert!((sides - r[c("load_spring_Nm")]).abs() < 1e-12);
        assert!((r[c("lift_right_N")] + r[c("lift_left_N")] - r[c("lift_N")]).abs() < 1e-12);
        // Flap amplitude of the defaults: +-27.18 deg (exact extremes), never exceeded.
        assert!(r[c("flap_angle_right_deg")].abs() <= 27.18 + 1e-3);
    }
    // Means at 36 samples: the 360-sample values are 0.45675 N and 0.06748 N; the cycle
    // is smooth between stall switches, so 36 samples are within 2%.
    let ns = &s["no_spring"];
    assert!((f(&ns["mean_lift_N"]) - 0.4568).abs() < 0.02 * 0.4568);
    assert!((f(&ns["mean_thrust_N"]) - 0.0675).abs() < 0.02 * 0.0675);
    // A conservative spring leaves the mean load torque unchanged (to the sampling error
    // of the mean of an exact derivative: 1e-3 relative at 36 samples).
    let ws = &s["with_spring"]["summary"];
    let (m0, m1) = (f(&ns["mean_load_Nm"]), f(&ws["mean_load_Nm"]));
    assert!((m0 - m1).abs() < 1e-3 * m0, "{m0} vs {m1}");
    assert_eq!(f(&s["with_spring"]["spring"]["stiffness_N_m"]), 200.0);
    let up = f(&s["strokes"]["right"]["upstroke_crank_deg"]);
    assert!((up - 200.0).abs() < 0.1, "right upstroke {up} deg");
    let saved: Value =
        serde_json::from_str(&std::fs::read_to_string(dir.path().join("summary.json")).unwrap())
            .unwrap();
    assert_eq!(saved, s);
    for p in [
        "fig13_moments.png",
        "fig14_lift_thrust.png",
        "fig17_spring_torque.png",
        "fig18_load_torque.png",
        "angles.png",
    ] {
        png(&dir.path().join(p));
    }
}

#[test]
fn speed_sweep_lift_grows_with_speed() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().to_str().unwrap();
    let s = run(&[
        "sweep",
        "speed",
        "--from",
        "3",
        "--to",
        "6",
        "-n",
        "4",
        "--samples",
        "36",
        "-o",
        o,
        "-q",
    ]);
    let t = read_csv(&dir.path().join("sweep.csv")).unwrap();
    assert_eq!(t.rows.len(), 4);
    let (u, l) = (
        t.column("flight.speed").unwrap(),
        t.column("mean_lift_N").unwrap(),
    );
    // Attached flow dominates here: lift grows with U (roughly as U^2).
    for w in t.rows.windows(2) {
        assert!(
            w[1][l] > w[0][l] * 1.1,
            "lift must grow with U: {:?}",
            (w[0][u], w[1][u])
        );
    }
    // Lift crosses the 46 g weight between 4 and 6 m/s (4.97 m/s at 360 samples).
    let x = f(&s["findings"]["lift_equals_weight_at_SI"][0]);
    assert!((4.0..6.0).contains(&x), "{x}");
    png(&dir.path().join("fig16_speed_sweep.png"));
}

#[test]
fn twist_sweep_and_general_grid() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().to_str().unwrap();
    run(&[
        "sweep",
        "twist",
        "--from",
        "0",
        "--to",
        "100",
        "-n",
        "3",
        "--samples",
        "36",
        "-o",
        o,
        "-q",
    ]);
    let t = read_csv(&dir.path().join("sweep.csv")).unwrap();
    let th = t.column("mean_thrust_N").unwrap();
    // No feathering gives drag (negative thrust); the paper's range in between gives thrust.
    assert!(t.rows[0][th] < 0.0 && t.rows[1][th] > 0.05, "{:?}", t.rows);
    png(&dir.path().join("fig15_twist_sweep.png"));

    let g = dir.path().join("grid");
    let s = run(&[
        "sweep",
        "param",
        "drive.frequency",
        "--from",
        "3",
        "--to",
        "4",
        "-n",
        "2",
        "--name2",
        "aero.chord",
        "--from2",
        "0.14",
        "--to2",
        "0.18",
        "--n2",
        "2",
        "--samples",
        "36",
        "-o",
        g.to_str().unwrap(),
        "-q",
    ]);
    assert_eq!(s["points"], 4);
    let t = read_csv(&g.join("sweep.csv")).unwrap();
    assert_eq!(t.rows.len(), 4);
    assert!(t.column("drive.frequency").is_some() && t.column("aero.chord").is_some());
    png(&g.join("sweep.png"));
}

#[test]
fn unknown_parameter_lists_the_valid_ones() {
    let dir = tempfile::tempdir().unwrap();
    let out = Command::new(env!("CARGO_BIN_EXE_flapping-design"))
        .args([
            "sweep",
            "param",
            "flight.sped",
            "--from",
            "1",
            "--to",
            "2",
            "-o",
        ])
        .arg(dir.path())
        .output()
        .unwrap();
    assert!(!out.status.success());
    let e = String::from_utf8_lossy(&out.stderr);
    assert!(
        e.contains("flight.speed") && e.contains("spring.stiffness"),
        "{e}"
    );
}

#[test]
fn trim_balances_the_weight() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().to_str().unwrap();
    let s = run(&[
        "trim",
        "--from",
        "4",
        "--to",
        "6",
        "--scan",
        "3",
        "--samples",
        "36",
        "--weight-n",
        "0.45",
        "-o",
        o,
    ]);
    let t = &s["trim"];
    // The root is refined to 1e-10 of the interval: lift equals the weight to 1e-6 N.
    assert!(f(&t["lift_minus_weight_N"]).abs() < 1e-6, "{t}");
    assert!(t["cruise"].as_bool().unwrap());
    let u = f(&t["value_SI"]);
    assert!((4.5..5.5).contains(&u), "{u}");
    assert!(dir.path().join("trim_scan.csv").exists());
    png(&dir.path().join("trim.png"));
}

#[test]
fn optimize_reduces_f_and_reports_a_valid_bound() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().to_str().unwrap();
    let s = run(&[
        "optimize",
        "--samples",
        "36",
        "--starts",
        "2",
        "--max-iters",
        "300",
        "--bound-gap",
        "0.05",
        "--bound-cells",
        "4000",
        "-o",
        o,
    ]);
    let (f0, f1) = (f(&s["F_before"]), f(&s["F_after"]));
    assert!(f1 < f0 - 0.1, "{f0} -> {f1}");
    // The fast cost and the full model agree.
    assert!((f(&s["optimum"]["F_fast_cost"]) - f1).abs() < 1e-9);
    // The bound never exceeds the best design found, and F >= 1 always.
    let lb = f(&s["bound"]["proven_lower_bound_F"]);
    assert!((1.0..=f1 + 1e-12).contains(&lb), "{lb} vs {f1}");
    let x = &s["optimum"];
    assert!((0.0..=500.0).contains(&f(&x["ks_N_m"])));
    assert!((0.01..=0.1).contains(&f(&x["l0_m"])));
    assert!((0.025..=0.2).contains(&f(&x["r_m"])));
    let red = f(&s["reductions"]["paper_definition_F_percent"]);
    assert!((100.0 * (f0 - f1) / f0 - red).abs() < 1e-9);
    png(&dir.path().join("optimum").join("fig18_load_torque.png"));
    // The ceiling for any elastic element lies below the tension and torsion springs.
    let c = &s["ceiling"];
    let (same, indep) = (f(&c["same_element_F"]), f(&c["independent_F"]));
    assert!(indep <= same + 1e-6 && same < f1, "{indep} {same} {f1}");
    assert!(same <= f(&c["torsion_same_phi0_F"]) + 1e-6, "{c}");
    assert!((f(&c["same_element_reduction"]) - 100.0 * (f0 - same) / f0).abs() < 1e-9);
    assert_eq!(c["knots"], serde_json::json!([31, 61, 121]));
    let t = &s["torsion"]["same_phi0"];
    assert!(
        f(&t["F_full_model"]) < f0 && f(&t["kt_N_m_per_rad"]) > 0.0,
        "{t}"
    );
    assert!(f(&s["paper_readings"]["without_velocity_ratio"]["best_F"]) >= 1.0);
    png(&dir.path().join("elastic_g.png"));
}

#[test]
fn simulate_constant_and_tabulated_torque() {
    let dir = tempfile::tempdir().unwrap();
    let o = dir.path().join("const");
    let s = run(&[
        "simulate",
        "--t-end",
        "0.05",
        "--dt",
        "0.005",
        "--torque",
        "0.06",
        "-o",
        o.to_str().unwrap(),
    ]);
    let t = read_csv(&o.join("simulate.csv")).unwrap();
    assert_eq!(t.rows.len(), 11);
    let (ti, a, w) = (
        t.column("time_s").unwrap(),
        t.column("crank_angle_rad").unwrap(),
        t.column("crank_speed_rad_s").unwrap(),
    );
    // Output times are k dt exactly; the angle integrates the speed (trapezoid, 1e-3 rad
    // at these steps for a speed that changes by a few rad/s over the run).
    for (k, w2) in t.rows.windows(2).enumerate() {
        assert!((w2[1][ti] - 0.005 * (k + 1) as f64).abs() < 1e-12);
        let trap = 0.5 * (w2[0][w] + w2[1][w]) * 0.005;
        assert!((w2[1][a] - w2[0][a] - trap).abs() < 1e-3);
    }
    assert!(f(&s["final_crank_speed_rad_s"]) > 0.0);
    png(&o.join("simulate.png"));

    // A tabulated torque equal to the constant gives the same result.
    let csv = dir.path().join("torque.csv");
    std::fs::write(&csv, "time_s,torque_Nm\n0,0.06\n1,0.06\n").unwrap();
    let o2 = dir.path().join("table");
    let s2 = run(&[
        "simulate",
        "--t-end",
        "0.05",
        "--dt",
        "0.005",
        "--torque-csv",
        csv.to_str().unwrap(),
        "--no-plots",
        "-o",
        o2.to_str().unwrap(),
    ]);
    assert!((f(&s2["final_crank_angle_rad"]) - f(&s["final_crank_angle_rad"])).abs() < 1e-12);
}

#[test]
fn parameter_file_is_read() {
    let dir = tempfile::tempdir().unwrap();
    let p = dir.path().join("p.toml");
    std::fs::write(&p, "[flight]\nspeed = 6.0\n").unwrap();
    let s = run(&[
        "cycle",
        "--samples",
        "36",
        "--no-plots",
        "-p",
        p.to_str().unwrap(),
        "-o",
        dir.path().to_str().unwrap(),
    ]);
    // Faster flight, more lift than the 5 m/s defaults.
    assert!(f(&s["no_spring"]["mean_lift_N"]) > 0.5);
}
