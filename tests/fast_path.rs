//! The one-pass evaluation of the state derivatives (strip coefficients affine in the crank
//! acceleration) agrees with the full strip model: loads, stall breakpoints, the solved
//! acceleration with its Filippov blend, and the prescribed-speed load torque.

use flapping_wing::model::aero::{StripBlocks, WingMotion};
use flapping_wing::model::{Params, Snapshot, Vehicle};
use std::f64::consts::PI;

fn motions(v: &Vehicle, t1: f64, t1d: f64) -> [WingMotion; 2] {
    let p = v.linkage().pose(t1);
    [p.flap_right, p.flap_left].map(|phi| WingMotion {
        flap: phi.value,
        flap_rate: phi.d1 * t1d,
        flap_acceleration: phi.d2 * t1d * t1d,
        crank_angle: t1,
        crank_speed: t1d,
        crank_acceleration: 0.0,
        flap_gain: phi.d1,
    })
}

fn vehicles() -> Vec<Vehicle> {
    let mut stalls = Params::default();
    stalls.aero.twist_rate *= 3.0;
    stalls.aero.strips = 7;
    let mut paper = Params::default();
    paper.aero.moment_projection = flapping_wing::model::params::MomentProjection::Paper;
    [Params::default(), stalls, paper]
        .into_iter()
        .map(|p| Vehicle::new(p).unwrap())
        .collect()
}

/// Q_aero and the air power from the coefficients equal the full strip model's sums at any
/// crank acceleration, stalled strips included; the one pass of sums and forces (the
/// constant-speed cycle's) gives the bits of the two passes.
#[test]
fn coefficient_sums_equal_the_strip_model() {
    for v in vehicles() {
        let m = v.strip_model();
        for k in 0..72 {
            let t1 = 2.0 * PI * k as f64 / 72.0 + 0.01;
            for t1d in [3.0, 22.0, -15.0] {
                let mut blocks = StripBlocks::default();
                blocks.build(m, &motions(&v, t1, t1d), libm::sincos(t1));
                for a in [0.0, 350.0, -2000.0, 1e4] {
                    let s = blocks.sums(a);
                    let cos_phi = [0.9, 0.8];
                    let (s1, f1) = blocks.sums_forces(a, cos_phi);
                    let bits = |x: [f64; 2]| x.map(f64::to_bits);
                    assert_eq!(bits([s1.torque, s1.power]), bits([s.torque, s.power]));
                    let f2 = blocks.forces(a, cos_phi);
                    assert_eq!(f1.map(|(l, t)| bits([l, t])), f2.map(|(l, t)| bits([l, t])));
                    let pose = v.linkage().pose(t1);
                    let w = v.wings(t1, t1d, a);
                    let torque = w[0].flap_moment * pose.flap_right.d1
                        + w[1].flap_moment * pose.flap_left.d1;
                    let power = w[0].power + w[1].power;
                    let scale = 1e-12 * (1.0 + torque.abs() + power.abs());
                    assert!(
                        (s.torque - torque).abs() <= scale,
                        "{t1} {t1d} {a}: {} vs {torque}",
                        s.torque
                    );
                    assert!(
                        (s.power - power).abs() <= scale,
                        "{t1} {t1d} {a}: {} vs {power}",
                        s.power
                    );
                }
            }
        }
    }
}

/// The breakpoints from the coefficients are the full model's, and the stall count flips
/// across each.
#[test]
fn coefficient_breakpoints_equal_the_strip_model() {
    for v in vehicles() {
        let m = v.strip_model();
        for k in 0..36 {
            let t1 = 2.0 * PI * k as f64 / 36.0;
            let ms = motions(&v, t1, 22.0);
            let mut blocks = StripBlocks::default();
            blocks.build(m, &ms, libm::sincos(t1));
            let mut fast = Vec::new();
            blocks.breakpoints(&mut fast);
            let mut full = Vec::new();
            for mo in &ms {
                m.stall_breakpoints(&m.wing_frame(mo), &mut full);
            }
            fast.sort_unstable_by(f64::total_cmp);
            full.sort_unstable_by(f64::total_cmp);
            assert_eq!(fast.len(), full.len());
            for (a, b) in fast.iter().zip(&full) {
                assert!((a - b).abs() <= 1e-9 * (1.0 + b.abs()), "{a} vs {b}");
            }
        }
    }
}

