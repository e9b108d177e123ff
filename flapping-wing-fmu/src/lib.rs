//! The FlappingWing FMU: the vehicle's binding to the generic FMI layer of `fmi-export`.
//! It knows the model only through [`flapping_wing::model::Params`],
//! [`flapping_wing::model::Vehicle`] and [`flapping_wing::model::Snapshot`]; no aerodynamics and no FMI machinery here.
//!
//! - [`variables`]: THE variable table (value references, names, units, start values).
//! - [`settings`]: what a host sets before initialisation.
//! - [`VehicleFmu`]: the [`Model`] implementation (continuous states, derivatives, outputs).
//!
//! The `extern "C"` functions are emitted by [`fmi_export::export_fmi2!`] in the cdylib-only
//! crate `flapping-wing-cdylib` (`flapping-wing-cdylib/`): this rlib exports no symbol.
//!
//! Continuous states: `crankAngle` [rad], `crankSpeed` [rad/s], `crankWork` [J] and
//! `aeroWork` [J]. Torque-driven, their derivatives are crankSpeed, the crank acceleration
//! (solved consistently with the aerodynamic loads), crankTorque*crankSpeed and aeroPower.
//! With prescribed speed w = 2 pi f they are w, 0, loadTorque*w and aeroPower, and the model
//! evaluates everything at the speed w (a crankSpeed set by a model-exchange host is kept
//! as a state but not used).

#![forbid(unsafe_code)]
#![warn(missing_docs)]

mod arrays;
pub mod names;
pub mod settings;
pub mod stepping;
pub mod variables;

pub use fmi_export::types;

use flapping_wing::model::{Rates, Snapshot, Vehicle};
use fmi_export::variables::{Bounds, Unit, Variable};
use fmi_export::Model;
use settings::Settings;

/// The continuous states: crank angle [rad], crank speed [rad/s], crank work [J], air work [J].
pub type VehicleStates = [f64; 4];

/// Work budget of one fmi2DoStep in strip units: the right-hand-side evaluations allowed are
/// this divided by `strips + STRIP_OVERHEAD` (one evaluation costs a fixed part, about 30
/// strips' worth, plus a part linear in the strip count). Sized from the measured cost, 30
/// us per evaluation at 20 strips and 0.6 ms at 1000 on the shared CI machine, so that a
/// discarded step returns within about half a second (docs/model.md, "Work budget"): 10 000
/// evaluations at the default 20 strips, 485 at the maximum 1000.
pub const VEHICLE_WORK_BUDGET: u64 = 500_000;

/// The fixed part of one evaluation's cost, in strips.
pub const STRIP_OVERHEAD: u64 = 30;

/// What the outputs are read from.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct VehicleOutputs {
    /// The vehicle's state of motion and loads.
    pub snap: Snapshot,
    /// Work done at the crank since the start [J].
    pub crank_work: f64,
    /// Work done on the air since the start [J].
    pub aero_work: f64,
    /// Derivatives of the continuous states.
    pub derivatives: VehicleStates,
}

/// The FlappingWing model as the FMI layer sees it: the vehicle built from the parameters
/// and the drive mode.
pub struct VehicleFmu {
    vehicle: Vehicle,
    /// `Some(2 pi f)` with prescribed speed, `None` when torque-driven.
    prescribed_speed: Option<f64>,
    /// The stall state where the last co-simulation step ended.
    carry: std::cell::Cell<Option<stepping::Carry>>,
    /// The crank angle's start value [rad]: where the revolution table starts.
    angle_origin: f64,
    /// At prescribed speed, the integrals over one revolution (built on demand).
    table: std::cell::RefCell<Option<Box<stepping::RevolutionTable>>>,
    /// The spanwise distribution of the arrays last read, with its time, state and input.
    spanwise: arrays::SpanwiseCache,
    /// [`stepping::LOCATED`] and [`stepping::TABULATED`] when the instance was built (read
    /// once there, not in every doStep: a thread-local costs a call in a shared library).
    integration: (stepping::Located, bool),
}

