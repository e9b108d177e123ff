//! The constant-speed cycle of the paper's analysis (docs/model.md §8): t1 = 2 pi k / n,
//! t1d = 2 pi f, t1dd = 0.

use std::f64::consts::PI;

use super::kinematics::angle_diff;
use super::vehicle::{Snapshot, Vehicle};

/// Samples per revolution of the paper's cycle analysis.
pub const DEFAULT_SAMPLES: usize = 360;

/// Cycle means and peaks at constant crank speed.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct CycleSummary {
    /// Samples per revolution.
    pub samples: usize,
    /// Crank speed 2 pi f [rad/s].
    pub crank_speed: f64,
    /// Mean total lift [N].
    pub mean_lift: f64,
    /// Mean total thrust [N].
    pub mean_thrust: f64,
    /// Mean power delivered to the air by the flapping wings [W].
    pub mean_aero_power: f64,
    /// Mean crank power, load torque times crank speed [W].
    pub mean_crank_power: f64,
    /// Propulsive efficiency mean(T) U / mean(P_aero).
    pub efficiency: f64,
    /// Mean load torque [N m].
    pub mean_load: f64,
    /// Peak load torque [N m].
    pub max_load: f64,
    /// Smallest load torque [N m].
    pub min_load: f64,
    /// Cost of paper eq. 42: F = max(M_load) / mean(M_load).
    pub peak_to_mean: f64,
}

/// One sampled revolution with its summary.
#[derive(Debug, Clone, PartialEq)]
pub struct Cycle {
    /// Snapshots at t1_k = 2 pi k / n, k = 0..n-1.
    pub samples: Vec<Snapshot>,
    /// Means and peaks.
    pub summary: CycleSummary,
}

/// Samples one revolution at the constant crank speed 2 pi f of the parameters, each sample
/// with one strip pass ([`Vehicle::snapshot_one_pass`] at prescribed speed: what
/// [`Vehicle::snapshot`] gives at t1dd = 0, to rounding).
pub fn constant_speed_cycle(vehicle: &Vehicle, samples: usize) -> Cycle {
    let n = samples.max(1);
    let w = 2.0 * PI * vehicle.params().drive.frequency;
    let snaps: Vec<Snapshot> = (0..n)
        .map(|k| vehicle.snapshot_prescribed(2.0 * PI * k as f64 / n as f64, w))
        .collect();
    let mean = |f: fn(&Snapshot) -> f64| snaps.iter().map(f).sum::<f64>() / n as f64;
    let mean_load = mean(|s| s.load.total);
    let max_load = snaps
        .iter()
        .map(|s| s.load.total)
        .fold(f64::NEG_INFINITY, f64::max);
    let min_load = snaps
        .iter()
        .map(|s| s.load.total)
        .fold(f64::INFINITY, f64::min);
    let mean_thrust = mean(|s| s.thrust);
    let mean_aero_power = mean(|s| s.aero_power);
    let summary = CycleSummary {
        samples: n,
        crank_speed: w,
        mean_lift: mean(|s| s.lift),
        mean_thrust,
        mean_aero_power,
        mean_crank_power: mean(|s| s.crank_power),
        efficiency: mean_thrust * vehicle.params().flight.speed / mean_aero_power,
        mean_load,
        max_load,
        min_load,
        peak_to_mean: max_load / mean_load,
    };
    Cycle {
        samples: snaps,
        summary,
    }
}

/// Flap extremes of one wing, exact (closed form).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Stroke {
    /// Lowest flap angle [rad].
    pub flap_min: f64,
    /// Highest flap angle [rad].
    pub flap_max: f64,
    /// Crank angle at the lowest flap angle [rad], in (-pi, pi].
    pub crank_at_min: f64,
    /// Crank angle at the highest flap angle [rad], in (-pi, pi].
    pub crank_at_max: f64,
    /// Crank angle swept during the upstroke (from lowest to highest) [rad].
    pub upstroke_crank: f64,
    /// Crank angle swept during the downstroke [rad].
    pub downstroke_crank: f64,
}

/// Flap extremes of the right and left wings. The left wing obeys phi_L(t1) = phi_R(pi - t1).
pub fn strokes(vehicle: &Vehicle) -> [Stroke; 2] {
    let link = vehicle.linkage();
    let ext = link
        .right
        .rocker_extremes()
        .map(|(t1, t3)| (t1, t3 + link.mount()));
    let (lo, hi) = if ext[0].1 < ext[1].1 {
        (ext[0], ext[1])
    } else {
        (ext[1], ext[0])
    };
    let stroke = |t_min: f64, t_max: f64, f_min: f64, f_max: f64, up_sign: f64| {
        let up = (up_sign * (t_max - t_min)).rem_euclid(2.0 * PI);
        Stroke {
            flap_min: f_min,
            flap_max: f_max,
            crank_at_min: angle_diff(t_min, 0.0),
            crank_at_max: angle_diff(t_max, 0.0),
            upstroke_crank: up,
            downstroke_crank: 2.0 * PI - up,
        }
    };
    // The crank turns counter-clockwise (t1 increasing).
    let right = stroke(lo.0, hi.0, lo.1, hi.1, 1.0);
    let left = stroke(PI - lo.0, PI - hi.0, lo.1, hi.1, 1.0);
    [right, left]
}
