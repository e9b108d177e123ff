//! The spanwise distribution of the loads: each strip's contribution to its wing's lift and
//! thrust, from the full strip model (the same terms the wings' totals sum).

use super::Vehicle;
use crate::model::error::ModelError;

/// Each strip's contribution to its wing's lift and thrust [N], right wing first, root to
/// tip; each wing's values sum to its [`crate::model::aero::WingLoads`] lift and thrust.
#[derive(Debug, Clone, PartialEq)]
pub struct Spanwise {
    /// Lift of each strip [N]: `[right, left]`.
    pub lift: [Vec<f64>; 2],
    /// Thrust of each strip [N]: `[right, left]`.
    pub thrust: [Vec<f64>; 2],
}

impl Spanwise {
    /// `self + w (other - self)` strip by strip (the Filippov blend of two sides).
    fn blend(&self, other: &Spanwise, w: f64) -> Spanwise {
        let mix = |a: &[f64], b: &[f64]| a.iter().zip(b).map(|(x, y)| x + w * (y - x)).collect();
        Spanwise {
            lift: [0, 1].map(|i| mix(&self.lift[i], &other.lift[i])),
            thrust: [0, 1].map(|i| mix(&self.thrust[i], &other.thrust[i])),
        }
    }
}

impl Vehicle {
    /// The spanwise loads of both wings at crank angle `t1` [rad], speed `t1d` [rad/s] and
    /// acceleration `t1dd` [rad/s^2].
    pub fn spanwise(&self, t1: f64, t1d: f64, t1dd: f64) -> Spanwise {
        let n = self.params.aero.strips as usize;
        let fz = self.frozen(t1);
        let motions = Self::wing_motions(&fz.pose, t1, t1d, t1dd);
        let mut out = Spanwise {
            lift: [vec![0.0; n], vec![0.0; n]],
            thrust: [vec![0.0; n], vec![0.0; n]],
        };
        for (i, m) in motions.iter().enumerate() {
            let (lift, thrust) = (&mut out.lift[i], &mut out.thrust[i]);
            self.aero.wing_distribution(m, lift, thrust);
        }
        out
    }

    /// [`Self::spanwise`] of the torque-driven crank at (t1, t1d) under `crank_torque` [N m],
    /// at the acceleration of [`Self::snapshot_torque_driven`] (on a stall jump the Filippov
    /// blend of both sides, as the snapshot's totals).
    pub fn spanwise_torque_driven(
        &self,
        t1: f64,
        t1d: f64,
        crank_torque: f64,
    ) -> Result<Spanwise, ModelError> {
        let acc = self.solve_acceleration(t1, t1d, crank_torque)?;
        Ok(acc.at(|a| self.spanwise(t1, t1d, a), |lo, hi, w| lo.blend(hi, w)))
    }

    /// The strips' mid-span stations y [m], root to tip (both wings).
    pub fn strip_stations(&self) -> Vec<f64> {
        self.aero.stations().collect()
    }
}
