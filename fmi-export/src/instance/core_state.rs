//! [`Core`]: everything an FMU state captures.

use super::*;
use crate::model::{Model, States};
use crate::types::Fmi2Status;
use crate::variables::Access;

/// Everything an FMU state captures: restoring it replays bit-identically.
pub struct Core<M: Model> {
    /// State-machine state.
    pub phase: Phase,
    /// Parameters.
    pub settings: M::Settings,
    /// The Real inputs, in table order.
    pub inputs: Vec<f64>,
    /// Their first time derivatives (fmi2SetRealInputDerivatives, co-simulation).
    pub input_derivatives: Vec<f64>,
    /// The continuous states.
    pub x: M::States,
    /// Communication time (co-simulation).
    pub clock: Clock,
    /// Time set by fmi2SetTime (model exchange) [s].
    pub time: f64,
    /// The integrator's proposed next step [s] (0: let it choose).
    pub h_next: f64,
    /// Time of the last successful step [s].
    pub last_successful_time: f64,
    /// Relative tolerance from fmi2SetupExperiment, if defined.
    pub tolerance: Option<f64>,
    /// Status of the last fmi2DoStep.
    pub last_step_status: Fmi2Status,
    /// stopTime of fmi2SetupExperiment or fmi3EnterInitializationMode, if defined [s]: a step
    /// past it is refused (FMI 2.0.4 section 2.1.6, FMI 3.0 section 2.3.2).
    pub stop_time: Option<f64>,
    /// Model exchange: the time at the last fmiCompletedIntegratorStep [s].
    pub last_integrator_step: Option<f64>,
    /// Model exchange: the time at the fmiCompletedIntegratorStep before the last [s] (FMI 3.0
    /// section 3.2.1: fmi3SetTime may not go back before it).
    pub previous_integrator_step: Option<f64>,
    /// Model exchange: the time at the last fmiEnterEventMode [s] (FMI 3.0 section 3.2.1:
    /// fmi3SetTime may not go back before it).
    pub last_event: Option<f64>,
}

impl<M: Model> Clone for Core<M> {
    fn clone(&self) -> Self {
        Self {
            phase: self.phase,
            settings: self.settings.clone(),
            inputs: self.inputs.clone(),
            input_derivatives: self.input_derivatives.clone(),
            x: self.x,
            clock: self.clock,
            time: self.time,
            h_next: self.h_next,
            last_successful_time: self.last_successful_time,
            tolerance: self.tolerance,
            last_step_status: self.last_step_status,
            stop_time: self.stop_time,
            last_integrator_step: self.last_integrator_step,
            previous_integrator_step: self.previous_integrator_step,
            last_event: self.last_event,
        }
    }
}

impl<M: Model> PartialEq for Core<M> {
    fn eq(&self, o: &Self) -> bool {
        self.phase == o.phase
            && self.settings == o.settings
            && self.inputs == o.inputs
            && self.input_derivatives == o.input_derivatives
            && self.x == o.x
            && self.clock == o.clock
            && self.time == o.time
            && self.h_next == o.h_next
            && self.last_successful_time == o.last_successful_time
            && self.tolerance == o.tolerance
            && self.last_step_status == o.last_step_status
            && self.stop_time == o.stop_time
            && self.last_integrator_step == o.last_integrator_step
            && self.previous_integrator_step == o.previous_integrator_step
            && self.last_event == o.last_event
    }
}

impl<M: Model> std::fmt::Debug for Core<M> {
    fn fmt(&self, f: &mut std::fmt::Formatter<'_>) -> std::fmt::Result {
        f.debug_struct("Core")
            .field("phase", &self.phase)
            .field("settings", &self.settings)
            .field("inputs", &self.inputs)
            .field("x", &self.x)
            .field("clock", &self.clock)
            .field("time", &self.time)
            .field("stop_time", &self.stop_time)
            .finish_non_exhaustive()
    }
}