/// The one-pass derivatives equal the snapshot's: the crank acceleration (root or Filippov
/// jump) and the air power of the torque-driven crank, the load torque at prescribed speed.
#[test]
fn rates_equal_the_snapshot() {
    let mut jumps = 0;
    for v in vehicles() {
        for k in 0..360 {
            let t1 = 2.0 * PI * k as f64 / 360.0;
            for (t1d, torque) in [(22.0, 0.0627), (5.0, 0.01), (30.0, -0.05), (0.0, 0.2)] {
                let r = v.rates_torque_driven(t1, t1d, torque).unwrap();
                let s = v.snapshot_torque_driven(t1, t1d, torque).unwrap();
                let (o, _) = v.snapshot_one_pass(t1, t1d, Some(torque)).unwrap();
                assert_eq!(o.crank_acceleration, r.crank_acceleration);
                assert!((o.aero_power - r.aero_power).abs() <= 1e-11 * (1.0 + r.aero_power.abs()));
                // The FMU's load torque balances the motor torque, on stall jumps too.
                assert!(
                    (o.load.total - torque).abs() <= 1e-12,
                    "{t1} {t1d}: {}",
                    o.load.total
                );
                let a_scale = 1e-9 * (1.0 + s.crank_acceleration.abs());
                assert!(
                    (r.crank_acceleration - s.crank_acceleration).abs() <= a_scale,
                    "{t1} {t1d}: {} vs {}",
                    r.crank_acceleration,
                    s.crank_acceleration
                );
                assert!((r.aero_power - s.aero_power).abs() <= 1e-9 * (1.0 + s.aero_power.abs()));
                // On a jump the blended load torque is the motor torque.
                assert!((s.load.total - torque).abs() <= 1e-9);
                // The outputs from the coefficients are the full strip model's.
                assert_outputs_close(&o, &s, 1e-9);
                let stalled = v.wings(t1, t1d, s.crank_acceleration);
                jumps += usize::from(stalled[0].stalled_strips + stalled[1].stalled_strips > 0);
            }
            let p = v.rates_prescribed(t1, 22.0);
            let s = v.snapshot(t1, 22.0, 0.0);
            let (o, _) = v.snapshot_one_pass(t1, 22.0, None).unwrap();
            assert_outputs_close(&o, &s, 1e-12);
            assert!((p.load_torque - s.load.total).abs() <= 1e-12 * (1.0 + s.load.total.abs()));
            assert!((p.aero_power - s.aero_power).abs() <= 1e-12 * (1.0 + s.aero_power.abs()));
        }
    }
    assert!(jumps > 0, "no stalled sample exercised");
}

/// Every field of the snapshot `o` (from the strip coefficients) equals the full strip
/// model's `s` to `rel` relative to 1 + |field|.
fn assert_outputs_close(o: &Snapshot, s: &Snapshot, rel: f64) {
    let fields = |x: &Snapshot| {
        [
            x.crank_angle,
            x.crank_speed,
            x.crank_acceleration,
            x.coupler_angle_right,
            x.rocker_angle_right,
            x.coupler_angle_left,
            x.rocker_angle_left,
            x.flap_angle_right,
            x.flap_angle_left,
            x.lift,
            x.thrust,
            x.lift_right,
            x.lift_left,
            x.thrust_right,
            x.thrust_left,
            x.load.inertia,
            x.load.gravity,
            x.load.aero,
            x.load.spring,
            x.load.total,
            x.crank_power,
            x.aero_power,
            x.kinetic_energy,
            x.potential_energy,
        ]
    };
    for (k, (a, b)) in fields(o).into_iter().zip(fields(s)).enumerate() {
        assert!(
            (a - b).abs() <= rel * (1.0 + b.abs()),
            "field {k}: {a} vs {b} at t1 {} t1d {}",
            s.crank_angle,
            s.crank_speed
        );
    }
}

