//! The spanwise loads: each strip's lift and thrust sum to the wing's totals of the snapshot
//! (the FMU's outputs) to rounding, at several strip counts, prescribed and torque-driven,
//! on both sides of stall; the stations are the strips' mid-spans.

use flapping_wing::model::{Params, Vehicle};

/// |sum(terms) - total| within 1e-12 of the sum of |terms| (the rounding of two summation
/// orders: the snapshot's SIMD blocks against the strip loop).
fn sums_to(terms: &[f64], total: f64, what: &str) {
    let sum: f64 = terms.iter().sum();
    let scale: f64 = terms.iter().map(|x| x.abs()).sum::<f64>().max(1e-300);
    assert!(
        (sum - total).abs() <= 1e-12 * scale,
        "{what}: strips sum to {sum}, total {total} (scale {scale})"
    );
}

#[test]
fn strips_sum_to_the_wing_totals_at_several_strip_counts() {
    let mut stalled = 0;
    for strips in [1, 3, 7, 20, 80] {
        let mut p = Params::default();
        p.aero.strips = strips;
        let v = Vehicle::new(p).unwrap();
        let w = std::f64::consts::TAU * 3.5;
        for k in 0..24 {
            let t1 = 0.3 + k as f64 * std::f64::consts::TAU / 24.0;
            let s = v.snapshot_prescribed(t1, w);
            let d = v.spanwise(t1, w, 0.0);
            assert_eq!(d.lift[0].len(), strips as usize);
            sums_to(&d.lift[0], s.lift_right, "prescribed right lift");
            sums_to(&d.lift[1], s.lift_left, "prescribed left lift");
            sums_to(&d.thrust[0], s.thrust_right, "prescribed right thrust");
            sums_to(&d.thrust[1], s.thrust_left, "prescribed left thrust");
            for torque in [0.0, 0.0627, 0.3] {
                let s = v.snapshot_torque_driven(t1, 0.8 * w, torque).unwrap();
                let d = v.spanwise_torque_driven(t1, 0.8 * w, torque).unwrap();
                sums_to(&d.lift[0], s.lift_right, "torque-driven right lift");
                sums_to(&d.lift[1], s.lift_left, "torque-driven left lift");
                sums_to(&d.thrust[0], s.thrust_right, "torque-driven right thrust");
                sums_to(&d.thrust[1], s.thrust_left, "torque-driven left thrust");
                let both: Vec<f64> = d.lift[0].iter().chain(&d.lift[1]).copied().collect();
                sums_to(&both, s.lift, "torque-driven lift");
                let wings = v.wings(t1, 0.8 * w, s.crank_acceleration);
                stalled += usize::from(wings[0].stalled_strips + wings[1].stalled_strips > 0);
            }
        }
        let y = v.strip_stations();
        let dy = 0.33 / f64::from(strips);
        assert_eq!(y.len(), strips as usize);
        for (j, yj) in y.iter().enumerate() {
            assert!((yj - (j as f64 + 0.5) * dy).abs() < 1e-15, "station {j}");
        }
    }
    assert!(stalled > 10, "the states cover stalled strips ({stalled})");
}