impl<M: Model> Default for Core<M> {
    fn default() -> Self {
        let settings = M::Settings::default();
        let inputs: Vec<f64> = table::<M>()
            .inputs()
            .iter()
            .map(|v| match v.access {
                Access::RealInput { start } => start(),
                _ => 0.0,
            })
            .collect();
        Self {
            phase: Phase::Instantiated,
            x: M::initial_states(&settings),
            settings,
            input_derivatives: vec![0.0; inputs.len()],
            inputs,
            clock: Clock::new(0.0),
            time: 0.0,
            h_next: 0.0,
            last_successful_time: 0.0,
            tolerance: None,
            last_step_status: Fmi2Status::Ok,
            stop_time: None,
            last_integrator_step: None,
            previous_integrator_step: None,
            last_event: None,
        }
    }
}

impl<M: Model> Core<M> {
    /// Checks a restored or deserialised core of an instance of `standard` by content, as set
    /// values are checked: finite inputs, input derivatives, states and times, a valid
    /// tolerance, a step status that fits the state, and settings that build the model in
    /// every state after initialisation but where an error leads (FMI 2.0's Error, FMI 3.0's
    /// Terminated). The first violation is returned.
    pub fn validate_content_for(&self, standard: Standard) -> Result<(), String> {
        let t = table::<M>();
        for (v, x) in t.inputs().iter().zip(&self.inputs) {
            if !x.is_finite() {
                return Err(format!("input `{}` must be finite, got {x}", v.name));
            }
        }
        for (v, x) in t.inputs().iter().zip(&self.input_derivatives) {
            if !x.is_finite() {
                return Err(format!(
                    "the derivative of input `{}` must be finite, got {x}",
                    v.name
                ));
            }
        }
        for (name, x) in t.state_names().iter().zip(self.x.as_slice()) {
            if !x.is_finite() {
                return Err(format!("state `{name}` must be finite, got {x}"));
            }
        }
        let c = &self.clock;
        for (what, x) in [
            ("start time", c.start),
            ("clock base", c.base),
            ("communication step", c.step),
            ("communication time", c.time()),
            ("model-exchange time", self.time),
            ("next step size", self.h_next),
            ("last successful time", self.last_successful_time),
        ] {
            if !x.is_finite() {
                return Err(format!("{what} must be finite, got {x}"));
            }
        }
        if let Some(stop) = self.stop_time.filter(|s| s.is_nan()) {
            return Err(format!("stop time must be a number, got {stop}"));
        }
        for (what, x) in [
            (
                "time of the last completed integrator step",
                self.last_integrator_step,
            ),
            (
                "time of the completed integrator step before",
                self.previous_integrator_step,
            ),
            ("time of the last event", self.last_event),
        ] {
            if let Some(x) = x.filter(|x| !x.is_finite()) {
                return Err(format!("{what} must be finite, got {x}"));
            }
        }
        if let Some(stop) = self.stop_time.filter(|&s| s < c.start) {
            return Err(format!(
                "stop time {stop} must be >= the start time {}",
                c.start
            ));
        }
        if c.step < 0.0 || self.h_next < 0.0 {
            return Err(format!(
                "step sizes must be >= 0, got communication step {} and next step {}",
                c.step, self.h_next
            ));
        }
        if let Some(tol) = self.tolerance {
            if !(tol > 0.0 && tol < 1.0) {
                return Err(format!("tolerance must be in (0, 1), got {tol}"));
            }
        }
        match (self.phase, self.last_step_status) {
            (Phase::StepFailed, Fmi2Status::Discard) => {}
            (Phase::StepFailed, s) => {
                return Err(format!(
                    "state StepFailed with last step status {s:?}; a failed step is fmi2Discard"
                ))
            }
            (_, Fmi2Status::Ok | Fmi2Status::Discard) => {}
            (_, s) => return Err(format!("last step status {s:?} is never recorded")),
        }
        if !may_hold_unbuilt_settings(self.phase, standard) {
            M::build(&self.settings).map(drop)?;
        }
        Ok(())
    }
}

/// Whether a state in `phase` may hold settings that never built: before initialisation,
/// and where an error leads (FMI 2.0: Error; FMI 3.0: Terminated).
pub(crate) fn may_hold_unbuilt_settings(phase: Phase, standard: Standard) -> bool {
    match phase {
        Phase::Instantiated
        | Phase::InitializationMode
        | Phase::ConfigurationMode
        | Phase::Error => true,
        Phase::Terminated => standard == Standard::Fmi3,
        _ => false,
    }
}
