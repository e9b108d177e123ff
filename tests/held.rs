//! The rates with the stall state held (what the located integration evaluates): equal to
//! the reference rates bit for bit in the stall state the reference picks, smooth across a
//! stall flip where the reference jumps, with a margin that changes sign at the flip.

use flapping_wing::model::{Params, Rates, Vehicle};
use std::f64::consts::PI;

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

fn close(a: &Rates, b: &Rates, rel: f64) -> bool {
    let c = |x: f64, y: f64| (x - y).abs() <= rel * (1.0 + x.abs().max(y.abs()));
    c(a.crank_acceleration, b.crank_acceleration)
        && c(a.aero_power, b.aero_power)
        && c(a.aero_torque, b.aero_torque)
        && c(a.load_torque, b.load_torque)
}

/// In the stall state the reference picks, the held rates are the reference's: bit for bit
/// where the held evaluation says so (always at prescribed speed), to 1e-9 otherwise (a
/// sliding motion, or a solve whose iterates crossed a stall limit); the margin is >= 0.
#[test]
fn held_in_the_reference_state_the_rates_are_the_reference_rates() {
    let (mut exact, mut sliding, mut total) = (0, 0, 0);
    for v in vehicles() {
        for (t1d, torque) in drives(&v) {
            for k in 0..360 {
                let t1 = f64::from(k) * PI / 180.0;
                let (mode, reference) = v.stall_mode(t1, t1d, torque).unwrap();
                let held = v.rates_held(t1, t1d, torque, &mode).unwrap();
                total += 1;
                assert!(
                    held.margin >= 0.0,
                    "{t1} {t1d} {torque:?}: {held:?} {mode:?}"
                );
                if held.exact {
                    exact += 1;
                    assert_eq!(held.rates, reference, "{t1} {t1d} {torque:?}");
                } else {
                    assert!(torque.is_some(), "prescribed speed is always exact");
                    assert!(
                        close(&held.rates, &reference, 1e-9),
                        "{t1} {t1d} {torque:?}: {:?} vs {reference:?} {mode:?}",
                        held.rates
                    );
                }
                sliding += usize::from(mode.is_sliding());
            }
        }
    }
    // Measured: 1686 of 2880 exact (all 720 at prescribed speed), 84 sliding.
    eprintln!("{exact} of {total} exact, {sliding} sliding");
    assert!(exact > total / 2, "{exact} of {total}");
}

/// Across a stall flip the reference rates jump; held in the state before the flip they
/// move on smoothly (as a Taylor step predicts), and the margin turns negative. Where the
/// margin stays positive, the held state is still a solution and the reference picked
/// another root of the torque balance (counted, not a flip).
#[test]
fn held_across_a_flip_the_rates_are_smooth_and_the_margin_changes_sign() {
    let (mut flips, mut other_roots) = (0, 0);
    for v in vehicles() {
        for (t1d, torque) in drives(&v) {
            let d = 1e-4;
            for k in 0..(2.0 * PI / d) as usize {
                let (t0, t1) = (k as f64 * d, (k + 1) as f64 * d);
                let (m0, r0) = v.stall_mode(t0, t1d, torque).unwrap();
                let (m1, r1) = v.stall_mode(t1, t1d, torque).unwrap();
                if m0 == m1 || m0.is_sliding() || m1.is_sliding() {
                    continue;
                }
                // The held rates one step earlier give the slope.
                let before = v.rates_held(t0 - d, t1d, torque, &m0).unwrap();
                let after = v.rates_held(t1, t1d, torque, &m0).unwrap();
                let predicted = 2.0 * r0.aero_torque - before.rates.aero_torque;
                let jump = (r1.aero_torque - predicted).abs();
                let held_dev = (after.rates.aero_torque - predicted).abs();
                if jump < 1e-6 {
                    continue; // a flip that barely changes the torque
                }
                if after.margin >= 0.0 {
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
