//! The campaign's metrics of one run (cosim/campaign.py `METRICS` and `metrics`, with
//! cosim/common.py `settled`), operation for operation as numpy evaluates them there, so that
//! they come out the same doubles: the cumulative trapezoids are numpy's sequential cumsum, the
//! interpolation is numpy's `interp`.

use std::f64::consts::PI;

use crate::job::Probes;
use crate::master::Recorded;

/// The settled cycle: whole crank revolutions in the final window (common.Settled).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settled {
    pub revolutions: usize,
    /// [s] first and last crossing of the crank angle through a multiple of 2 pi.
    pub start: f64,
    pub end: f64,
    /// [Hz]
    pub frequency: f64,
    /// [N]
    pub mean_lift: f64,
    /// [N]
    pub mean_thrust: f64,
}

/// common._cumtrapz: 0, then the running sum of 0.5 (y_i + y_{i+1}) (t_{i+1} - t_i).
fn cumtrapz(t: &[f64], y: &[f64]) -> Vec<f64> {
    let mut out = Vec::with_capacity(y.len());
    let mut acc = 0.0;
    out.push(0.0);
    for i in 1..y.len() {
        let v = 0.5 * (y[i] + y[i - 1]) * (t[i] - t[i - 1]);
        acc = if i == 1 { v } else { acc + v };
        out.push(acc);
    }
    out
}

/// common.settled: the crossings of the (continuous) crank angle through multiples of 2 pi in
/// the final `window` [s], linearly interpolated; None with fewer than two crossings.
pub fn settled(
    t: &[f64],
    angle: &[f64],
    lift: &[f64],
    thrust: &[f64],
    window: f64,
) -> Option<Settled> {
    let two_pi = 2.0 * PI;
    let turns: Vec<f64> = angle.iter().map(|a| (a / two_pi).floor()).collect();
    let last = *t.last()?;
    let idx: Vec<usize> = (0..t.len().saturating_sub(1))
        .filter(|&i| turns[i + 1] - turns[i] > 0.0 && t[i] >= last - window)
        .collect();
    if idx.len() < 2 {
        return None;
    }
    let (il, it) = (cumtrapz(t, lift), cumtrapz(t, thrust));
    let crossing = |i: usize| {
        let target = turns[i + 1] * two_pi;
        let s = (target - angle[i]) / (angle[i + 1] - angle[i]);
        let tc = t[i] + s * (t[i + 1] - t[i]);
        let seg = |c: &[f64], y: &[f64]| c[i] + (tc - t[i]) * (y[i] + 0.5 * s * (y[i + 1] - y[i]));
        (tc, seg(&il, lift), seg(&it, thrust))
    };
    let (t_a, l_a, th_a) = crossing(idx[0]);
    let (t_b, l_b, th_b) = crossing(idx[idx.len() - 1]);
    let span = t_b - t_a;
    Some(Settled {
        revolutions: idx.len() - 1,
        start: t_a,
        end: t_b,
        frequency: (idx.len() - 1) as f64 / span,
        mean_lift: (l_b - l_a) / span,
        mean_thrust: (th_b - th_a) / span,
    })
}

/// numpy.interp(x, xp, fp) for increasing `xp`, as numpy's C loop evaluates it: the left or
/// right value outside, fp[j] at a sample, else slope (x - xp[j]) + fp[j] (the other end's
/// form when that is NaN).
pub fn interp(x: f64, xp: &[f64], fp: &[f64]) -> f64 {
    let len = xp.len();
    if x.is_nan() {
        return x;
    }
    if x < xp[0] {
        return fp[0];
    }
    if x > xp[len - 1] {
        return fp[len - 1];
    }
    let j = xp.partition_point(|&v| v <= x) - 1;
    if j == len - 1 || xp[j] == x {
        return fp[j];
    }
    let slope = (fp[j + 1] - fp[j]) / (xp[j + 1] - xp[j]);
    let r = slope * (x - xp[j]) + fp[j];
    if r.is_nan() {
        let r2 = slope * (x - xp[j + 1]) + fp[j + 1];
        if r2.is_nan() && fp[j] == fp[j + 1] {
            return fp[j];
        }
        return r2;
    }
    r
}

