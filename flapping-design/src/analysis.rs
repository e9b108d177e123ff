//! Shared pieces of the analyses: cycle summaries as JSON, stroke spans, paper values.

use flapping_wing::model::cycle::{constant_speed_cycle, strokes, CycleSummary, Stroke};
use flapping_wing::model::{Params, Vehicle};
use serde_json::{json, Value};

use crate::plot::{Span, PALETTE};

/// Values the paper publishes, as the project reads them (docs/model.md §8 and §9).
pub mod paper {
    /// Mean lift at the defaults [N] (paper section 3, Fig. 14).
    pub const MEAN_LIFT: f64 = 0.4568;
    /// Mean thrust at the defaults [N].
    pub const MEAN_THRUST: f64 = 0.0675;
    /// The bird's mass [kg] ("the weight of the bird which is 46 g").
    pub const MASS: f64 = 0.046;
    /// Chosen twist rate [deg/m] (16 deg/ft, printed "5.4934").
    pub const TWIST_DEG_PER_M: f64 = 52.4934;
    /// Flight speed of Table 2 [m/s].
    pub const SPEED: f64 = 5.0;
    /// Optimal stiffness [N/m].
    pub const KS: f64 = 375.1;
    /// Readings of the optimal free length [m] (printed "0.05").
    pub const L0_READINGS: [f64; 2] = [0.05, 0.025];
    /// Readings of the optimal attachment [m] (printed "0.1").
    pub const R_READINGS: [f64; 2] = [0.1, 0.12];
    /// Reported reduction of the variation [%].
    pub const REDUCTION_PERCENT: f64 = 56.3;
}

/// Summary as JSON, with units in the key names.
pub fn summary_json(s: &CycleSummary) -> Value {
    json!({
        "samples": s.samples,
        "crank_speed_rad_s": s.crank_speed,
        "mean_lift_N": s.mean_lift,
        "mean_thrust_N": s.mean_thrust,
        "mean_aero_power_W": s.mean_aero_power,
        "mean_crank_power_W": s.mean_crank_power,
        "propulsive_efficiency": s.efficiency,
        "mean_load_Nm": s.mean_load,
        "max_load_Nm": s.max_load,
        "min_load_Nm": s.min_load,
        "F_max_over_mean": s.peak_to_mean,
    })
}

/// Strokes as JSON (degrees).
pub fn strokes_json(v: &Vehicle) -> Value {
    let st = strokes(v);
    let one = |s: &Stroke| {
        json!({
            "flap_min_deg": s.flap_min.to_degrees(),
            "flap_max_deg": s.flap_max.to_degrees(),
            "crank_at_flap_min_deg": s.crank_at_min.to_degrees().rem_euclid(360.0),
            "crank_at_flap_max_deg": s.crank_at_max.to_degrees().rem_euclid(360.0),
            "upstroke_crank_deg": s.upstroke_crank.to_degrees(),
            "downstroke_crank_deg": s.downstroke_crank.to_degrees(),
        })
    };
    json!({ "right": one(&st[0]), "left": one(&st[1]) })
}

/// The downstroke of each wing as shaded spans over crank angle in [0, 360) deg.
pub fn downstroke_spans(v: &Vehicle) -> Vec<Span> {
    let st = strokes(v);
    let span = |s: &Stroke, label: &str, color| {
        let a = s.crank_at_max.to_degrees().rem_euclid(360.0);
        let b = a + s.downstroke_crank.to_degrees();
        let intervals = if b > 360.0 {
            vec![(a, 360.0), (0.0, b - 360.0)]
        } else {
            vec![(a, b)]
        };
        Span {
            label: label.to_string(),
            intervals,
            color,
        }
    };
    vec![
        span(&st[0], "right-wing downstroke", PALETTE[0]),
        span(&st[1], "left-wing downstroke", PALETTE[1]),
    ]
}

/// The constant-speed cycle summary of a parameter set.
pub fn summary(params: &Params, samples: usize) -> anyhow::Result<CycleSummary> {
    let v = Vehicle::new(params.clone()).map_err(|e| anyhow::anyhow!("{e}"))?;
    Ok(constant_speed_cycle(&v, samples).summary)
}

/// Reductions of the load-torque variation from `before` to `after`, by each candidate
/// reading of the paper's "percentage reduction in the variation" [%].
pub fn reductions(before: &CycleSummary, after: &CycleSummary) -> Value {
    reductions_from(
        [before.max_load, before.mean_load, before.min_load],
        [after.max_load, after.mean_load, after.min_load],
    )
}

/// As [`reductions`], from (max, mean, min) of the load torque before and after.
pub fn reductions_from(b: [f64; 3], a: [f64; 3]) -> Value {
    let (f0, f1) = (b[0] / b[1], a[0] / a[1]);
    json!({
        "F_before": f0,
        "F_after": f1,
        "paper_definition_F_percent": 100.0 * (f0 - f1) / f0,
        "excess_over_mean_percent": 100.0 * ((f0 - 1.0) - (f1 - 1.0)) / (f0 - 1.0),
        "peak_to_peak_percent": 100.0 * ((b[0] - b[2]) - (a[0] - a[2])) / (b[0] - b[2]),
        "peak_torque_percent": 100.0 * (b[0] - a[0]) / b[0],
        "definitions": {
            "paper_definition_F_percent": "(F0 - F1)/F0 with F = max/mean load torque (paper eq. 42): the one we call the paper's",
            "excess_over_mean_percent": "((F0-1) - (F1-1))/(F0-1) = reduction of (max - mean)/mean",
            "peak_to_peak_percent": "reduction of max - min of the load torque",
            "peak_torque_percent": "reduction of the peak load torque (equals the F reading when the mean is unchanged, as it is for a conservative spring)",
        }
    })
}
