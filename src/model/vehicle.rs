//! The assembled vehicle: kinematics, inertia, springs and aerodynamics of both wings.

use std::cell::{Cell, RefCell};
use std::sync::atomic::{AtomicU64, Ordering};

use super::aero::{StripBlocks, StripModel, StripSums, WingLoads, WingMotion};
use super::dynamics::{LinkInertia, Reflected};
use super::error::{ModelError, ParamError};
use super::kinematics::{Linkage, Pose};
use super::params::Params;
use super::spring::{wing_springs, SpringState};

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

/// The vehicle with its parameters validated and the derived constants precomputed.
#[derive(Debug, Clone)]
pub struct Vehicle {
    /// Tells this vehicle's last solve in the per-thread scratch from another's (a clone
    /// shares it: same parameters, same results).
    id: u64,
    params: Params,
    linkage: Linkage,
    inertia: LinkInertia,
    aero: StripModel,
}

/// Load terms that do not depend on the crank acceleration.
struct Frozen {
    pose: Pose,
    reflected: Reflected,
    springs: [SpringState; 2],
}

impl Frozen {
    /// Q_spring: the generalised torque of both wings' springs on t1 [N m].
    fn spring_torque(&self) -> f64 {
        self.springs[0].torque + self.springs[1].torque
    }
}

/// A solved crank acceleration.
#[derive(Debug, Clone, Copy, PartialEq)]
enum Acceleration {
    /// The residual vanishes here.
    Root(f64),
    /// The residual jumps across zero between `lo` and `hi` (1e-12 apart).
    Jump {
        /// Below the jump (negative residual).
        lo: f64,
        /// Above the jump (positive residual).
        hi: f64,
        /// Weight of the `hi` side that zeroes the blended residual.
        weight_hi: f64,
    },
}

impl Acceleration {
    fn value(self) -> f64 {
        match self {
            Acceleration::Root(a) => a,
            Acceleration::Jump { lo, hi, weight_hi } => lo + weight_hi * (hi - lo),
        }
    }
}

/// Strip coefficients and stall breakpoints of one evaluation, kept per thread so that an
/// evaluation allocates nothing once the buffers have grown to the strip count.
#[derive(Default)]
struct Scratch {
    strips: StripBlocks,
    breaks: Vec<f64>,
    /// Where `strips` were computed and what was solved on them: the outputs read right
    /// after a step are at the state of its last evaluation, and reuse it.
    solved: Option<(SolveKey, Solved)>,
}

/// The inputs of one evaluation, bit for bit: vehicle, t1, t1d and the crank torque (`None`
/// at prescribed speed).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
struct SolveKey {
    vehicle: u64,
    t1: u64,
    t1d: u64,
    torque: Option<u64>,
}

impl SolveKey {
    fn new(vehicle: u64, t1: f64, t1d: f64, torque: Option<f64>) -> Self {
        Self {
            vehicle,
            t1: t1.to_bits(),
            t1d: t1d.to_bits(),
            torque: torque.map(f64::to_bits),
        }
    }
}

/// The result of one evaluation on the strips of [`Scratch`].
#[derive(Debug, Clone, Copy)]
struct Solved {
    rates: Rates,
    acceleration: Acceleration,
}

/// Source of [`Vehicle`] ids.
static NEXT_VEHICLE_ID: AtomicU64 = AtomicU64::new(0);

thread_local! {
    static SCRATCH: RefCell<Scratch> = RefCell::new(Scratch::default());
}

/// Runs `f` with this thread's scratch buffers (fresh ones if they are in use already).
fn with_scratch<T>(f: impl FnOnce(&mut Scratch) -> T) -> T {
    SCRATCH.with(|s| match s.try_borrow_mut() {
        Ok(mut s) => f(&mut s),
        Err(_) => f(&mut Scratch::default()),
    })
}