/// The names of cosim/campaign.py METRICS, in its order.
pub const NAMES: [&str; 11] = [
    "frequency_Hz",
    "revolutions",
    "mean_lift_N",
    "mean_thrust_N",
    "mean_battery_power_W",
    "final_crank_speed_rad_s",
    "battery_energy_J",
    "final_state_of_charge",
    "energy_residual_J",
    "energy_residual_relative",
    "time_to_cutoff_s",
];

/// campaign.metrics of one recorded run, in [`NAMES`] order (None: not defined for the run).
pub fn metrics(rec: &Recorded, p: &Probes, window: f64) -> [Option<f64>; 11] {
    let t = &rec.times;
    let last = |v| *rec.real(v).last().expect("at least one sample");
    let first = |v| rec.real(v)[0];
    let mut out = [None; 11];
    out[5] = Some(last(p.crank_speed));
    let s = settled(
        t,
        rec.real(p.crank_angle),
        rec.real(p.lift),
        rec.real(p.thrust),
        window,
    );
    if let Some(s) = s {
        out[0] = Some(s.frequency);
        out[1] = Some(s.revolutions as f64);
        out[2] = Some(s.mean_lift);
        out[3] = Some(s.mean_thrust);
    }
    let stored = last(p.kinetic_energy) + last(p.potential_energy)
        - first(p.kinetic_energy)
        - first(p.potential_energy);
    match &p.motor {
        Some(m) => {
            let e = rec.real(m.battery_energy);
            let e_end = *e.last().expect("at least one sample");
            if let Some(s) = s {
                out[4] = Some((interp(s.end, t, e) - interp(s.start, t, e)) / (s.end - s.start));
            }
            out[6] = Some(e_end);
            out[7] = Some(last(m.state_of_charge));
            // Python's sum: 0 + l0 + l1 + ..., left to right.
            let losses = m.losses.iter().fold(0.0, |a, &v| a + last(v));
            let res = e_end - (last(p.aero_work) + losses + stored);
            out[8] = Some(res);
            out[9] = Some(res / e_end);
        }
        None => {
            let w = last(p.crank_work);
            let res = w - last(p.aero_work) - stored;
            out[8] = Some(res);
            out[9] = if w != 0.0 { Some(res / w) } else { None };
        }
    }
    if let Some(c) = &p.cutoff {
        let k = if c.boolean {
            let j = rec
                .booleans
                .iter()
                .position(|x| *x == c.var)
                .expect("the cutoff is read");
            rec.flags[j].iter().position(|&b| b != 0)
        } else {
            rec.real(c.var).iter().position(|&x| x != 0.0)
        };
        out[10] = k.map(|k| t[k]);
    }
    out
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn interp_matches_numpy_at_the_ends_samples_and_between() {
        let xp = [0.0, 1.0, 2.0];
        let fp = [1.0, 3.0, 2.0];
        assert_eq!(interp(-1.0, &xp, &fp), 1.0);
        assert_eq!(interp(3.0, &xp, &fp), 2.0);
        assert_eq!(interp(2.0, &xp, &fp), 2.0);
        assert_eq!(interp(1.0, &xp, &fp), 3.0);
        assert_eq!(interp(0.25, &xp, &fp), 1.5);
        assert_eq!(interp(1.5, &xp, &fp), 2.5);
    }

    #[test]
    fn settled_counts_whole_revolutions_of_a_steady_crank() {
        // 2 Hz: angle 4 pi t + 0.1, sampled every 1 ms for 2 s, crossing 2 pi m at
        // t = m / 2 - 0.008 s: 4 crossings (3 revolutions) after 0.4 s; constant forces.
        let t: Vec<f64> = (0..=2000).map(|k| k as f64 * 1e-3).collect();
        let angle: Vec<f64> = t.iter().map(|t| 4.0 * PI * t + 0.1).collect();
        let ones = vec![1.5; t.len()];
        let s = settled(&t, &angle, &ones, &ones, 1.6).expect("four crossings");
        assert_eq!(s.revolutions, 3);
        assert!((s.frequency - 2.0).abs() < 1e-9, "{}", s.frequency);
        assert!((s.mean_lift - 1.5).abs() < 1e-12, "{}", s.mean_lift);
        assert!(settled(&t[..300], &angle[..300], &ones[..300], &ones[..300], 0.3).is_none());
    }
}