/// The outputs read right after an evaluation reuse its solve (per-thread cache keyed by the
/// vehicle and the inputs bit for bit): they are bit-identical to the outputs computed with
/// nothing cached, and a different vehicle or input never picks up another's solve.
#[test]
fn outputs_after_an_evaluation_equal_a_fresh_evaluation() {
    let vs = vehicles();
    let other = Vehicle::new(Params::default()).unwrap();
    for v in &vs {
        for &(t1, t1d, torque) in &[
            (0.3, 25.0, 0.06),
            (2.1, 18.0, -0.02),
            (4.0, 40.0, 0.2),
            (0.611, 30.0, -0.05),
        ] {
            for prescribed in [false, true] {
                let tq = (!prescribed).then_some(torque);
                // Fresh: the other vehicle evaluated last, at other inputs.
                other.rates_torque_driven(t1 + 1.0, t1d, torque).unwrap();
                let fresh = v.snapshot_one_pass(t1, t1d, tq).unwrap();
                // Right after this vehicle's evaluation at the same inputs.
                if prescribed {
                    v.rates_prescribed(t1, t1d);
                } else {
                    v.rates_torque_driven(t1, t1d, torque).unwrap();
                }
                let reused = v.snapshot_one_pass(t1, t1d, tq).unwrap();
                assert_eq!(fresh, reused, "{t1} {t1d} {tq:?}");
                // Another vehicle at the same inputs must not reuse v's solve.
                let o_fresh = {
                    other.rates_torque_driven(t1 + 1.0, t1d, torque).unwrap();
                    other.snapshot_one_pass(t1, t1d, tq).unwrap()
                };
                if prescribed {
                    v.rates_prescribed(t1, t1d);
                } else {
                    v.rates_torque_driven(t1, t1d, torque).unwrap();
                }
                assert_eq!(other.snapshot_one_pass(t1, t1d, tq).unwrap(), o_fresh);
                // The torque is part of the key.
                if !prescribed {
                    v.rates_torque_driven(t1, t1d, torque + 0.01).unwrap();
                    assert_eq!(v.snapshot_one_pass(t1, t1d, tq).unwrap(), fresh);
                }
            }
        }
    }
}

/// The constant-speed cycle (one strip pass per sample) equals the full strip model's
/// snapshots at t1dd = 0, sample by sample, stalled strips and odd strip counts included.
#[test]
fn cycle_samples_equal_the_strip_model() {
    use flapping_wing::model::cycle::constant_speed_cycle;
    for v in vehicles() {
        let c = constant_speed_cycle(&v, 72);
        let w = 2.0 * PI * v.params().drive.frequency;
        for (k, s) in c.samples.iter().enumerate() {
            let full = v.snapshot(2.0 * PI * k as f64 / 72.0, w, 0.0);
            assert_outputs_close(s, &full, 1e-12);
        }
    }
}

/// Strip counts that are not a multiple of the four SIMD lanes (padding lanes carry no load):
/// sums, breakpoints, the torque-driven rates and the outputs equal the full strip model's.
#[test]
fn any_strip_count_equals_the_strip_model() {
    for strips in [1, 2, 3, 5, 6, 9, 13] {
        let mut p = Params::default();
        p.aero.strips = strips;
        p.aero.twist_rate *= 2.0;
        let v = Vehicle::new(p).unwrap();
        let m = v.strip_model();
        for k in 0..24 {
            let t1 = 2.0 * PI * k as f64 / 24.0 + 0.05;
            let t1d = 20.0;
            let mut blocks = StripBlocks::default();
            blocks.build(m, &motions(&v, t1, t1d), libm::sincos(t1));
            for a in [0.0, -800.0, 600.0] {
                let s = blocks.sums(a);
                let pose = v.linkage().pose(t1);
                let w = v.wings(t1, t1d, a);
                let torque =
                    w[0].flap_moment * pose.flap_right.d1 + w[1].flap_moment * pose.flap_left.d1;
                let power = w[0].power + w[1].power;
                let scale = 1e-12 * (1.0 + torque.abs() + power.abs());
                assert!(
                    (s.torque - torque).abs() <= scale,
                    "{strips} strips: {} vs {torque}",
                    s.torque
                );
                assert!(
                    (s.power - power).abs() <= scale,
                    "{strips} strips: {} vs {power}",
                    s.power
                );
                let cos_phi = [
                    libm::cos(pose.flap_right.value),
                    libm::cos(pose.flap_left.value),
                ];
                let f = blocks.forces(a, cos_phi);
                for (wing, (lift, thrust)) in f.into_iter().enumerate() {
                    let (l, t) = (w[wing].lift, w[wing].thrust);
                    assert!(
                        (lift - l).abs() <= 1e-12 * (1.0 + l.abs()),
                        "{strips}: {lift} vs {l}"
                    );
                    assert!(
                        (thrust - t).abs() <= 1e-12 * (1.0 + t.abs()),
                        "{strips}: {thrust} vs {t}"
                    );
                }
            }
            let mut fast = Vec::new();
            blocks.breakpoints(&mut fast);
            assert_eq!(fast.len(), {
                let mut full = Vec::new();
                for mo in &motions(&v, t1, t1d) {
                    m.stall_breakpoints(&m.wing_frame(mo), &mut full);
                }
                full.len()
            });
            let (snap, _) = v.snapshot_one_pass(t1, t1d, Some(0.06)).unwrap();
            let full = v.snapshot_torque_driven(t1, t1d, 0.06).unwrap();
            assert_outputs_close(&snap, &full, 1e-9);
        }
    }
}