/// What the state derivatives need at one instant.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Rates {
    /// Crank acceleration [rad/s^2] (0 at prescribed speed).
    pub crank_acceleration: f64,
    /// Load torque at the crank [N m] (the motor torque when torque-driven).
    pub load_torque: f64,
    /// Power delivered to the air [W].
    pub aero_power: f64,
    /// The aerodynamic flap moments reflected to the crank, Q_aero [N m] (the Filippov
    /// blend on a stall jump).
    pub aero_torque: f64,
}

/// The inputs of the acceleration solve must be finite.
fn check_finite(t1: f64, t1d: f64, crank_torque: f64) -> Result<(), ModelError> {
    for (what, value) in [
        ("crank angle", t1),
        ("crank speed", t1d),
        ("crank torque", crank_torque),
    ] {
        if !value.is_finite() {
            return Err(ModelError::NonFinite { what, value });
        }
    }
    Ok(())
}

/// Most residual evaluations when solving for the crank acceleration.
const MAX_ACCEL_EVALUATIONS: usize = 200;

impl Vehicle {
    /// Validates the parameters and precomputes the derived constants.
    pub fn new(params: Params) -> Result<Self, ParamError> {
        params.validate()?;
        Ok(Self {
            id: NEXT_VEHICLE_ID.fetch_add(1, Ordering::Relaxed),
            linkage: Linkage::new(&params.geometry),
            inertia: LinkInertia::new(&params),
            aero: StripModel::new(&params),
            params,
        })
    }

    /// The parameters.
    pub fn params(&self) -> &Params {
        &self.params
    }

    /// Both four-bar loops and the resolved wing mount.
    pub fn linkage(&self) -> &Linkage {
        &self.linkage
    }

    /// The strip model with its derived constants.
    pub fn strip_model(&self) -> &StripModel {
        &self.aero
    }

    fn frozen(&self, t1: f64) -> Frozen {
        let pose = self.linkage.pose(t1);
        let reflected = self.inertia.reflected(&self.linkage, t1, &pose);
        let springs = wing_springs(&self.params, &self.linkage, &pose);
        Frozen {
            pose,
            reflected,
            springs,
        }
    }

    /// Motion of both wings at (t1, t1d, t1dd).
    fn wing_motions(pose: &Pose, t1: f64, t1d: f64, t1dd: f64) -> [WingMotion; 2] {
        [pose.flap_right, pose.flap_left].map(|phi| WingMotion {
            flap: phi.value,
            flap_rate: phi.d1 * t1d,
            flap_acceleration: phi.d1 * t1dd + phi.d2 * t1d * t1d,
            crank_angle: t1,
            crank_speed: t1d,
            crank_acceleration: t1dd,
            flap_gain: phi.d1,
        })
    }

    fn wing_loads(&self, fz: &Frozen, t1: f64, t1d: f64, t1dd: f64) -> [WingLoads; 2] {
        Self::wing_motions(&fz.pose, t1, t1d, t1dd).map(|m| self.aero.wing(&m))
    }

    fn load_torque(&self, fz: &Frozen, wings: &[WingLoads; 2], t1d: f64, t1dd: f64) -> LoadTorque {
        let r = &fz.reflected;
        let q_aero = wings[0].flap_moment * fz.pose.flap_right.d1
            + wings[1].flap_moment * fz.pose.flap_left.d1;
        let q_spring = fz.spring_torque();
        let inertia = (r.d + self.params.drive.inertia) * t1dd + r.c * t1d * t1d;
        let (gravity, aero, spring) = (r.g, -q_aero, -q_spring);
        LoadTorque {
            inertia,
            gravity,
            aero,
            spring,
            total: inertia + gravity + aero + spring,
        }
    }

    /// Crank acceleration t1dd [rad/s^2] of the torque-driven crank at (t1, t1d) under the
    /// motor torque `crank_torque` [N m], solved consistently with the aerodynamic loads
    /// (apparent mass and alphadot depend on t1dd).
    ///
    /// The residual r(a) = M_load(a) - M_crank is nearly affine and increasing in a (link,
    /// drive and apparent mass), but jumps where a strip's stall state flips with a. Secant
    /// steps find the root where r is continuous; otherwise an Illinois bracket closes on the
    /// jump and returns the acceleration at which r changes sign (to 1e-12 relative).
    pub fn crank_acceleration(
        &self,
        t1: f64,
        t1d: f64,
        crank_torque: f64,
    ) -> Result<f64, ModelError> {
        self.solve_acceleration(t1, t1d, crank_torque)
            .map(|s| s.value())
    }

