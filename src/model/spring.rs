//! Thorax-like tension springs from O to Q = C + r e(psi) on each wing (paper section 4).

use nalgebra::Vector2;

use super::kinematics::{e, e_perp, Angle};
use super::params::Spring;

/// State of one spring.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpringState {
    /// Length |OQ| [m].
    pub length: f64,
    /// d length / d t1 [m/rad].
    pub length_rate: f64,
    /// Tension ks max(length - l0, 0) [N].
    pub force: f64,
    /// Stored energy ks max(length - l0, 0)^2 / 2 [J].
    pub energy: f64,
    /// Generalised (applied) torque on t1: -force d length/d t1 [N m].
    pub torque: f64,
}

/// One spring attached at distance r along the wing of direction psi pivoted at `pivot`.
pub fn spring_state(s: &Spring, pivot: Vector2<f64>, psi: Angle) -> SpringState {
    let q = pivot + s.attachment * e(psi.value);
    let dq = s.attachment * psi.d1 * e_perp(psi.value);
    let length = q.norm();
    let length_rate = if length > 0.0 {
        q.dot(&dq) / length
    } else {
        0.0
    };
    let stretch = (length - s.free_length).max(0.0);
    let force = s.stiffness * stretch;
    SpringState {
        length,
        length_rate,
        force,
        energy: 0.5 * s.stiffness * stretch * stretch,
        torque: -force * length_rate,
    }
}
