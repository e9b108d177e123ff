//! The co-simulation step of the vehicle: Dormand-Prince with each strip's stall state held
//! within a step and its switches located (`integrate_hybrid`), so that the error control
//! sees a smooth right-hand side instead of the jumps of the stall flips.
//!
//! The stall state at the end of a step is kept, keyed by the end point bit for bit, so the
//! next step starts from it without a solve; a step from anywhere else asks the vehicle for
//! the stall state there. Both give the same start, bit for bit, so results do not depend on
//! what was kept (replays from saved FMU states are exact).

use std::cell::Cell;

use flapping_wing::model::{Hints, Limit, StallMode, Vehicle};
use flapping_wing::solver::{
    integrate_hybrid, Held, Hybrid, ModalIntegrand, Options, PeriodicTable, Purpose, SolverError,
    TableWork,
};

use crate::{VehicleFmu, VehicleStates};

/// Which drives take the located integration: (prescribed speed, torque-driven).
pub type Located = (bool, bool);

thread_local! {
    /// Which drives of the instances this thread builds take the located integration, for
    /// the comparison of both integrations (tests/accuracy.rs); the others take the FMI
    /// layer's. Read when an instance is built (fmi2ExitInitializationMode). Default: both.
    pub static LOCATED: Cell<Located> = const { Cell::new((true, true)) };
    /// Whether the instances this thread builds take, at prescribed speed, the revolution
    /// table ([`step_prescribed`]) rather than the located integration. Read when an
    /// instance is built. Default: the table.
    pub static TABULATED: Cell<bool> = const { Cell::new(true) };
    /// What this thread's located steps did since it was last reset (for the analyses of
    /// tests/accuracy.rs).
    pub static COUNTS: Cell<Counts> = const { Cell::new(Counts::ZERO) };
}

/// Totals over located co-simulation steps.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub struct Counts {
    /// Co-simulation steps (fmi2DoStep calls that took the located integration).
    pub do_steps: u64,
    /// Evaluations (held and stall-state queries; at prescribed speed, those that extended
    /// the revolution table).
    pub evaluations: u64,
    /// Of them, those that located stall switches on a step's dense output (the rest: the
    /// integrator's stages and the stall-state queries at step ends and after switches).
    pub locating: u64,
    /// Accepted integration steps (a step cut at a switch counts as one).
    pub accepted: u64,
    /// Rejected integration steps.
    pub rejected: u64,
    /// Located ends of held stall states.
    pub switches: u64,
}

impl Counts {
    /// Nothing counted.
    pub const ZERO: Self = Self {
        do_steps: 0,
        evaluations: 0,
        locating: 0,
        accepted: 0,
        rejected: 0,
        switches: 0,
    };
}

/// Adds one co-simulation step with its evaluations (all, and those that located), accepted
/// and rejected steps (at prescribed speed: pieces of the revolution table) and switches to
/// [`COUNTS`].
fn count([evaluations, locating, accepted, rejected, switches]: [usize; 5]) {
    let c = COUNTS.get();
    COUNTS.set(Counts {
        do_steps: c.do_steps + 1,
        evaluations: c.evaluations + evaluations as u64,
        locating: c.locating + locating as u64,
        accepted: c.accepted + accepted as u64,
        rejected: c.rejected + rejected as u64,
        switches: c.switches + switches as u64,
    });
}

/// The vehicle under a held motor torque, or at the prescribed speed, as a hybrid system.
struct Crank<'a> {
    vehicle: &'a Vehicle,
    /// `Some(w)` at prescribed speed.
    prescribed_speed: Option<f64>,
    torque: f64,
    /// What the margin of the last held evaluation was of.
    binding: Option<Limit>,
    /// While locating the end of a held state: what ended it.
    focus: Option<Limit>,
    /// Time [s] and crank acceleration [rad/s^2] of the last two evaluations (latest last).
    last: [Option<(f64, f64)>; 2],
}

