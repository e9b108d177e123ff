//! The co-simulation step of the vehicle: Dormand-Prince with each strip's stall state held
//! within a step and its switches located (`integrate_hybrid`), so that the error control
//! sees a smooth right-hand side instead of the jumps of the stall flips.
//!
//! The stall state at the end of a step is kept, keyed by the end point bit for bit, so the
//! next step starts from it without a solve; a step from anywhere else asks the vehicle for
//! the stall state there. Both give the same start, bit for bit, so results do not depend on
//! what was kept (replays from saved FMU states are exact).

use std::cell::Cell;

use flapping_wing::model::{StallMode, Vehicle};
use flapping_wing::solver::{integrate_hybrid, Held, Hybrid, Options, SolverError};

use crate::{VehicleFmu, VehicleStates};

/// Which drives take the located integration: (prescribed speed, torque-driven).
pub type Located = (bool, bool);

thread_local! {
    /// Which drives of this thread's instances take the located integration, for the
    /// comparison of both integrations (tests/accuracy.rs); the others take the FMI layer's.
    /// Default: prescribed speed only (see `VehicleFmu::step`).
    pub static LOCATED: Cell<Located> = const { Cell::new((true, false)) };
}

/// The vehicle under a held motor torque, or at the prescribed speed, as a hybrid system.
struct Crank<'a> {
    vehicle: &'a Vehicle,
    /// `Some(w)` at prescribed speed.
    prescribed_speed: Option<f64>,
    torque: f64,
}

impl Crank<'_> {
    fn drive(&self, x: &VehicleStates) -> (f64, Option<f64>) {
        match self.prescribed_speed {
            Some(w) => (w, None),
            None => (x[1], Some(self.torque)),
        }
    }
}

impl Hybrid<4> for Crank<'_> {
    type Mode = StallMode;

    fn mode_at(
        &mut self,
        _t: f64,
        x: &VehicleStates,
    ) -> Result<(StallMode, VehicleStates), String> {
        let (t1d, torque) = self.drive(x);
        let (mode, r) = self
            .vehicle
            .stall_mode(x[0], t1d, torque)
            .map_err(|e| e.to_string())?;
        Ok((mode, VehicleFmu::state_rates(t1d, torque, &r)))
    }

    fn held(&mut self, _t: f64, x: &VehicleStates, mode: &StallMode) -> Result<Held<4>, String> {
        let (t1d, torque) = self.drive(x);
        let h = self
            .vehicle
            .rates_held(x[0], t1d, torque, mode)
            .map_err(|e| e.to_string())?;
        Ok(Held {
            f: VehicleFmu::state_rates(t1d, torque, &h.rates),
            margin: h.margin,
            exact: h.exact,
        })
    }
}

/// Where a step ended, bit for bit, and the stall state there.
#[derive(Debug, Clone, Copy, PartialEq)]
pub(crate) struct Carry {
    key: [u64; 6],
    mode: StallMode,
}

fn key(t: f64, x: &VehicleStates, u: f64) -> [u64; 6] {
    [t, x[0], x[1], x[2], x[3], u].map(f64::to_bits)
}

/// One co-simulation step of `fmu` from (t, x) to `t_end` under the held torque `u`; see
/// [`fmi2_slave::Model::step`].
#[allow(clippy::too_many_arguments)] // those of `Model::step`
pub(crate) fn step(
    fmu: &VehicleFmu,
    t: f64,
    x: &VehicleStates,
    f0: Option<VehicleStates>,
    t_end: f64,
    u: f64,
    h_start: f64,
    opts: &Options,
    budget: u64,
) -> Result<(VehicleStates, f64, Option<VehicleStates>), SolverError> {
    let mut crank = Crank {
        vehicle: &fmu.vehicle,
        prescribed_speed: fmu.prescribed_speed,
        torque: u,
    };
    let carried: &Cell<Option<Carry>> = &fmu.carry;
    let start = match (f0, carried.get()) {
        (Some(k), Some(c)) if c.key == key(t, x, u) => Some((c.mode, k)),
        _ => None,
    };
    let budget = usize::try_from(budget).unwrap_or(usize::MAX);
    let out = integrate_hybrid(&mut crank, t, *x, start, t_end, h_start, opts, budget)?;
    carried.set(Some(Carry {
        key: key(t_end, &out.y, u),
        mode: out.end.0,
    }));
    Ok((out.y, out.h_next, Some(out.end.1)))
}
