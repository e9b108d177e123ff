//! Four-bar kinematics: closure, analytic derivatives, mirror identity, strokes.

use flapping_wing::model::cycle::strokes;
use flapping_wing::model::kinematics::{angle_diff, Linkage};
use flapping_wing::model::{Params, Vehicle};
use std::f64::consts::PI;

fn linkage() -> Linkage {
    Linkage::new(&Params::default().geometry)
}

fn angles(link: &Linkage, t1: f64) -> [(f64, f64, f64); 6] {
    let p = link.pose(t1);
    [
        p.right.coupler(),
        p.right.rocker,
        p.left.coupler(),
        p.left.rocker,
        p.flap_right,
        p.flap_left,
    ]
    .map(|a| (a.value, a.d1, a.d2))
}

#[test]
fn loops_close_to_1e_12_m_over_a_revolution() {
    let link = linkage();
    let mut worst: f64 = 0.0;
    for k in 0..3600 {
        let t1 = 2.0 * PI * k as f64 / 3600.0;
        let p = link.pose(t1);
        worst = worst
            .max(link.right.residual(t1, &p.right))
            .max(link.left.residual(t1, &p.left));
    }
    // Lengths are O(1e-2) m, so rounding alone is O(1e-18) m.
    assert!(worst < 1e-12, "worst closure residual {worst:e} m");
}

#[test]
fn first_and_second_derivatives_match_central_differences() {
    let link = linkage();
    // h = 1e-5 rad: truncation ~ h^2 |f'''|/6 ~ 1e-10 and rounding ~ eps/h ~ 1e-11 for
    // derivatives of O(1); 1e-7 leaves a wide margin yet catches any wrong term.
    let h = 1e-5;
    for k in 0..720 {
        let t1 = 2.0 * PI * k as f64 / 720.0 + 0.001;
        let (m, c, p) = (
            angles(&link, t1 - h),
            angles(&link, t1),
            angles(&link, t1 + h),
        );
        for i in 0..6 {
            let fd1 = angle_diff(p[i].0, m[i].0) / (2.0 * h);
            let fd2 = (p[i].1 - m[i].1) / (2.0 * h);
            assert!(
                (fd1 - c[i].1).abs() < 1e-7,
                "angle {i} at t1 = {t1}: d1 {} vs fd {fd1}",
                c[i].1
            );
            assert!(
                (fd2 - c[i].2).abs() < 1e-6,
                "angle {i} at t1 = {t1}: d2 {} vs fd {fd2}",
                c[i].2
            );
        }
    }
}

#[test]
fn left_loop_mirrors_right_loop() {
    let link = linkage();
    for k in 0..360 {
        let t1 = 2.0 * PI * k as f64 / 360.0;
        let left = link.pose(t1).left.rocker;
        let right = link.pose(PI - t1).right.rocker;
        // t5(t1) = pi - t3(pi - t1); both loops are solved independently.
        assert!(angle_diff(left.value, PI - right.value).abs() < 1e-13);
        assert!((left.d1 - right.d1).abs() < 1e-12);
        assert!((left.d2 + right.d2).abs() < 1e-11);
    }
}

#[test]
fn joint_b_stays_above_c_on_the_default_branch() {
    let link = linkage();
    for k in 0..360 {
        let t1 = 2.0 * PI * k as f64 / 360.0;
        let p = link.pose(t1);
        assert!(
            libm::sin(p.right.rocker.value) < 0.0,
            "right sin t3 >= 0 at {t1}"
        );
        assert!(
            libm::sin(p.left.rocker.value) < 0.0,
            "left sin t5 >= 0 at {t1}"
        );
    }
}

