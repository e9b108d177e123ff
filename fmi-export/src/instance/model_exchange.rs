//! Model exchange: event and continuous-time modes, states and derivatives.

use super::*;
use crate::model::{Model, States};
use crate::types::{Fmi2EventInfo, FMI2_FALSE};

impl<M: Model> Instance<M> {
    fn check_length(&self, what: &str, n: usize, expected: usize) -> CallResult {
        if n == expected {
            Ok(())
        } else {
            Err(Failure::error(format!(
                "{what} is {n}; this FMU has {expected}"
            )))
        }
    }

    /// fmi2EnterEventMode (its time bounds a later fmi3SetTime, FMI 3.0 section 3.2.1).
    pub fn enter_event_mode(&mut self) -> CallResult {
        self.core.phase = Phase::EventMode;
        self.core.last_event = Some(self.core.time);
        Ok(())
    }

    /// fmi2NewDiscreteStates: the model has no events, so nothing changes and no further
    /// iteration or time event is needed.
    pub fn new_discrete_states(&mut self, info: &mut Fmi2EventInfo) -> CallResult {
        *info = Fmi2EventInfo {
            new_discrete_states_needed: FMI2_FALSE,
            terminate_simulation: FMI2_FALSE,
            nominals_of_continuous_states_changed: FMI2_FALSE,
            values_of_continuous_states_changed: FMI2_FALSE,
            next_event_time_defined: FMI2_FALSE,
            next_event_time: 0.0,
        };
        Ok(())
    }

    /// fmi2EnterContinuousTimeMode.
    pub fn enter_continuous_time_mode(&mut self) -> CallResult {
        self.core.phase = Phase::ContinuousTimeMode;
        Ok(())
    }

    /// fmi2CompletedIntegratorStep: (enterEventMode, terminateSimulation), never an event.
    /// Its time is kept: FMI 3.0's fmi3SetTime may not go back before the one before it
    /// (section 3.2.1).
    pub fn completed_integrator_step(&mut self) -> CallResult<(bool, bool)> {
        self.core.previous_integrator_step = self.core.last_integrator_step;
        self.core.last_integrator_step = Some(self.core.time);
        Ok((false, false))
    }

    /// fmi2SetTime. FMI 3.0 (section 3.2.1): the time must be at least startTime, the time
    /// at the second-last fmi3CompletedIntegratorStep and the time at the last
    /// fmi3EnterEventMode.
    pub fn set_time(&mut self, t: f64) -> CallResult {
        if !t.is_finite() {
            return Err(Failure::error(format!("time must be finite, got {t}")));
        }
        if self.standard == Standard::Fmi3 {
            let c = &self.core;
            let bounds = [
                (Some(c.clock.start), "startTime"),
                (
                    c.previous_integrator_step,
                    "the time at the second-last fmi3CompletedIntegratorStep",
                ),
                (c.last_event, "the time at the last fmi3EnterEventMode"),
            ];
            if let Some((b, what)) = bounds
                .iter()
                .filter_map(|&(b, what)| b.map(|b| (b, what)))
                .find(|&(b, _)| t < b)
            {
                return Err(Failure::error(format!(
                    "time {t} s is before {what}, {b} s (FMI 3.0 section 3.2.1: time must be larger or equal to startTime, the time at the second last call to fmi3CompletedIntegratorStep and the time at the last call to fmi3EnterEventMode)"
                )));
            }
        }
        self.core.time = t;
        self.outputs = None;
        Ok(())
    }

    /// fmi2SetContinuousStates.
    pub fn set_continuous_states(&mut self, x: &[f64]) -> CallResult {
        self.check_length("nx", x.len(), M::States::LEN)?;
        let names = table::<M>().state_names();
        if let Some((i, v)) = x.iter().enumerate().find(|(_, v)| !v.is_finite()) {
            return Err(Failure::error(format!(
                "state {i} (`{}`) must be finite, got {v}",
                names.get(i).copied().unwrap_or("?")
            )));
        }
        self.core.x.as_mut_slice().copy_from_slice(x);
        self.outputs = None;
        Ok(())
    }

    /// fmi2GetContinuousStates (in initialization mode: the initial states).
    pub fn get_continuous_states(&self, x: &mut [f64]) -> CallResult {
        self.check_length("nx", x.len(), M::States::LEN)?;
        let s = if self.core.phase == Phase::InitializationMode {
            M::initial_states(&self.core.settings)
        } else {
            self.core.x
        };
        x.copy_from_slice(s.as_slice());
        Ok(())
    }

    /// fmi2GetDerivatives.
    pub fn get_derivatives(&self, dx: &mut [f64]) -> CallResult {
        self.check_length("nx", dx.len(), M::States::LEN)?;
        let (t, u) = (self.time(), &self.core.inputs);
        let d = self.with_model("derivatives", |m, x| m.derivatives(t, x, u))?;
        dx.copy_from_slice(d.as_slice());
        Ok(())
    }

    /// fmi2GetNominalsOfContinuousStates.
    pub fn get_nominals(&self, x: &mut [f64]) -> CallResult {
        self.check_length("nx", x.len(), M::States::LEN)?;
        x.copy_from_slice(M::nominals(&self.core.settings).as_slice());
        Ok(())
    }

    /// fmi2GetEventIndicators: the model has none.
    pub fn get_event_indicators(&self, z: &[f64]) -> CallResult {
        self.check_length("ni", z.len(), 0).map_err(|f| {
            Failure::error(format!(
                "{} event indicators (numberOfEventIndicators=\"0\")",
                f.message
            ))
        })
    }
}
