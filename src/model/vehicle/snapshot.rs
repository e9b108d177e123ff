//! What the model reports at one instant: [`Snapshot`] with its [`LoadTorque`], from the full
//! strip model (the reference) or from the strip blocks of one evaluation (what the FMU
//! reports).

use super::scratch::with_scratch;
use super::solve::Acceleration;
use super::{check_finite, Frozen, Rates, Vehicle};
use crate::model::aero::WingLoads;
use crate::model::dynamics::Reflected;
use crate::model::error::ModelError;
use crate::model::kinematics::Pose;
use crate::model::spring::SpringState;

/// Load torques at the crank [N m]: what the motor must supply (paper eq. 41).
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct LoadTorque {
    /// (D + J_drive) t1dd + C t1d^2.
    pub inertia: f64,
    /// G(t1).
    pub gravity: f64,
    /// -Q_aero: the aerodynamic flap moments reflected to the crank.
    pub aero: f64,
    /// -Q_spring.
    pub spring: f64,
    /// Sum of the four.
    pub total: f64,
}

/// Everything the model reports at one instant.
#[derive(Debug, Clone, Copy, PartialEq, Default)]
pub struct Snapshot {
    /// Crank angle t1 [rad], not wrapped.
    pub crank_angle: f64,
    /// Crank speed [rad/s].
    pub crank_speed: f64,
    /// Crank acceleration [rad/s^2].
    pub crank_acceleration: f64,
    /// Right coupler angle t2 [rad].
    pub coupler_angle_right: f64,
    /// Right rocker angle t3 [rad].
    pub rocker_angle_right: f64,
    /// Left coupler angle t4 [rad].
    pub coupler_angle_left: f64,
    /// Left rocker angle t5 [rad].
    pub rocker_angle_left: f64,
    /// Right flap angle phi_R (tip up positive) [rad].
    pub flap_angle_right: f64,
    /// Left flap angle phi_L (tip up positive) [rad].
    pub flap_angle_left: f64,
    /// Total lift [N].
    pub lift: f64,
    /// Total thrust [N].
    pub thrust: f64,
    /// Right wing lift [N].
    pub lift_right: f64,
    /// Left wing lift [N].
    pub lift_left: f64,
    /// Right wing thrust [N].
    pub thrust_right: f64,
    /// Left wing thrust [N].
    pub thrust_left: f64,
    /// Load torque components at the crank [N m].
    pub load: LoadTorque,
    /// Power delivered at the crank, load torque times crank speed [W].
    pub crank_power: f64,
    /// Power the flapping wings deliver to the air [W].
    pub aero_power: f64,
    /// Kinetic energy of links and drive [J].
    pub kinetic_energy: f64,
    /// Gravity potential energy (zero at O) plus spring energy [J].
    pub potential_energy: f64,
}

impl LoadTorque {
    fn blend(&self, o: &Self, w: f64) -> Self {
        let l = |a: f64, b: f64| a + w * (b - a);
        Self {
            inertia: l(self.inertia, o.inertia),
            gravity: l(self.gravity, o.gravity),
            aero: l(self.aero, o.aero),
            spring: l(self.spring, o.spring),
            total: l(self.total, o.total),
        }
    }
}

impl Snapshot {
    /// (1 - w) self + w other, field by field.
    fn blend(&self, o: &Self, w: f64) -> Self {
        let l = |a: f64, b: f64| a + w * (b - a);
        Self {
            crank_angle: l(self.crank_angle, o.crank_angle),
            crank_speed: l(self.crank_speed, o.crank_speed),
            crank_acceleration: l(self.crank_acceleration, o.crank_acceleration),
            coupler_angle_right: l(self.coupler_angle_right, o.coupler_angle_right),
            rocker_angle_right: l(self.rocker_angle_right, o.rocker_angle_right),
            coupler_angle_left: l(self.coupler_angle_left, o.coupler_angle_left),
            rocker_angle_left: l(self.rocker_angle_left, o.rocker_angle_left),
            flap_angle_right: l(self.flap_angle_right, o.flap_angle_right),
            flap_angle_left: l(self.flap_angle_left, o.flap_angle_left),
            lift: l(self.lift, o.lift),
            thrust: l(self.thrust, o.thrust),
            lift_right: l(self.lift_right, o.lift_right),
            lift_left: l(self.lift_left, o.lift_left),
            thrust_right: l(self.thrust_right, o.thrust_right),
            thrust_left: l(self.thrust_left, o.thrust_left),
            load: self.load.blend(&o.load, w),
            crank_power: l(self.crank_power, o.crank_power),
            aero_power: l(self.aero_power, o.aero_power),
            kinetic_energy: l(self.kinetic_energy, o.kinetic_energy),
            potential_energy: l(self.potential_energy, o.potential_energy),
        }
    }
}