impl VehicleFmu {
    /// The snapshot and the state derivatives at `x` under the motor torque `u`.
    fn evaluate(&self, x: &VehicleStates, u: f64) -> Result<(Snapshot, VehicleStates), String> {
        let [angle, speed, _, _] = *x;
        let (t1d, torque) = match self.prescribed_speed {
            Some(w) => (w, None),
            None => (speed, Some(u)),
        };
        let (s, r) = self
            .vehicle
            .snapshot_one_pass(angle, t1d, torque)
            .map_err(|e| e.to_string())?;
        Ok((s, Self::state_rates(t1d, torque, &r)))
    }

    /// The state derivatives from the rates at crank speed `t1d`.
    fn state_rates(t1d: f64, torque: Option<f64>, r: &Rates) -> VehicleStates {
        match torque {
            Some(u) => [t1d, r.crank_acceleration, u * t1d, r.aero_power],
            None => [t1d, 0.0, r.load_torque * t1d, r.aero_power],
        }
    }
}

impl Model for VehicleFmu {
    type Settings = Settings;
    type States = VehicleStates;
    type Outputs = VehicleOutputs;

    const MODEL_IDENTIFIER: &'static str = "FlappingWing";
    const DESCRIPTION: &'static str = "Flapping-wing micro air vehicle (Madangopal, Khan, Agrawal 2005): crank-driven four-bar wings, rigid-link dynamics, DeLaurier strip aerodynamics, tension springs";
    const VERSION: &'static str = env!("CARGO_PKG_VERSION");
    const GENERATION_TOOL: &'static str = concat!("flapping-wing ", env!("CARGO_PKG_VERSION"));
    const DEFAULT_EXPERIMENT: (f64, f64, f64) = (0.0, 2.0, 1e-3);

