//! The assembled vehicle: kinematics, inertia, springs and aerodynamics of both wings.
//!
//! - this module: [`Vehicle`], the frozen (acceleration-independent) terms, the state
//!   derivatives' [`Rates`];
//! - `snapshot`: [`Snapshot`] and [`LoadTorque`], everything the model reports at an instant;
//! - `solve`: the crank-acceleration solve across stall jumps (Filippov blend);
//! - `scratch`: the per-thread strip buffers and the last evaluation's solve.

use std::sync::atomic::Ordering;

use super::aero::{StripBlocks, StripModel, StripSums, WingLoads, WingMotion};
use super::dynamics::{LinkInertia, Reflected};
use super::error::{ModelError, ParamError};
use super::kinematics::{Linkage, Pose};
use super::params::Params;
use super::spring::{wing_springs, SpringState};

mod held;
mod scratch;
mod snapshot;
mod solve;
mod spanwise;

pub use held::{HeldRates, Hints, Limit, StallMode};
use scratch::{with_scratch, Scratch, SolveKey, Solved, NEXT_VEHICLE_ID};
pub use snapshot::{LoadTorque, Snapshot};
use solve::{solve_residual, Acceleration};
pub use spanwise::Spanwise;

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
#[derive(Debug, Clone, Copy, Default)]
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
        let mut fz = Frozen::default();
        self.frozen_into(t1, &mut fz);
        fz
    }

    /// The frozen terms at t1, written into `fz` (in place: a Frozen is ~400 bytes, and
    /// [`Self::prepare`] keeps it in the scratch, where a copy is measurable).
    fn frozen_into(&self, t1: f64, fz: &mut Frozen) {
        fz.pose = self.linkage.pose(t1);
        fz.reflected = self.inertia.reflected(&self.linkage, &fz.pose);
        fz.springs = wing_springs(&self.params, &self.linkage, &fz.pose);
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
        with_scratch(|scratch| {
            let fz = self.prepared(t1, t1d, scratch);
            self.rates_on(&fz, t1, t1d, crank_torque, scratch)
        })
        .map(|(r, _)| r)
    }

    /// [`Self::rates_torque_driven`] on the terms [`Self::prepared`] at (t1, t1d), with the
    /// solved acceleration.
    fn rates_on(
        &self,
        fz: &Frozen,
        t1: f64,
        t1d: f64,
        crank_torque: f64,
        scratch: &mut Scratch,
    ) -> Result<(Rates, Acceleration), ModelError> {
        let acc = self.solve_on(fz, t1d, crank_torque, scratch)?;
        let rates = Self::solved_rates(&scratch.strips, acc, crank_torque);
        let solved = Solved {
            rates: Some(rates),
            acceleration: acc,
        };
        scratch.remember(self.solve_key(t1, t1d, Some(crank_torque)), solved);
        Ok((rates, acc))
    }

    /// The last evaluation's solve if it was at exactly (t1, t1d) under `crank_torque`, with
    /// its rates (computed from the kept solve where only that was kept): what
    /// [`Self::rates_on`] would give, bit for bit, without the strips' build.
    fn reused(
        &self,
        t1: f64,
        t1d: f64,
        crank_torque: f64,
        scratch: &mut Scratch,
    ) -> Option<(Rates, Acceleration)> {
        let key = self.solve_key(t1, t1d, Some(crank_torque));
        let s = scratch.solved_at(key)?;
        let rates = s.rates.unwrap_or_else(|| {
            let rates = Self::solved_rates(&scratch.strips, s.acceleration, crank_torque);
            let solved = Solved {
                rates: Some(rates),
                acceleration: s.acceleration,
            };
            scratch.remember(key, solved);
            rates
        });
        Some((rates, s.acceleration))
    }

    /// The rates of the solved acceleration `acc` on `strips` under the motor torque `u`
    /// (the Filippov blend on a jump).
    fn solved_rates(strips: &StripBlocks, acc: Acceleration, u: f64) -> Rates {
        let at = acc.at(
            |a| strips.sums(a),
            |lo, hi, w| {
                let l = |x: f64, y: f64| x + w * (y - x);
                StripSums {
                    torque: l(lo.torque, hi.torque),
                    power: l(lo.power, hi.power),
                }
            },
        );
        Rates {
            crank_acceleration: acc.value(),
            load_torque: u,
            aero_power: at.power,
            aero_torque: at.torque,
        }
    }

    /// The key of an evaluation of this vehicle at (t1, t1d), under `torque` or at
    /// prescribed speed (`None`).
    fn solve_key(&self, t1: f64, t1d: f64, torque: Option<f64>) -> SolveKey {
        SolveKey::new(self.id, t1, t1d, torque)
    }

    /// The load torque and air power of the crank turning at the constant speed `t1d`
    /// (what [`Self::snapshot`] gives at t1dd = 0, to rounding), with one strip pass.
    pub fn rates_prescribed(&self, t1: f64, t1d: f64) -> Rates {
        with_scratch(|scratch| {
            let fz = self.prepared(t1, t1d, scratch);
            self.prescribed_on(&fz, t1, t1d, scratch)
        })
    }

    /// [`Self::rates_prescribed`] on the terms [`Self::prepared`] at (t1, t1d).
    fn prescribed_on(&self, fz: &Frozen, t1: f64, t1d: f64, scratch: &mut Scratch) -> Rates {
        let sums = scratch.strips.sums(0.0);
        self.prescribed_from(fz, t1, t1d, sums, scratch)
    }

    /// The rates at prescribed speed from the strip sums at t1dd = 0 (remembered as the solve
    /// at (t1, t1d)).
    fn prescribed_from(
        &self,
        fz: &Frozen,
        t1: f64,
        t1d: f64,
        sums: StripSums,
        scratch: &mut Scratch,
    ) -> Rates {
        let r = &fz.reflected;
        let q_spring = fz.spring_torque();
        let rates = Rates {
            crank_acceleration: 0.0,
            load_torque: r.c * t1d * t1d + r.g + -sums.torque + -q_spring,
            aero_power: sums.power,
            aero_torque: sums.torque,
        };
        let solved = Solved {
            rates: Some(rates),
            acceleration: Acceleration::Root(0.0),
        };
        scratch.remember(self.solve_key(t1, t1d, None), solved);
        rates
    }

    /// Makes `scratch.strips` hold both wings' strip coefficients at (t1, t1d) and
    /// `scratch.built` the frozen terms at t1: both kept from the last build if it was at
    /// exactly this point (where a step ended, the outputs and the next step's first
    /// evaluation under a new motor torque are), else computed.
    fn prepare(&self, t1: f64, t1d: f64, scratch: &mut Scratch) {
        let key = self.solve_key(t1, t1d, None);
        if scratch.is_built_at(key) {
            return;
        }
        let fz = scratch.built_mut(key);
        self.frozen_into(t1, fz);
        let motions = Self::wing_motions(&fz.pose, t1, t1d, 0.0);
        // e(t1) = (cos t1, sin t1), by the same sin_cos the build would call.
        let e1 = fz.pose.crank_dir;
        scratch.strips.build(&self.aero, &motions, (e1.y, e1.x));
    }

    /// [`Self::prepare`], with a copy of the frozen terms.
    fn prepared(&self, t1: f64, t1d: f64, scratch: &mut Scratch) -> Frozen {
        self.prepare(t1, t1d, scratch);
        scratch.built.1
    }

    /// The load-torque residual at crank acceleration `a` from the folded strip coefficients.
    fn residual_at(&self, fz: &Frozen, strips: &StripBlocks, t1d: f64, torque: f64, a: f64) -> f64 {
        self.residual_from(fz, t1d, torque, a, strips.torque(a))
    }

    /// The load-torque residual at crank acceleration `a` with Q_aero = `q_aero` [N m].
    fn residual_from(&self, fz: &Frozen, t1d: f64, torque: f64, a: f64, q_aero: f64) -> f64 {
        let r = &fz.reflected;
        let q_spring = fz.spring_torque();
        let inertia = (r.d + self.params.drive.inertia) * a + r.c * t1d * t1d;
        inertia + r.g + -q_aero + -q_spring - torque
    }

    /// [`Self::solve_acceleration`] on the terms [`Self::prepared`] at (t1, t1d).
    fn solve_on(
        &self,
        fz: &Frozen,
        t1d: f64,
        crank_torque: f64,
        scratch: &mut Scratch,
    ) -> Result<Acceleration, ModelError> {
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