    /// The crank acceleration, with the stall jump it sits on if any.
    fn solve_acceleration(
        &self,
        t1: f64,
        t1d: f64,
        crank_torque: f64,
    ) -> Result<Acceleration, ModelError> {
        check_finite(t1, t1d, crank_torque)?;
        let fz = self.frozen(t1);
        self.solve_full(&fz, t1, t1d, crank_torque)
    }

    /// The state derivatives' terms of the torque-driven crank at (t1, t1d) under
    /// `crank_torque` [N m], with one strip pass: the crank acceleration of
    /// [`Self::crank_acceleration`] and the air power of [`Self::snapshot_torque_driven`]
    /// (the Filippov blend on a stall jump), to rounding.
    pub fn rates_torque_driven(
        &self,
        t1: f64,
        t1d: f64,
        crank_torque: f64,
    ) -> Result<Rates, ModelError> {
        check_finite(t1, t1d, crank_torque)?;
        let fz = self.frozen(t1);
        with_scratch(|scratch| self.rates_on(&fz, t1, t1d, crank_torque, scratch)).map(|(r, _)| r)
    }

    /// [`Self::rates_torque_driven`] on the frozen terms, with the solved acceleration; leaves
    /// the strip coefficients in `scratch.strips`.
    fn rates_on(
        &self,
        fz: &Frozen,
        t1: f64,
        t1d: f64,
        crank_torque: f64,
        scratch: &mut Scratch,
    ) -> Result<(Rates, Acceleration), ModelError> {
        let acc = self.solve_on(fz, t1, t1d, crank_torque, scratch)?;
        let sums = |a: f64| scratch.strips.sums(a);
        let at = match acc {
            Acceleration::Root(a) => sums(a),
            Acceleration::Jump { lo, hi, weight_hi } => {
                let (s_lo, s_hi) = (sums(lo), sums(hi));
                let l = |x: f64, y: f64| x + weight_hi * (y - x);
                StripSums {
                    torque: l(s_lo.torque, s_hi.torque),
                    power: l(s_lo.power, s_hi.power),
                }
            }
        };
        let rates = Rates {
            crank_acceleration: acc.value(),
            load_torque: crank_torque,
            aero_power: at.power,
            aero_torque: at.torque,
        };
        scratch.solved = Some((
            SolveKey::new(self.id, t1, t1d, Some(crank_torque)),
            Solved {
                rates,
                acceleration: acc,
            },
        ));
        Ok((rates, acc))
    }

    /// The rates and acceleration of the last evaluation on `scratch` if it was at exactly
    /// these inputs (its strip coefficients are still in `scratch.strips`).
    fn reuse(&self, scratch: &Scratch, t1: f64, t1d: f64, torque: Option<f64>) -> Option<Solved> {
        let key = SolveKey::new(self.id, t1, t1d, torque);
        match scratch.solved {
            Some((k, solved)) if k == key => Some(solved),
            _ => None,
        }
    }

    /// The load torque and air power of the crank turning at the constant speed `t1d`
    /// (what [`Self::snapshot`] gives at t1dd = 0, to rounding), with one strip pass.
    pub fn rates_prescribed(&self, t1: f64, t1d: f64) -> Rates {
        let fz = self.frozen(t1);
        with_scratch(|scratch| self.prescribed_on(&fz, t1, t1d, scratch))
    }