impl Crank<'_> {
    /// The held evaluation's hints at time `t`: the focus, and the acceleration extrapolated
    /// from the last two evaluations (the held root is continued from it).
    fn hints(&self, t: f64, purpose: Purpose) -> Hints {
        let acceleration = match self.last {
            [Some((t0, a0)), Some((t1, a1))]
                if t1 != t0 && (t - t1).abs() <= 10.0 * (t1 - t0).abs() =>
            {
                Some(a1 + (a1 - a0) / (t1 - t0) * (t - t1))
            }
            [_, last] => last.map(|(_, a)| a),
        };
        Hints {
            focus: self.focus,
            acceleration,
            reference: purpose != Purpose::Stage,
            // Torque-driven, locating needs the margin only (not for the prescribed speed,
            // whose held evaluation is the reference's anyway).
            margin_only: matches!(purpose, Purpose::Locate) && self.prescribed_speed.is_none(),
        }
    }

    /// Records the acceleration `a` of an evaluation at `t`.
    fn remember(&mut self, t: f64, a: f64) {
        self.last = [self.last[1], Some((t, a))];
    }

    fn drive(&self, x: &VehicleStates) -> (f64, Option<f64>) {
        match self.prescribed_speed {
            Some(w) => (w, None),
            None => (x[1], Some(self.torque)),
        }
    }
}

impl Hybrid<4> for Crank<'_> {
    type Mode = StallMode;

    /// Leading-edge angles are tenths of a radian: a switch is located to rtol * 0.1 rad
    /// (1e-9 rad at the default rtol 1e-8, ~1e-11 s).
    const MARGIN_SCALE: f64 = 0.1;

    fn mode_at(&mut self, t: f64, x: &VehicleStates) -> Result<(StallMode, Held<4>), String> {
        let (t1d, torque) = self.drive(x);
        let (mode, h) = self
            .vehicle
            .stall_mode(x[0], t1d, torque)
            .map_err(|e| e.to_string())?;
        self.remember(t, h.rates.crank_acceleration);
        Ok((
            mode,
            Held {
                f: VehicleFmu::state_rates(t1d, torque, &h.rates),
                margin: h.margin,
                exact: true,
            },
        ))
    }

    fn locating(&mut self, on: bool) {
        self.focus = if on { self.binding } else { None };
    }

    fn held(
        &mut self,
        t: f64,
        x: &VehicleStates,
        mode: &StallMode,
        purpose: Purpose,
    ) -> Result<Held<4>, String> {
        let (t1d, torque) = self.drive(x);
        let h = self
            .vehicle
            .rates_held(x[0], t1d, torque, mode, self.hints(t, purpose))
            .map_err(|e| e.to_string())?;
        self.binding = h.binding;
        self.remember(t, h.rates.crank_acceleration);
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
    margin: f64,
}

fn key(t: f64, x: &VehicleStates, u: f64) -> [u64; 6] {
    [t, x[0], x[1], x[2], x[3], u].map(f64::to_bits)
}

/// One co-simulation step of `fmu` from (t, x) to `t_end` under the held torque `u`; see
/// [`fmi_export::Model::step`].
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
        binding: None,
        focus: None,
        last: [None, f0.map(|k| (t, k[1]))],
    };
    let carried: &Cell<Option<Carry>> = &fmu.carry;
    let start = match (f0, carried.get()) {
        (Some(k), Some(c)) if c.key == key(t, x, u) => Some((c.mode, k, c.margin)),
        _ => None,
    };
    let budget = usize::try_from(budget).unwrap_or(usize::MAX);
    let out = integrate_hybrid(&mut crank, t, *x, start, t_end, h_start, opts, budget)?;
    count([
        out.evaluations,
        out.locating,
        out.accepted,
        out.rejected,
        out.switches,
    ]);
    carried.set(Some(Carry {
        key: key(t_end, &out.y, u),
        mode: out.end.0,
        margin: out.end_margin,
    }));
    Ok((out.y, out.h_next, Some(out.end.1)))
}

/// The integrals of one crank revolution at the prescribed speed w, as a function of the
/// crank angle past its start value: what the table of [`step_prescribed`] holds.
pub(crate) type RevolutionTable = PeriodicTable<2, StallMode>;

/// The vehicle at the prescribed speed w as a periodic integrand of the crank angle x past
/// `origin` [rad]: the load torque [N m] (d crankWork / d angle) and the air power over w
/// [J/rad] (d aeroWork / d angle), with each strip's stall state held.
struct Revolution<'a> {
    vehicle: &'a Vehicle,
    speed: f64,
    origin: f64,
    /// What the margin of the last held evaluation was of.
    binding: Option<Limit>,
    /// While locating the end of a held state: what ended it.
    focus: Option<Limit>,
}

