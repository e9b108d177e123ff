//! The co-simulation step: input derivatives, fmi2DoStep and the status queries.

use super::*;
use crate::model::{Model, States};
use crate::types::{Fmi2Status, Fmi2StatusKind};

impl<M: Model> Instance<M> {
    /// fmi2SetRealInputDerivatives: first derivatives of Real inputs only; each input is
    /// extrapolated linearly from the current communication point during the next steps.
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> CallResult {
        let t = table::<M>();
        let mut positions = Vec::with_capacity(vrs.len());
        for ((&vr, &order), &x) in vrs.iter().zip(orders).zip(values) {
            let Some(i) = self.index.input_position(vr) else {
                let inputs: Vec<String> = t
                    .inputs()
                    .iter()
                    .map(|v| format!("{} ({})", v.name, v.vr))
                    .collect();
                return Err(Failure::error(format!(
                    "value reference {vr} is not a Real input; the inputs are {}",
                    inputs.join(", ")
                )));
            };
            if order != 1 {
                return Err(Failure::error(format!("derivative order {order} is not supported; only order 1 is (maxOutputDerivativeOrder and interpolation are first order)")));
            }
            if !x.is_finite() {
                return Err(Failure::error(format!(
                    "the derivative of {} must be finite, got {x}",
                    t.inputs()[i].name
                )));
            }
            positions.push((i, x));
        }
        for (i, x) in positions {
            self.core.input_derivatives[i] = x;
        }
        Ok(())
    }

    /// fmi2DoStep: integrates the continuous states from the current communication point to
    /// the next with the adaptive Dormand-Prince integrator; inputs are held, or extrapolated
    /// linearly after fmi2SetRealInputDerivatives.
    // Inlined into fmi2DoStep and fmi3DoStep alike (one call each; out of line it cost ~20
    // instructions a step, scripts/bench.sh).
    #[inline(always)]
    pub fn do_step(&mut self, current: f64, h: f64) -> CallResult {
        let now = self.core.clock.time();
        if !(h > 0.0 && h.is_finite()) {
            return Err(Failure::error(format!(
                "communicationStepSize must be > 0 and finite, got {h}"
            )));
        }
        if !current.is_finite() || (current - now).abs() > 1e-9 * now.abs().max(h).max(1.0) {
            return Err(Failure::error(format!(
                "currentCommunicationPoint {current} does not match the instance's time {now} (expected within 1e-9 relative)"
            )));
        }
        let clock = self.core.clock.advanced(h);
        let t_end = clock.time();
        if let Some(stop) = self.core.stop_time {
            // The last step may end past stopTime by the rounding of a host's summed time:
            // the tolerance of the communication point above.
            if t_end - stop > 1e-9 * stop.abs().max(h).max(1.0) {
                return Err(self.past_stop_time(now, h, t_end, stop));
            }
        }
        let model = self
            .model
            .as_ref()
            .ok_or_else(|| Failure::error("no model: the instance was not initialised"))?;
        let (u0, du) = (&self.core.inputs, &self.core.input_derivatives);
        // Held inputs (no input derivatives) are passed as they are, without a copy.
        let held = du.iter().all(|&d| d == 0.0);
        let mut u = if held { Vec::new() } else { u0.clone() };
        // The work budget: a deterministic bound on the evaluations of this call.
        let budget = model.rhs_budget();
        // A static name: a doStep allocates nothing.
        let do_step = match self.standard {
            Standard::Fmi2 => "fmi2DoStep",
            Standard::Fmi3 => "fmi3DoStep",
        };
        let mut evaluations = 0u64;
        let rhs = |t: f64, x: &M::States| {
            evaluations += 1;
            if evaluations > budget {
                return Err(format!("work budget exhausted ({budget} right-hand-side evaluations per {do_step}); retry with a shorter communication step"));
            }
            if held {
                return model.derivatives(t, x, u0);
            }
            for ((ui, u0i), dui) in u.iter_mut().zip(u0).zip(du) {
                *ui = u0i + dui * (t - now);
            }
            model.derivatives(t, x, &u)
        };
        let mut opts = ode_solver::Options {
            max_steps: usize::try_from(budget).unwrap_or(usize::MAX),
            ..ode_solver::Options::default()
        };
        if let Some(tol) = self.core.tolerance {
            opts.rtol = tol;
            opts.atol = tol * 1e-2;
        }
        // The right-hand side at the start is the last stage of the previous step when
        // nothing changed since (the model is rebuilt only with the cache cleared).
        let f0 = self.fsal.get(now, &self.core.x, u0);
        let own = held
            .then(|| {
                let x = &self.core.x;
                model.step(now, x, f0, t_end, u0, self.core.h_next, &opts, budget)
            })
            .flatten();
        let result = match own {
            Some(result) => result,
            None => {
                M::States::integrate_from(rhs, now, self.core.x, f0, t_end, self.core.h_next, &opts)
            }
        };
        match result {
            Ok((x, h_next, f_end)) => {
                self.core.x = x;
                self.core.h_next = h_next;
                self.fsal.at = f_end.map(|k| (t_end, x, k));
                self.fsal.inputs.clear();
                self.fsal.inputs.extend(
                    u0.iter()
                        .zip(du)
                        .map(|(u0i, dui)| u0i + dui * (t_end - now)),
                );
            }
            Err(e) => {
                self.fsal.at = None;
                let (t, y) = last_accepted(&e).unwrap_or((now, self.core.x.as_slice().to_vec()));
                if self.standard == Standard::Fmi3 {
                    // FMI 3.0 section 2.2.3: after fmi3Discard "the FMU is in the same state
                    // as before the call" and the importer may call the function again with
                    // other arguments: Step Mode at `now`, nothing of the attempt kept.
                    return Err(Failure {
                        status: Fmi2Status::Discard,
                        message: format!("integration from t = {now} s to {t_end} s failed: {e} (reached {t} s); the FMU stays in StepMode at t = {now} s, as before the call (FMI 3.0 section 2.2.3): retry with a shorter step"),
                    });
                }
                if y.len() == M::States::LEN {
                    self.core.x.as_mut_slice().copy_from_slice(&y);
                }
                self.core.last_successful_time = t;
                self.core.last_step_status = Fmi2Status::Discard;
                self.core.phase = Phase::StepFailed;
                self.outputs = None;
                return Err(Failure {
                    status: Fmi2Status::Discard,
                    message: format!("integration from t = {now} s to {t_end} s failed: {e}; last successful time {t} s"),
                });
            }
        }
        self.core.clock = clock;
        self.core.last_successful_time = t_end;
        self.core.last_step_status = Fmi2Status::Ok;
        self.outputs = None;
        Ok(())
    }