    /// [`Self::rates_prescribed`] on the frozen terms; leaves the strip coefficients in
    /// `scratch.strips`.
    fn prescribed_on(&self, fz: &Frozen, t1: f64, t1d: f64, scratch: &mut Scratch) -> Rates {
        self.fill_coefficients(fz, t1, t1d, scratch);
        let sums = scratch.strips.sums(0.0);
        let r = &fz.reflected;
        let q_spring = fz.spring_torque();
        let rates = Rates {
            crank_acceleration: 0.0,
            load_torque: r.c * t1d * t1d + r.g + -sums.torque + -q_spring,
            aero_power: sums.power,
            aero_torque: sums.torque,
        };
        scratch.solved = Some((
            SolveKey::new(self.id, t1, t1d, None),
            Solved {
                rates,
                acceleration: Acceleration::Root(0.0),
            },
        ));
        rates
    }

    /// Fills `scratch.strips` with both wings' strip coefficients at (t1, t1d).
    fn fill_coefficients(&self, fz: &Frozen, t1: f64, t1d: f64, scratch: &mut Scratch) {
        scratch.solved = None;
        let motions = Self::wing_motions(&fz.pose, t1, t1d, 0.0);
        scratch.strips.build(&self.aero, &motions);
    }

    /// The load-torque residual at crank acceleration `a` from the folded strip coefficients.
    fn residual_at(&self, fz: &Frozen, strips: &StripBlocks, t1d: f64, torque: f64, a: f64) -> f64 {
        let r = &fz.reflected;
        let q_aero = strips.torque(a);
        let q_spring = fz.spring_torque();
        let inertia = (r.d + self.params.drive.inertia) * a + r.c * t1d * t1d;
        inertia + r.g + -q_aero + -q_spring - torque
    }

    /// [`Self::solve_acceleration`] on the frozen terms, with the strip buffers of `scratch`.
    fn solve_on(
        &self,
        fz: &Frozen,
        t1: f64,
        t1d: f64,
        crank_torque: f64,
        scratch: &mut Scratch,
    ) -> Result<Acceleration, ModelError> {
        self.fill_coefficients(fz, t1, t1d, scratch);
        let Scratch { strips, breaks, .. } = scratch;
        let strips: &StripBlocks = strips;
        solve_residual(
            |a| self.residual_at(fz, strips, t1d, crank_torque, a),
            |out| strips.breakpoints(out),
            t1d,
            crank_torque,
            breaks,
        )
    }

    /// [`Self::solve_acceleration`] with the residual evaluated by the full strip model
    /// (the reference the coefficient path is tested against).
    fn solve_full(
        &self,
        fz: &Frozen,
        t1: f64,
        t1d: f64,
        crank_torque: f64,
    ) -> Result<Acceleration, ModelError> {
        // Everything but the acceleration-dependent rates is computed once.
        let frames = Self::wing_motions(&fz.pose, t1, t1d, 0.0).map(|m| self.aero.wing_frame(&m));
        let residual = |a: f64| {
            let wings = [
                self.aero.wing_loads(&frames[0], a),
                self.aero.wing_loads(&frames[1], a),
            ];
            self.load_torque(fz, &wings, t1d, a).total - crank_torque
        };
        let breakpoints = |out: &mut Vec<f64>| {
            for f in &frames {
                self.aero.stall_breakpoints(f, out);
            }
        };
        solve_residual(residual, breakpoints, t1d, crank_torque, &mut Vec::new())
    }
}