impl Revolution<'_> {
    fn integrand(&self, load_torque: f64, aero_power: f64) -> [f64; 2] {
        [load_torque, aero_power / self.speed]
    }
}

impl ModalIntegrand<2> for Revolution<'_> {
    type Mode = StallMode;

    /// As [`Crank`]'s: a switch is located to rtol * 0.1 rad of leading-edge angle.
    const MARGIN_SCALE: f64 = <Crank as Hybrid<4>>::MARGIN_SCALE;

    fn mode_at(&mut self, x: f64) -> Result<(StallMode, Held<2>), String> {
        let (mode, h) = self
            .vehicle
            .stall_mode(self.origin + x, self.speed, None)
            .map_err(|e| e.to_string())?;
        Ok((
            mode,
            Held {
                f: self.integrand(h.rates.load_torque, h.rates.aero_power),
                margin: h.margin,
                exact: true,
            },
        ))
    }

    fn locating(&mut self, on: bool) {
        self.focus = if on { self.binding } else { None };
    }

    fn held(&mut self, x: f64, mode: &StallMode) -> Result<Held<2>, String> {
        let hints = Hints {
            focus: self.focus,
            ..Hints::default()
        };
        let h = self
            .vehicle
            .rates_held(self.origin + x, self.speed, None, mode, hints)
            .map_err(|e| e.to_string())?;
        self.binding = h.binding;
        Ok(Held {
            f: self.integrand(h.rates.load_torque, h.rates.aero_power),
            margin: h.margin,
            exact: h.exact,
        })
    }
}

/// One co-simulation step of `fmu` at the prescribed speed w from (t, x) to `t_end`, from
/// the table of the integrals over one revolution (built on demand, in order from the crank
/// angle's start value, and kept in the instance): the crank angle advances by
/// w (t_end - t), crankWork and aeroWork by the table's integrals between the two angles.
/// The table depends only on the parameters and the tolerances, so results do not depend on
/// the communication steps that built it (replays from saved FMU states are exact). A step
/// that needs more than `budget` evaluations to extend the table is discarded at t; the
/// table keeps what it covered and a retry goes on from there.
#[allow(clippy::too_many_arguments)] // those of `Model::step`
pub(crate) fn step_prescribed(
    fmu: &VehicleFmu,
    speed: f64,
    t: f64,
    x: &VehicleStates,
    t_end: f64,
    h_start: f64,
    opts: &Options,
    budget: u64,
) -> Result<(VehicleStates, f64, Option<VehicleStates>), SolverError> {
    let fail = |message: String| SolverError::Rhs {
        t,
        message,
        y: x.to_vec(),
    };
    if !(t_end >= t && x.iter().all(|v| v.is_finite())) {
        return Err(SolverError::InvalidRequest(format!(
            "step from t = {t} s to {t_end} s from the state {x:?}"
        )));
    }
    let origin = fmu.angle_origin;
    let mut cell = fmu.table.borrow_mut();
    let table = match &mut *cell {
        Some(table) if table.tolerances() == (opts.rtol, opts.atol) => table,
        other => other.insert(Box::new(
            RevolutionTable::new(std::f64::consts::TAU, opts).map_err(fail)?,
        )),
    };
    let mut sys = Revolution {
        vehicle: &fmu.vehicle,
        speed,
        origin,
        binding: None,
        focus: None,
    };
    let (a, b) = (x[0], x[0] + speed * (t_end - t));
    let budget = usize::try_from(budget).unwrap_or(usize::MAX);
    let mut work = TableWork::default();
    let gained = table.between(&mut sys, a - origin, b - origin, budget, &mut work);
    count([
        work.evaluations,
        work.locating,
        work.pieces,
        work.rejected,
        work.switches,
    ]);
    let g = gained.map_err(fail)?;
    let y = [b, speed, x[2] + g[0], x[3] + g[1]];
    if !y.iter().all(|v| v.is_finite()) {
        return Err(SolverError::NonFinite { t, y: x.to_vec() });
    }
    Ok((y, h_start, None))
}
