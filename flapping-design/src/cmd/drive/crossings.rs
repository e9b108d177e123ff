//! Crossings of the crank angle through multiples of 2 pi, located by cubic Hermite
//! interpolation between output rows, and the settled values over the final window.

use std::f64::consts::PI;

use super::monolithic::Row;

/// Settled values over the whole revolutions inside the final window: crossings of the
/// crank angle through multiples of 2 pi, located by cubic Hermite interpolation of the
/// angle between output samples; the means are differences of the impulse integrals.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Settled {
    /// Whole revolutions in the window.
    pub revolutions: usize,
    /// First and last crossing times [s].
    pub from: f64,
    /// Last crossing time [s].
    pub to: f64,
    /// Revolutions / (to - from) [Hz].
    pub frequency: f64,
    /// Mean lift [N].
    pub mean_lift: f64,
    /// Mean thrust [N].
    pub mean_thrust: f64,
}

/// Hermite interpolation on [t0, t1] of a value with its derivatives at both ends.
fn hermite(t0: f64, t1: f64, y0: f64, y1: f64, d0: f64, d1: f64, t: f64) -> f64 {
    let h = t1 - t0;
    let s = (t - t0) / h;
    let (s2, s3) = (s * s, s * s * s);
    (2.0 * s3 - 3.0 * s2 + 1.0) * y0
        + (s3 - 2.0 * s2 + s) * h * d0
        + (-2.0 * s3 + 3.0 * s2) * y1
        + (s3 - s2) * h * d1
}

/// Crossings of the crank angle through multiples of 2 pi at or after `from` [s]: (time,
/// lift impulse, thrust impulse) there, by cubic Hermite interpolation between output rows
/// (the angle with the speed as its derivative, the impulses with lift and thrust).
pub fn crossings(rows: &[Row], from: f64) -> Vec<(f64, f64, f64)> {
    let mut cross = Vec::new();
    for w in rows.windows(2) {
        let (a, b) = (&w[0], &w[1]);
        if a.time_s < from {
            continue;
        }
        let turns = |r: &Row| (r.crank_angle_rad / (2.0 * PI)).floor();
        let (ka, kb) = (turns(a), turns(b));
        if kb > ka {
            let target = kb * 2.0 * PI;
            let at = |t, ya: f64, yb: f64, da: f64, db: f64| {
                hermite(a.time_s, b.time_s, ya, yb, da, db, t)
            };
            let (mut lo, mut hi) = (a.time_s, b.time_s);
            for _ in 0..60 {
                let mid = 0.5 * (lo + hi);
                let angle = at(
                    mid,
                    a.crank_angle_rad,
                    b.crank_angle_rad,
                    a.crank_speed_rad_s,
                    b.crank_speed_rad_s,
                );
                if angle < target {
                    lo = mid;
                } else {
                    hi = mid;
                }
            }
            let t = 0.5 * (lo + hi);
            let il = at(t, a.lift_impulse_ns, b.lift_impulse_ns, a.lift_n, b.lift_n);
            let it = at(
                t,
                a.thrust_impulse_ns,
                b.thrust_impulse_ns,
                a.thrust_n,
                b.thrust_n,
            );
            cross.push((t, il, it));
        }
    }
    cross
}

/// Finds the settled values from the rows of `drive.csv`: the whole revolutions that start
/// inside the final `window` seconds.
pub fn settled(rows: &[Row], window: f64) -> Option<Settled> {
    let t_end = rows.last()?.time_s;
    let cross = crossings(rows, t_end - window);
    if cross.len() < 2 {
        return None;
    }
    let (first, last) = (cross[0], cross[cross.len() - 1]);
    let span = last.0 - first.0;
    Some(Settled {
        revolutions: cross.len() - 1,
        from: first.0,
        to: last.0,
        frequency: (cross.len() - 1) as f64 / span,
        mean_lift: (last.1 - first.1) / span,
        mean_thrust: (last.2 - first.2) / span,
    })
}