/// Solves r(a) = 0 for the crank acceleration a; see [`Vehicle::crank_acceleration`].
/// `breakpoints` appends the accelerations at which a strip's stall flag flips; `breaks` is
/// the buffer they go to.
fn solve_residual(
    residual: impl Fn(f64) -> f64,
    breakpoints: impl FnOnce(&mut Vec<f64>),
    t1d: f64,
    crank_torque: f64,
    breaks: &mut Vec<f64>,
) -> Result<Acceleration, ModelError> {
    {
        let evaluations = Cell::new(0usize);
        let residual = |a: f64| {
            evaluations.set(evaluations.get() + 1);
            residual(a)
        };
        let not_converged = |last_change: f64| ModelError::AccelerationNotConverged {
            iterations: evaluations.get(),
            last_change,
        };
        let tol = |a: f64| 1e-12 * (1.0 + a.abs());
        let (mut a0, mut r0) = (0.0, residual(0.0));
        if r0 == 0.0 {
            return Ok(Acceleration::Root(0.0));
        }
        let r_scale = 1.0 + crank_torque.abs() + (r0 + crank_torque).abs();
        let scale = 1.0 + t1d * t1d;
        let (mut a1, mut r1) = (scale, residual(scale));
        let mut change = f64::INFINITY;
        // Secant phase: where r is smooth and nearly affine this converges in a few steps.
        // Two steps in a row that do not cut |r| by 4 mean a stall jump near the root: on to
        // the bracket (which alone decides a jump).
        let mut slow = 0;
        for _ in 0..8 {
            let slope = (r1 - r0) / (a1 - a0);
            if !(slope.is_finite() && slope > 0.0) {
                break;
            }
            let a2 = a1 - r1 / slope;
            if !a2.is_finite() {
                break;
            }
            change = (a2 - a1).abs();
            (a0, r0) = (a1, r1);
            a1 = a2;
            r1 = residual(a1);
            if r1.abs() <= 1e-13 * r_scale {
                return Ok(Acceleration::Root(a1));
            }
            slow = if r1.abs() > 0.25 * r0.abs() {
                slow + 1
            } else {
                0
            };
            if slow == 2 {
                break;
            }
        }
        // Bracketing phase: expand around the last two points until r changes sign.
        let (mut lo, mut r_lo, mut hi, mut r_hi) = if r0 < r1 {
            (a0, r0, a1, r1)
        } else {
            (a1, r1, a0, r0)
        };
        let mut step = (hi - lo).abs().max(scale);
        while !(r_lo < 0.0 && r_hi > 0.0) {
            if evaluations.get() > MAX_ACCEL_EVALUATIONS || !step.is_finite() {
                return Err(not_converged(change));
            }
            if r_lo >= 0.0 {
                (hi, r_hi) = (lo, r_lo);
                lo -= step;
                r_lo = residual(lo);
            } else {
                (lo, r_lo) = (hi, r_hi);
                hi += step;
                r_hi = residual(hi);
            }
            step *= 2.0;
        }
        // r is smooth between the accelerations at which a strip's stall flag flips. Halve
        // the set of those inside the bracket until none is left, or one holds the sign
        // change as a jump.
        // Only those inside the bracket matter (it only shrinks): drop the rest before sorting.
        breaks.clear();
        breakpoints(breaks);
        breaks.retain(|&b| b > lo && b < hi);
        breaks.sort_unstable_by(f64::total_cmp);
        let breaks: &[f64] = breaks;
        let jump_at = |lo: f64, hi: f64, r_lo: f64, r_hi: f64| Acceleration::Jump {
            lo,
            hi,
            weight_hi: (r_lo / (r_lo - r_hi)).clamp(0.0, 1.0),
        };
        let jump = |lo: f64, hi: f64| jump_at(lo, hi, residual(lo), residual(hi));
        loop {
            if evaluations.get() > MAX_ACCEL_EVALUATIONS {
                return Err(not_converged(hi - lo));
            }
            let first = breaks.partition_point(|&b| b <= lo);
            let end = breaks.partition_point(|&b| b < hi);
            if first >= end {
                break;
            }
            let b = breaks[(first + end) / 2];
            let (bl, bh) = ((b - 0.5 * tol(b)).max(lo), (b + 0.5 * tol(b)).min(hi));
            let (rl, rh) = (residual(bl), residual(bh));
            if rl < 0.0 && rh > 0.0 {
                // The residuals at both sides were just evaluated.
                return Ok(jump_at(bl, bh, rl, rh));
            } else if rh <= 0.0 {
                (lo, r_lo) = (bh, rh);
            } else {
                (hi, r_hi) = (bl, rl);
            }
        }
        // Illinois (modified regula falsi) on the smooth bracket.
        let mut side = 0i8;
        while hi - lo > tol(lo.abs().max(hi.abs())) {
            if evaluations.get() > MAX_ACCEL_EVALUATIONS {
                return Err(not_converged(hi - lo));
            }
            let mut a = (lo * r_hi - hi * r_lo) / (r_hi - r_lo);
            if !(a > lo && a < hi) {
                a = 0.5 * (lo + hi);
            }
            let r = residual(a);
            if r.abs() <= 1e-13 * r_scale {
                return Ok(Acceleration::Root(a));
            }
            if r < 0.0 {
                (lo, r_lo) = (a, r);
                if side == -1 {
                    r_hi *= 0.5;
                }
                side = -1;
            } else {
                (hi, r_hi) = (a, r);
                if side == 1 {
                    r_lo *= 0.5;
                }
                side = 1;
            }
        }
        // A jump the breakpoints missed by rounding: still the Filippov solution.
        Ok(jump(lo, hi))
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
            coupler_angle_right: p.right.coupler.value,
            rocker_angle_right: p.right.rocker.value,
            coupler_angle_left: p.left.coupler.value,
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
        if let Some(torque) = crank_torque {
            check_finite(t1, t1d, torque)?;
        }
        let fz = self.frozen(t1);
        let cos_phi = [
            fz.pose.flap_right.value.cos(),
            fz.pose.flap_left.value.cos(),
        ];
        with_scratch(|scratch| {
            let reused = self.reuse(scratch, t1, t1d, crank_torque);
            let (rates, forces) = match crank_torque {
                Some(torque) => {
                    let (r, acc) = match reused {
                        Some(s) => (s.rates, s.acceleration),
                        None => self.rates_on(&fz, t1, t1d, torque, scratch)?,
                    };
                    let forces = |a: f64| scratch.strips.forces(a, cos_phi);
                    let f = match acc {
                        Acceleration::Root(a) => forces(a),
                        Acceleration::Jump { lo, hi, weight_hi } => {
                            let (f_lo, f_hi) = (forces(lo), forces(hi));
                            let l = |x: f64, y: f64| x + weight_hi * (y - x);
                            [0, 1].map(|w| (l(f_lo[w].0, f_hi[w].0), l(f_lo[w].1, f_hi[w].1)))
                        }
                    };
                    (r, f)
                }
                None => {
                    let r = match reused {
                        Some(s) => s.rates,
                        None => self.prescribed_on(&fz, t1, t1d, scratch),
                    };
                    (r, scratch.strips.forces(0.0, cos_phi))
                }
            };
            Ok((self.snapshot_from(&fz, t1, t1d, &rates, forces), rates))
        })
    }

    /// [`Self::snapshot_one_pass`] at the prescribed crank speed `t1d` (t1dd = 0), which
    /// cannot fail: [`Self::snapshot`] at t1dd = 0 with one strip pass, to rounding.
    pub fn snapshot_prescribed(&self, t1: f64, t1d: f64) -> Snapshot {
        let fz = self.frozen(t1);
        let cos_phi = [
            fz.pose.flap_right.value.cos(),
            fz.pose.flap_left.value.cos(),
        ];
        with_scratch(|scratch| {
            let rates = match self.reuse(scratch, t1, t1d, None) {
                Some(s) => s.rates,
                None => self.prescribed_on(&fz, t1, t1d, scratch),
            };
            let forces = scratch.strips.forces(0.0, cos_phi);
            self.snapshot_from(&fz, t1, t1d, &rates, forces)
        })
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
            coupler_angle_right: p.right.coupler.value,
            rocker_angle_right: p.right.rocker.value,
            coupler_angle_left: p.left.coupler.value,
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
        match acc {
            Acceleration::Root(a) => self.snapshot(t1, t1d, a),
            Acceleration::Jump { lo, hi, weight_hi } => self
                .snapshot(t1, t1d, lo)
                .blend(&self.snapshot(t1, t1d, hi), weight_hi),
        }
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
}