impl Vehicle {
    /// Everything at (t1, t1d, t1dd). For the prescribed-speed crank pass t1dd = 0; the
    /// load torque is then what the motor must supply.
    pub fn snapshot(&self, t1: f64, t1d: f64, t1dd: f64) -> Snapshot {
        let fz = self.frozen(t1);
        let wings = self.wing_loads(&fz, t1, t1d, t1dd);
        let load = self.load_torque(&fz, &wings, t1d, t1dd);
        let p = &fz.pose;
        let d_total = fz.reflected.d + self.params.drive.inertia;
        Snapshot {
            crank_angle: t1,
            crank_speed: t1d,
            crank_acceleration: t1dd,
            coupler_angle_right: p.right.coupler().value,
            rocker_angle_right: p.right.rocker.value,
            coupler_angle_left: p.left.coupler().value,
            rocker_angle_left: p.left.rocker.value,
            flap_angle_right: p.flap_right.value,
            flap_angle_left: p.flap_left.value,
            lift: wings[0].lift + wings[1].lift,
            thrust: wings[0].thrust + wings[1].thrust,
            lift_right: wings[0].lift,
            lift_left: wings[1].lift,
            thrust_right: wings[0].thrust,
            thrust_left: wings[1].thrust,
            load,
            crank_power: load.total * t1d,
            aero_power: wings[0].power + wings[1].power,
            kinetic_energy: 0.5 * d_total * t1d * t1d,
            potential_energy: fz.reflected.potential + fz.springs[0].energy + fz.springs[1].energy,
        }
    }

    /// Everything for the torque-driven crank (solves t1dd first). Where the acceleration
    /// sits on a stall jump, the loads are the Filippov blend of both sides, so that the load
    /// torque equals `crank_torque` and every output is continuous along a sliding motion.
    pub fn snapshot_torque_driven(
        &self,
        t1: f64,
        t1d: f64,
        crank_torque: f64,
    ) -> Result<Snapshot, ModelError> {
        Ok(self.snapshot_solved(t1, t1d, self.solve_acceleration(t1, t1d, crank_torque)?))
    }

    /// What the FMU reports: the snapshot with the crank acceleration solved on the strip
    /// coefficients, torque-driven under `Some(crank_torque)` or at the prescribed speed
    /// t1d under `None`, and the rates of [`Self::rates_torque_driven`] /
    /// [`Self::rates_prescribed`]. The snapshot's air power, load torque and crank power are
    /// the rates' (equal to the full strip model's to rounding, tests/fast_path.rs), so that
    /// the outputs equal the state derivatives bit for bit.
    pub fn snapshot_one_pass(
        &self,
        t1: f64,
        t1d: f64,
        crank_torque: Option<f64>,
    ) -> Result<(Snapshot, Rates), ModelError> {
        let Some(torque) = crank_torque else {
            return Ok(self.prescribed_snapshot(t1, t1d));
        };
        check_finite(t1, t1d, torque)?;
        with_scratch(|scratch| {
            let fz = self.prepared(t1, t1d, scratch);
            let cos_phi = Self::flap_cosines(&fz);
            let (rates, acc) = match self.reused(t1, t1d, torque, scratch) {
                Some(reused) => reused,
                None => self.rates_on(&fz, t1, t1d, torque, scratch)?,
            };
            let forces = acc.at(
                |a| scratch.strips.forces(a, cos_phi),
                |lo, hi, w| {
                    let l = |x: f64, y: f64| x + w * (y - x);
                    [0, 1].map(|i| (l(lo[i].0, hi[i].0), l(lo[i].1, hi[i].1)))
                },
            );
            Ok((self.snapshot_from(&fz, t1, t1d, &rates, forces), rates))
        })
    }

    /// [`Self::snapshot_one_pass`] at the prescribed crank speed `t1d` (t1dd = 0), which
    /// cannot fail: [`Self::snapshot`] at t1dd = 0 with one strip pass, to rounding.
    pub fn snapshot_prescribed(&self, t1: f64, t1d: f64) -> Snapshot {
        self.prescribed_snapshot(t1, t1d).0
    }

