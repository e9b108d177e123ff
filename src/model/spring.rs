//! Thorax-like tension springs from O to Q = C + r e(psi) on each wing (paper section 4), and
//! torsion springs at the rocker pivots (not in the paper).

use nalgebra::Vector2;

use super::kinematics::{perp, Angle, Linkage, Pose};
use super::params::{Params, Spring, Torsion};

/// State of one spring.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct SpringState {
    /// Length |OQ| [m].
    pub length: f64,
    /// d length / d t1 [m/rad].
    pub length_rate: f64,
    /// Tension ks max(length - l0, 0) [N].
    pub force: f64,
    /// Stored energy [J]: ks max(length - l0, 0)^2 / 2, plus kt (phi - phi0)^2 / 2 from
    /// [`wing_springs`].
    pub energy: f64,
    /// Generalised (applied) torque on t1 [N m]: -force d length/d t1, plus
    /// -kt (phi - phi0) d phi/d t1 from [`wing_springs`].
    pub torque: f64,
}

/// Tension and torsion springs of both wings (right, left) at one pose: the tension state with
/// the torsion spring's energy and torque added to `energy` and `torque`.
pub fn wing_springs(p: &Params, linkage: &Linkage, pose: &Pose) -> [SpringState; 2] {
    let t = &p.torsion;
    let sides = [
        (
            linkage.right.pivot,
            (pose.psi_right, pose.psi_dir_right),
            pose.flap_right,
            t.neutral_right,
        ),
        (
            linkage.left.pivot,
            (pose.psi_left, pose.psi_dir_left),
            pose.flap_left,
            t.neutral_left,
        ),
    ];
    sides.map(|(pivot, psi, flap, neutral)| {
        let mut s = spring_state(&p.spring, pivot, psi);
        let (energy, torque) = torsion_state(t, flap, neutral);
        s.energy += energy;
        s.torque += torque;
        s
    })
}

/// Energy kt (phi - phi0)^2 / 2 [J] and generalised torque on t1 -kt (phi - phi0) dphi/dt1
/// [N m] of one torsion spring with neutral angle `neutral` at flap angle `flap`.
pub fn torsion_state(t: &Torsion, flap: Angle, neutral: f64) -> (f64, f64) {
    if t.stiffness == 0.0 {
        return (0.0, 0.0);
    }
    let twist = flap.value - neutral;
    (
        0.5 * t.stiffness * twist * twist,
        -t.stiffness * twist * flap.d1,
    )
}

/// One spring attached at distance r along the wing of direction psi (with `e_psi` =
/// e(psi)) pivoted at `pivot`.
pub fn spring_state(
    s: &Spring,
    pivot: Vector2<f64>,
    (psi, e_psi): (Angle, Vector2<f64>),
) -> SpringState {
    let q = pivot + s.attachment * e_psi;
    let dq = s.attachment * psi.d1 * perp(e_psi);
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