    fn variables() -> &'static [Variable<Settings, VehicleOutputs>] {
        variables::VARIABLES
    }

    fn units() -> &'static [Unit] {
        variables::UNITS
    }

    fn arrays() -> &'static [fmi_export::variables::ArrayOutput] {
        variables::ARRAYS
    }

    /// The spanwise loads of the full strip model at the state (prescribed: at 2 pi f and no
    /// acceleration; torque-driven: at the solved acceleration), computed once for all the
    /// arrays read at one time, state and input; or the strips' stations.
    fn array_output(
        &self,
        t: f64,
        x: &VehicleStates,
        u: &[f64],
        index: usize,
        out: &mut [f64],
    ) -> Result<(), String> {
        let [angle, speed, _, _] = *x;
        if index == 0 {
            out.iter_mut()
                .zip(self.vehicle.strip_stations())
                .for_each(|(o, y)| *o = y);
            return Ok(());
        }
        if !(1..=4).contains(&index) {
            return Err(format!("no array {index}"));
        }
        let compute = || match self.prescribed_speed {
            Some(w) => Ok(self.vehicle.spanwise(angle, w, 0.0)),
            None => self
                .vehicle
                .spanwise_torque_driven(angle, speed, u[0])
                .map_err(|e| e.to_string()),
        };
        self.spanwise.read((t, x, u), compute, |d| {
            let values = [&d.lift[0], &d.lift[1], &d.thrust[0], &d.thrust[1]][index - 1];
            out.iter_mut().zip(values).for_each(|(o, v)| *o = *v);
        })
    }

    /// From the validators' tables: the model's ranges
    /// ([`flapping_wing::model::ranges::bounds_of`]) and the FMU-level ones of
    /// [`settings`].
    fn bounds(v: &Variable<Settings, VehicleOutputs>) -> Bounds {
        let range = match v.field {
            Some(f) => match f.strip_prefix("params.") {
                Some(model_field) => flapping_wing::model::ranges::bounds_of(model_field),
                None => settings::bounds_of(f),
            },
            None => None,
        };
        range.map_or(Bounds::NONE, |(min, max)| Bounds { min, max })
    }

    fn guid_text() -> String {
        variables::table().canonical_text("FlappingWing FMI 2.0 model exchange and co-simulation")
    }

    fn build(settings: &Settings) -> Result<Self, String> {
        settings.validate()?;
        let vehicle = Vehicle::new(settings.params.clone()).map_err(|e| names::explain(&e))?;
        Ok(Self {
            vehicle,
            prescribed_speed: settings
                .prescribed_speed
                .then(|| settings.prescribed_crank_speed()),
            carry: std::cell::Cell::new(None),
            angle_origin: settings.crank_angle_start,
            table: std::cell::RefCell::new(None),
            spanwise: arrays::SpanwiseCache::default(),
            integration: (stepping::LOCATED.get(), stepping::TABULATED.get()),
        })
    }

    fn initial_states(s: &Settings) -> VehicleStates {
        let speed = if s.prescribed_speed {
            s.prescribed_crank_speed()
        } else {
            s.crank_speed_start
        };
        [s.crank_angle_start, speed, 0.0, 0.0]
    }

    fn nominals(_settings: &Settings) -> VehicleStates {
        // One turn, the default crank speed's order, and the works of a few revolutions.
        [1.0, 10.0, 1.0, 1.0]
    }

    fn derivatives(&self, _t: f64, x: &VehicleStates, u: &[f64]) -> Result<VehicleStates, String> {
        // The same derivatives as `evaluate`, without the snapshot for the outputs.
        let [angle, speed, _, _] = *x;
        Ok(match self.prescribed_speed {
            Some(w) => Self::state_rates(w, None, &self.vehicle.rates_prescribed(angle, w)),
            None => {
                let r = self
                    .vehicle
                    .rates_torque_driven(angle, speed, u[0])
                    .map_err(|e| e.to_string())?;
                Self::state_rates(speed, Some(u[0]), &r)
            }
        })
    }

    fn outputs(&self, _t: f64, x: &VehicleStates, u: &[f64]) -> Result<VehicleOutputs, String> {
        let (snap, derivatives) = self.evaluate(x, u[0])?;
        Ok(VehicleOutputs {
            snap,
            crank_work: x[2],
            aero_work: x[3],
            derivatives,
        })
    }

    /// Dormand-Prince with the stall state of every strip held within a step and its
    /// switches located (see `stepping`).
    fn step(
        &self,
        t: f64,
        x: &VehicleStates,
        f0: Option<VehicleStates>,
        t_end: f64,
        u: &[f64],
        h_start: f64,
        opts: &fmi_export::ode_solver::Options,
        budget: u64,
    ) -> Option<Result<fmi_export::StepResult<VehicleStates>, fmi_export::ode_solver::SolverError>>
    {
        let ((prescribed, torque_driven), tabulated) = self.integration;
        if !(if self.prescribed_speed.is_some() {
            prescribed
        } else {
            torque_driven
        }) {
            return None;
        }
        if let Some(w) = self.prescribed_speed.filter(|_| tabulated) {
            return Some(stepping::step_prescribed(
                self, w, t, x, t_end, h_start, opts, budget,
            ));
        }
        Some(stepping::step(
            self, t, x, f0, t_end, u[0], h_start, opts, budget,
        ))
    }

    /// [`VEHICLE_WORK_BUDGET`] strips' worth of right-hand-side evaluations.
    fn rhs_budget(&self) -> u64 {
        VEHICLE_WORK_BUDGET / (u64::from(self.vehicle.params().aero.strips) + STRIP_OVERHEAD)
    }

    fn describe(&self, x: &VehicleStates) -> String {
        format!(
            "crank angle {} rad, speed {} rad/s, {}",
            x[0],
            x[1],
            if self.prescribed_speed.is_some() {
                "prescribed speed"
            } else {
                "torque-driven"
            }
        )
    }
}

#[cfg(test)]
mod tests;
