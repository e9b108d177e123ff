//! The rates with the stall state held (what the located integration evaluates): equal to
//! the reference rates bit for bit in the stall state the reference picks, smooth across a
//! stall flip where the reference jumps, with a margin that changes sign at the flip.

use flapping_wing::model::{Hints, Params, Vehicle};
use std::f64::consts::PI;

/// Held evaluations with the reference solve (as at a step's end).
const REFERENCE: Hints = Hints {
    focus: None,
    acceleration: None,
    reference: true,
    margin_only: false,
};

fn vehicles() -> Vec<Vehicle> {
    let mut stalls = Params::default();
    stalls.aero.twist_rate *= 3.0;
    stalls.aero.strips = 7;
    [Params::default(), stalls]
        .into_iter()
        .map(|p| Vehicle::new(p).unwrap())
        .collect()
}

/// The drives sampled: prescribed speed, and torque-driven at a few torques and speeds.
fn drives(v: &Vehicle) -> Vec<(f64, Option<f64>)> {
    let w = 2.0 * PI * v.params().drive.frequency;
    vec![
        (w, None),
        (w, Some(0.0)),
        (0.7 * w, Some(0.02)),
        (1.3 * w, Some(-0.01)),
    ]
}

/// In the stall state the reference picks, the held rates are the reference's, bit for bit
/// (also on a sliding motion), and the margin is >= 0.
#[test]
fn held_in_the_reference_state_the_rates_are_the_reference_rates() {
    let (mut exact, mut sliding, mut total) = (0, 0, 0);
    for v in vehicles() {
        for (t1d, torque) in drives(&v) {
            for k in 0..360 {
                let t1 = f64::from(k) * PI / 180.0;
                let (mode, reference) = v.stall_mode(t1, t1d, torque).unwrap();
                assert!(reference.margin >= 0.0, "{reference:?}");
                let reference = reference.rates;
                let held = v.rates_held(t1, t1d, torque, &mode, REFERENCE).unwrap();
                total += 1;
                assert!(
                    held.margin >= 0.0,
                    "{t1} {t1d} {torque:?}: {held:?} {mode:?}"
                );
                assert!(held.exact, "{t1} {t1d} {torque:?}: {held:?}");
                exact += 1;
                assert_eq!(held.rates, reference, "{t1} {t1d} {torque:?}");
                sliding += usize::from(mode.is_sliding());
            }
        }
    }
    eprintln!("{exact} of {total} exact, {sliding} sliding (measured: 84)");
    assert!(sliding > 0, "the samples include sliding motions");
}

/// Across a stall flip the reference rates jump; held in the state before the flip they
/// move on smoothly (as a Taylor step predicts), and the margin turns negative. Where the
/// held state is still a solution but the reference picked another root of the torque
/// balance, the margin is -inf (counted, not a flip).
#[test]
fn held_across_a_flip_the_rates_are_smooth_and_the_margin_changes_sign() {
    let (mut flips, mut other_roots) = (0, 0);
    for v in vehicles() {
        for (t1d, torque) in drives(&v) {
            let d = 1e-4;
            for k in 0..(2.0 * PI / d) as usize {
                let (t0, t1) = (k as f64 * d, (k + 1) as f64 * d);
                let (m0, r0) = v.stall_mode(t0, t1d, torque).unwrap();
                let r0 = r0.rates;
                let (m1, r1) = v.stall_mode(t1, t1d, torque).unwrap();
                let r1 = r1.rates;
                if m0 == m1 || m0.is_sliding() || m1.is_sliding() {
                    continue;
                }
                // The held rates one step earlier give the slope.
                let before = v.rates_held(t0 - d, t1d, torque, &m0, REFERENCE).unwrap();
                let after = v.rates_held(t1, t1d, torque, &m0, REFERENCE).unwrap();
                let predicted = 2.0 * r0.aero_torque - before.rates.aero_torque;
                let jump = (r1.aero_torque - predicted).abs();
                let held_dev = (after.rates.aero_torque - predicted).abs();
                if jump < 1e-6 {
                    continue; // a flip that barely changes the torque
                }
                if after.margin == f64::NEG_INFINITY {
                    assert!(torque.is_some(), "{t1}: one root at prescribed speed");
                    other_roots += 1;
                    continue;
                }
                flips += 1;
                assert!(
                    held_dev < 0.01 * jump,
                    "{t1}: held {held_dev:e}, jump {jump:e}"
                );
            }
        }
    }
    eprintln!("{flips} flips, {other_roots} changes of root");
    assert!(flips > 10, "{flips} flips");
}

/// A stall state held on a vehicle with another strip count is refused, not misread.
#[test]
fn a_stall_state_of_another_strip_count_is_refused() {
    let v = vehicles();
    let (mode, _) = v[1].stall_mode(0.3, 20.0, Some(0.05)).unwrap();
    let e = v[0]
        .rates_held(0.3, 20.0, Some(0.05), &mode, REFERENCE)
        .unwrap_err();
    // 7 strips per wing are 2 blocks of 4 per wing; the defaults' 20 are 5.
    assert!(
        e.to_string()
            .contains("stall state of 4 strip blocks held on a vehicle of 10"),
        "{e}"
    );
}