#[test]
fn default_strokes_are_27_2_deg_with_a_200_160_split() {
    let v = Vehicle::new(Params::default()).unwrap();
    let [right, left] = strokes(&v);
    for s in [right, left] {
        // docs/model.md §3: +-27.2 deg to one decimal, stated before this code was written.
        assert!(
            (s.flap_max.to_degrees() - 27.2).abs() < 0.05,
            "max {}",
            s.flap_max.to_degrees()
        );
        assert!(
            (s.flap_min.to_degrees() + 27.2).abs() < 0.05,
            "min {}",
            s.flap_min.to_degrees()
        );
    }
    // "about 200 deg of crank for its upstroke and 160 deg for its downstroke".
    assert!((right.upstroke_crank.to_degrees() - 200.0).abs() < 0.5);
    assert!((left.upstroke_crank.to_degrees() - 160.0).abs() < 0.5);
    assert!((right.upstroke_crank + right.downstroke_crank - 2.0 * PI).abs() < 1e-12);
}

#[test]
fn closed_form_extremes_bound_a_dense_sampling() {
    let v = Vehicle::new(Params::default()).unwrap();
    let [right, left] = strokes(&v);
    let link = v.linkage();
    let (mut lo_r, mut hi_r, mut lo_l, mut hi_l) = (f64::MAX, f64::MIN, f64::MAX, f64::MIN);
    for k in 0..3600 {
        let p = link.pose(2.0 * PI * k as f64 / 3600.0);
        lo_r = lo_r.min(p.flap_right.value);
        hi_r = hi_r.max(p.flap_right.value);
        lo_l = lo_l.min(p.flap_left.value);
        hi_l = hi_l.max(p.flap_left.value);
    }
    // Sampling at 0.1 deg of crank is within (0.1 deg)^2 |phi''|/8 ~ 1e-6 rad of the extreme,
    // and never beyond it.
    for (sampled, exact, below) in [
        (lo_r, right.flap_min, false),
        (hi_r, right.flap_max, true),
        (lo_l, left.flap_min, false),
        (hi_l, left.flap_max, true),
    ] {
        assert!((sampled - exact).abs() < 1e-5, "{sampled} vs {exact}");
        assert!(if below {
            sampled <= exact + 1e-14
        } else {
            sampled >= exact - 1e-14
        });
    }
    // The extremes occur at the reported crank angles.
    let at = |t1: f64| link.pose(t1);
    assert!((at(right.crank_at_max).flap_right.value - right.flap_max).abs() < 1e-12);
    assert!((at(left.crank_at_min).flap_left.value - left.flap_min).abs() < 1e-12);
    assert!(at(right.crank_at_max).flap_right.d1.abs() < 1e-9);
}

#[test]
fn centred_mount_swings_symmetrically() {
    let v = Vehicle::new(Params::default()).unwrap();
    for s in strokes(&v) {
        assert!((s.flap_max + s.flap_min).abs() < 1e-12);
    }
}

/// The link directions the pose carries (computed without trigonometry) are the unit vectors
/// of its angles, and the differentiated loop they enter still closes.
#[test]
fn pose_directions_are_the_unit_vectors_of_its_angles() {
    use flapping_wing::model::kinematics::e;
    let link = linkage();
    for k in 0..720 {
        let t1 = 2.0 * std::f64::consts::PI * k as f64 / 720.0 - 0.3;
        let p = link.pose(t1);
        let close = |v: nalgebra::Vector2<f64>, a: f64, what: &str| {
            assert!(
                (v - e(a)).norm() < 1e-14,
                "{what} at t1 = {t1}: {v:?} vs e({a})"
            );
        };
        close(p.crank_dir, t1, "crank");
        close(
            p.right.coupler_dir,
            p.right.coupler().value,
            "right coupler",
        );
        close(p.right.rocker_dir, p.right.rocker.value, "right rocker");
        close(p.left.coupler_dir, p.left.coupler().value, "left coupler");
        close(p.left.rocker_dir, p.left.rocker.value, "left rocker");
        close(p.psi_dir_right, p.psi_right.value, "right wing");
        close(p.psi_dir_left, p.psi_left.value, "left wing");
        assert!(link.right.residual(t1, &p.right) < 1e-14);
        assert!(link.left.residual(t1, &p.left) < 1e-14);
    }
}