    /// The snapshot and rates at the prescribed crank speed `t1d`.
    fn prescribed_snapshot(&self, t1: f64, t1d: f64) -> (Snapshot, Rates) {
        with_scratch(|scratch| {
            let fz = self.prepared(t1, t1d, scratch);
            let cos_phi = Self::flap_cosines(&fz);
            let kept = scratch.solved_at(self.solve_key(t1, t1d, None));
            let (rates, forces) = match kept.and_then(|s| s.rates) {
                Some(rates) => (rates, scratch.strips.forces(0.0, cos_phi)),
                None => {
                    // The sums and the forces in one pass (the constant-speed cycle's case).
                    let (sums, forces) = scratch.strips.sums_forces(0.0, cos_phi);
                    (self.prescribed_from(&fz, t1, t1d, sums, scratch), forces)
                }
            };
            (self.snapshot_from(&fz, t1, t1d, &rates, forces), rates)
        })
    }

    /// cos(phi) of both wings, by which the section lift enters the vertical lift.
    fn flap_cosines(fz: &Frozen) -> [f64; 2] {
        [
            libm::cos(fz.pose.flap_right.value),
            libm::cos(fz.pose.flap_left.value),
        ]
    }

    /// The snapshot at (t1, t1d) from the rates and both wings' (lift, thrust) [N]; the load
    /// torque's aerodynamic part is -Q_aero of the rates, so that it balances the motor torque
    /// also on a stall jump.
    fn snapshot_from(
        &self,
        fz: &Frozen,
        t1: f64,
        t1d: f64,
        r: &Rates,
        forces: [(f64, f64); 2],
    ) -> Snapshot {
        let a = r.crank_acceleration;
        let p = &fz.pose;
        let rf = &fz.reflected;
        let d_total = rf.d + self.params.drive.inertia;
        let inertia = d_total * a + rf.c * t1d * t1d;
        let (gravity, aero) = (rf.g, -r.aero_torque);
        let spring = -fz.spring_torque();
        let total = inertia + gravity + aero + spring;
        let [(lift_right, thrust_right), (lift_left, thrust_left)] = forces;
        Snapshot {
            crank_angle: t1,
            crank_speed: t1d,
            crank_acceleration: a,
            coupler_angle_right: p.right.coupler().value,
            rocker_angle_right: p.right.rocker.value,
            coupler_angle_left: p.left.coupler().value,
            rocker_angle_left: p.left.rocker.value,
            flap_angle_right: p.flap_right.value,
            flap_angle_left: p.flap_left.value,
            lift: lift_right + lift_left,
            thrust: thrust_right + thrust_left,
            lift_right,
            lift_left,
            thrust_right,
            thrust_left,
            load: LoadTorque {
                inertia,
                gravity,
                aero,
                spring,
                total,
            },
            crank_power: total * t1d,
            aero_power: r.aero_power,
            kinetic_energy: 0.5 * d_total * t1d * t1d,
            potential_energy: rf.potential + fz.springs[0].energy + fz.springs[1].energy,
        }
    }

    fn snapshot_solved(&self, t1: f64, t1d: f64, acc: Acceleration) -> Snapshot {
        acc.at(|a| self.snapshot(t1, t1d, a), |lo, hi, w| lo.blend(hi, w))
    }

    /// Kinematics, reflected inertia and springs at t1, for analyses and tests.
    pub fn pose(&self, t1: f64) -> (Pose, Reflected, [SpringState; 2]) {
        let fz = self.frozen(t1);
        (fz.pose, fz.reflected, fz.springs)
    }

    /// Loads on both wings at (t1, t1d, t1dd).
    pub fn wings(&self, t1: f64, t1d: f64, t1dd: f64) -> [WingLoads; 2] {
        self.wing_loads(&self.frozen(t1), t1, t1d, t1dd)
    }

    /// The stall state of the torque-driven crank at (t1, t1d) under `crank_torque` [N m], for
    /// analyses of the discontinuities the integrator meets: the stalled strips of each wing
    /// at the solved acceleration, or `None` where the acceleration sits on a strip's stall
    /// jump (a Filippov sliding motion, where the count is that of neither side).
    pub fn stall_state(
        &self,
        t1: f64,
        t1d: f64,
        crank_torque: f64,
    ) -> Result<Option<[u32; 2]>, ModelError> {
        Ok(match self.solve_acceleration(t1, t1d, crank_torque)? {
            Acceleration::Root(a) => {
                let w = self.wings(t1, t1d, a);
                Some([w[0].stalled_strips, w[1].stalled_strips])
            }
            Acceleration::Jump { .. } => None,
        })
    }
}