    /// The refusal of a step from `now` by `h` to `t_end`, past the defined `stop`.
    #[cold]
    #[inline(never)]
    fn past_stop_time(&self, now: f64, h: f64, t_end: f64, stop: f64) -> Failure {
        let rule = match self.standard {
            Standard::Fmi2 => "fmi2SetupExperiment (FMI 2.0.4 section 2.1.6: if the environment tries to compute past stopTime the FMU has to return fmi2Error)",
            Standard::Fmi3 => "fmi3EnterInitializationMode (FMI 3.0 section 2.3.2: if the environment tries to compute past stopTime, the FMU has to return fmi3Error)",
        };
        Failure::error(format!(
            "a step of {h} s from t = {now} s ends at {t_end} s, past the stopTime {stop} s defined by {rule}"
        ))
    }

    /// fmi2GetStatus(fmi2DoStepStatus).
    pub fn status(&self, kind: Fmi2StatusKind) -> CallResult<Fmi2Status> {
        match kind {
            Fmi2StatusKind::DoStepStatus => Ok(self.core.last_step_status),
            _ => Err(Failure::discard(format!(
                "fmi2GetStatus answers fmi2DoStepStatus only, got {kind:?} (no step is ever pending: fmi2DoStep is synchronous)"
            ))),
        }
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn real_status(&self, kind: Fmi2StatusKind) -> CallResult<f64> {
        match kind {
            Fmi2StatusKind::LastSuccessfulTime => Ok(self.core.last_successful_time),
            _ => Err(Failure::discard(format!(
                "fmi2GetRealStatus answers fmi2LastSuccessfulTime only, got {kind:?}"
            ))),
        }
    }

    /// fmi2GetBooleanStatus(fmi2Terminated): the FMU never asks to terminate.
    pub fn boolean_status(&self, kind: Fmi2StatusKind) -> CallResult<bool> {
        match kind {
            Fmi2StatusKind::Terminated => Ok(false),
            _ => Err(Failure::discard(format!(
                "fmi2GetBooleanStatus answers fmi2Terminated only, got {kind:?}"
            ))),
        }
    }
}

fn last_accepted(e: &ode_solver::SolverError) -> Option<(f64, Vec<f64>)> {
    use ode_solver::SolverError as S;
    match e {
        S::StepSizeTooSmall { t, y, .. }
        | S::NonFinite { t, y }
        | S::TooManySteps { t, y, .. }
        | S::Rhs { t, y, .. } => Some((*t, y.clone())),
        S::InvalidRequest(_) => None,
    }
}
