//! One FMU instance: the FMI 2.0 co-simulation state machine, the step bookkeeping and the
//! get/set dispatch through the variable table. Safe Rust: the C side lives in `exports.rs`.

use super::settings::Settings;
use super::types::{Fmi2Status, Fmi2StatusKind};
use super::variables::{self, Access, BaseType, Variable, VR_CRANK_TORQUE};
use crate::model::{Snapshot, Vehicle};
use crate::solver;

/// The states of the FMI 2.0 co-simulation state machine (FMI 2.0.4, section 4.2.4), as bits.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Phase {
    /// After fmi2Instantiate or fmi2Reset.
    Instantiated = 1,
    /// Between fmi2EnterInitializationMode and fmi2ExitInitializationMode.
    InitializationMode = 2,
    /// Ready for fmi2DoStep.
    StepComplete = 4,
    /// fmi2DoStep returned fmi2Discard.
    StepFailed = 8,
    /// After fmi2Terminate.
    Terminated = 16,
    /// A panic was caught: only fmi2FreeInstance is allowed.
    Fatal = 32,
}

impl Phase {
    /// The standard's name of the state.
    pub fn name(self) -> &'static str {
        match self {
            Phase::Instantiated => "Instantiated",
            Phase::InitializationMode => "InitializationMode",
            Phase::StepComplete => "StepComplete",
            Phase::StepFailed => "StepFailed",
            Phase::Terminated => "Terminated",
            Phase::Fatal => "Fatal",
        }
    }

    /// The state as a byte (for serialized FMU states).
    pub fn to_byte(self) -> u8 {
        self as u8
    }

    /// The state of a byte; `None` for Fatal, which is never saved, and unknown bytes.
    pub fn from_byte(b: u8) -> Option<Phase> {
        [
            Phase::Instantiated,
            Phase::InitializationMode,
            Phase::StepComplete,
            Phase::StepFailed,
            Phase::Terminated,
        ]
        .into_iter()
        .find(|p| *p as u8 == b)
    }
}

const INST: u32 = Phase::Instantiated as u32;
const INIT: u32 = Phase::InitializationMode as u32;
const DONE: u32 = Phase::StepComplete as u32;
const FAIL: u32 = Phase::StepFailed as u32;
const TERM: u32 = Phase::Terminated as u32;
const ANY_ALIVE: u32 = INST | INIT | DONE | FAIL | TERM;

/// Every FMI 2.0 function that takes an instance, with the states it is allowed in (the
/// masks of the Reference FMUs' `fmi2Functions.c`, co-simulation part).
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Call {
    /// fmi2SetDebugLogging.
    SetDebugLogging,
    /// fmi2SetupExperiment.
    SetupExperiment,
    /// fmi2EnterInitializationMode.
    EnterInitializationMode,
    /// fmi2ExitInitializationMode.
    ExitInitializationMode,
    /// fmi2Terminate.
    Terminate,
    /// fmi2Reset.
    Reset,
    /// fmi2GetReal.
    GetReal,
    /// fmi2GetInteger.
    GetInteger,
    /// fmi2GetBoolean.
    GetBoolean,
    /// fmi2GetString.
    GetString,
    /// fmi2SetReal.
    SetReal,
    /// fmi2SetInteger.
    SetInteger,
    /// fmi2SetBoolean.
    SetBoolean,
    /// fmi2SetString.
    SetString,
    /// fmi2GetFMUstate.
    GetFmuState,
    /// fmi2SetFMUstate.
    SetFmuState,
    /// fmi2FreeFMUstate.
    FreeFmuState,
    /// fmi2SerializedFMUstateSize.
    SerializedFmuStateSize,
    /// fmi2SerializeFMUstate.
    SerializeFmuState,
    /// fmi2DeSerializeFMUstate.
    DeSerializeFmuState,
    /// fmi2GetDirectionalDerivative.
    GetDirectionalDerivative,
    /// fmi2SetRealInputDerivatives.
    SetRealInputDerivatives,
    /// fmi2GetRealOutputDerivatives.
    GetRealOutputDerivatives,
    /// fmi2DoStep.
    DoStep,
    /// fmi2CancelStep.
    CancelStep,
    /// fmi2GetStatus and its typed siblings.
    GetStatus,
    /// A model-exchange function (never allowed: this build is co-simulation only).
    ModelExchange,
}

impl Call {
    /// The states in which the call is allowed.
    pub fn mask(self) -> u32 {
        match self {
            Call::SetDebugLogging => ANY_ALIVE,
            Call::SetupExperiment | Call::EnterInitializationMode => INST,
            Call::ExitInitializationMode => INIT,
            Call::Terminate => DONE | FAIL,
            Call::Reset => ANY_ALIVE,
            Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString => {
                INIT | DONE | FAIL | TERM
            }
            Call::SetReal => INST | INIT | DONE,
            Call::SetInteger | Call::SetBoolean | Call::SetString => INST | INIT | DONE,
            Call::GetFmuState
            | Call::SetFmuState
            | Call::FreeFmuState
            | Call::SerializedFmuStateSize
            | Call::SerializeFmuState
            | Call::DeSerializeFmuState => ANY_ALIVE,
            Call::GetDirectionalDerivative => INIT | DONE | FAIL | TERM,
            Call::SetRealInputDerivatives => INST | INIT | DONE,
            Call::GetRealOutputDerivatives => DONE | FAIL | TERM,
            Call::DoStep => DONE,
            Call::CancelStep => 0,
            Call::GetStatus => DONE | FAIL | TERM,
            Call::ModelExchange => 0,
        }
    }

    /// Names of the states in a mask, for messages.
    pub fn allowed_states(self) -> String {
        let m = self.mask();
        let names: Vec<_> = [
            Phase::Instantiated,
            Phase::InitializationMode,
            Phase::StepComplete,
            Phase::StepFailed,
            Phase::Terminated,
        ]
        .into_iter()
        .filter(|p| m & (*p as u32) != 0)
        .map(Phase::name)
        .collect();
        if names.is_empty() {
            "none".into()
        } else {
            names.join(", ")
        }
    }
}

/// A failed call: the status to return and the message to log.
#[derive(Debug, Clone, PartialEq)]
pub struct Failure {
    /// fmi2Error, fmi2Discard or fmi2Fatal.
    pub status: Fmi2Status,
    /// What went wrong, expected versus actual.
    pub message: String,
}

impl Failure {
    /// An fmi2Error with a message.
    pub fn error(message: impl Into<String>) -> Self {
        Self {
            status: Fmi2Status::Error,
            message: message.into(),
        }
    }
}

/// Result of an instance method: Ok carries fmi2OK or fmi2Warning.
pub type CallResult<T = ()> = Result<T, Failure>;

/// Where log messages go (the host's logger callback in the C layer).
pub trait Logger {
    /// Logs one message.
    fn log(&self, status: Fmi2Status, category: &str, message: &str);
}

/// The log categories of modelDescription.xml, with what each covers.
pub const LOG_CATEGORIES: &[(&str, &str)] = &[
    (
        "logEvents",
        "Informational messages: initialisation, steps, resets",
    ),
    ("logStatusWarning", "Calls that return fmi2Warning"),
    (
        "logStatusDiscard",
        "Calls that return fmi2Discard (failed integration)",
    ),
    ("logStatusError", "Calls that return fmi2Error"),
    (
        "logStatusFatal",
        "Calls that return fmi2Fatal (a caught panic)",
    ),
    ("logAll", "All of the above"),
];

fn category_of(status: Fmi2Status) -> &'static str {
    match status {
        Fmi2Status::Ok | Fmi2Status::Pending => "logEvents",
        Fmi2Status::Warning => "logStatusWarning",
        Fmi2Status::Discard => "logStatusDiscard",
        Fmi2Status::Error => "logStatusError",
        Fmi2Status::Fatal => "logStatusFatal",
    }
}

fn category_bit(name: &str) -> Option<u32> {
    LOG_CATEGORIES[..LOG_CATEGORIES.len() - 1]
        .iter()
        .position(|(n, _)| *n == name)
        .map(|i| 1 << i)
}

const ALL_CATEGORIES: u32 = (1 << (LOG_CATEGORIES.len() - 1)) - 1;

/// Communication time as `base + n * step`, never an accumulated sum.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct Clock {
    /// Start time from fmi2SetupExperiment [s].
    pub start: f64,
    /// Time of the last change of step size [s].
    pub base: f64,
    /// Current communication step size [s].
    pub step: f64,
    /// Steps of size `step` since `base`.
    pub n: u64,
}

impl Clock {
    fn new(start: f64) -> Self {
        Self {
            start,
            base: start,
            step: 0.0,
            n: 0,
        }
    }

    /// The current communication time [s].
    pub fn time(&self) -> f64 {
        self.base + self.n as f64 * self.step
    }

    /// The clock after one more step of size `h`. Step sizes within a relative 1e-9 of the
    /// current one (a host's rounding of `t_(k+1) - t_k`) count as the same step.
    fn advanced(&self, h: f64) -> Clock {
        if self.n > 0 && (h - self.step).abs() <= 1e-9 * self.step {
            Clock {
                n: self.n + 1,
                ..*self
            }
        } else {
            Clock {
                start: self.start,
                base: self.time(),
                step: h,
                n: 1,
            }
        }
    }
}

/// Everything an FMU state captures: restoring it replays bit-identically.
#[derive(Debug, Clone, PartialEq)]
pub struct Core {
    /// State-machine state.
    pub phase: Phase,
    /// Parameters.
    pub settings: Settings,
    /// Input `crankTorque` at the current communication point [N m].
    pub crank_torque: f64,
    /// Its first time derivative (fmi2SetRealInputDerivatives) [N m/s].
    pub crank_torque_derivative: f64,
    /// Crank angle and speed [rad, rad/s].
    pub y: [f64; 2],
    /// Communication time.
    pub clock: Clock,
    /// The integrator's proposed next step [s] (0: let it choose).
    pub h_next: f64,
    /// Time of the last successful step [s].
    pub last_successful_time: f64,
    /// Relative tolerance from fmi2SetupExperiment, if defined.
    pub tolerance: Option<f64>,
    /// Status of the last fmi2DoStep.
    pub last_step_status: Fmi2Status,
}

impl Default for Core {
    fn default() -> Self {
        let settings = Settings::default();
        Self {
            phase: Phase::Instantiated,
            y: [settings.crank_angle_start, settings.crank_speed_start],
            settings,
            crank_torque: super::settings::crank_torque_start(),
            crank_torque_derivative: 0.0,
            clock: Clock::new(0.0),
            h_next: 0.0,
            last_successful_time: 0.0,
            tolerance: None,
            last_step_status: Fmi2Status::Ok,
        }
    }
}

/// One instance of the FMU.
pub struct Instance {
    name: String,
    logger: Box<dyn Logger>,
    categories: u32,
    core: Core,
    vehicle: Option<Vehicle>,
    outputs: Option<Snapshot>,
}

impl Instance {
    /// A new instance in state Instantiated. With `logging_on` every category is logged;
    /// without it every category but logEvents (warnings, discards, errors and fatal errors
    /// are always reported unless fmi2SetDebugLogging turns them off).
    pub fn new(name: &str, logger: Box<dyn Logger>, logging_on: bool) -> Self {
        let events = category_bit("logEvents").unwrap_or(0);
        let categories = if logging_on {
            ALL_CATEGORIES
        } else {
            ALL_CATEGORIES & !events
        };
        Self {
            name: name.to_owned(),
            logger,
            categories,
            core: Core::default(),
            vehicle: None,
            outputs: None,
        }
    }

    /// The instance name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The current state.
    pub fn phase(&self) -> Phase {
        self.core.phase
    }

    /// Everything an FMU state captures.
    pub fn core(&self) -> &Core {
        &self.core
    }

    /// Logs through the host's logger if the message's category is enabled.
    pub fn log(&self, status: Fmi2Status, message: &str) {
        let cat = category_of(status);
        if category_bit(cat).is_some_and(|b| self.categories & b != 0) {
            self.logger.log(status, cat, message);
        }
    }

    /// Moves to the Fatal state (after a caught panic).
    pub fn set_fatal(&mut self) {
        self.core.phase = Phase::Fatal;
    }

    /// Checks that `call` is allowed in the current state.
    pub fn check(&self, call: Call) -> CallResult {
        if self.core.phase == Phase::Fatal {
            return Err(Failure { status: Fmi2Status::Fatal, message: "the instance is in state Fatal after an earlier fatal error; only fmi2FreeInstance is allowed".into() });
        }
        if call == Call::ModelExchange {
            return Err(Failure::error(
                "model exchange is not implemented by this FMU (co-simulation only)",
            ));
        }
        if call == Call::CancelStep {
            return Err(Failure::error(
                "no step is ever in progress: fmi2DoStep is synchronous and never returns fmi2Pending",
            ));
        }
        if call.mask() & (self.core.phase as u32) == 0 {
            return Err(Failure::error(format!(
                "not allowed in state {}; allowed in: {}",
                self.core.phase.name(),
                call.allowed_states()
            )));
        }
        Ok(())
    }

    /// fmi2SetDebugLogging.
    pub fn set_debug_logging(&mut self, on: bool, categories: &[&str]) -> CallResult {
        let mut bits = 0;
        for c in categories {
            if *c == "logAll" {
                bits = ALL_CATEGORIES;
                continue;
            }
            bits |= category_bit(c).ok_or_else(|| {
                let valid: Vec<_> = LOG_CATEGORIES.iter().map(|(n, _)| *n).collect();
                Failure::error(format!(
                    "unknown log category `{c}`; valid categories are {}",
                    valid.join(", ")
                ))
            })?;
        }
        self.categories = match (on, categories.is_empty()) {
            (true, true) => ALL_CATEGORIES,
            (true, false) => bits,
            (false, true) => 0,
            (false, false) => self.categories & !bits,
        };
        Ok(())
    }

    /// fmi2SetupExperiment.
    pub fn setup_experiment(
        &mut self,
        tolerance: Option<f64>,
        start: f64,
        stop: Option<f64>,
    ) -> CallResult {
        if !start.is_finite() {
            return Err(Failure::error(format!(
                "startTime must be finite, got {start}"
            )));
        }
        if let Some(stop) = stop {
            if stop.is_nan() || stop < start {
                return Err(Failure::error(format!(
                    "stopTime must be >= startTime = {start}, got {stop}"
                )));
            }
        }
        if let Some(tol) = tolerance {
            if !(tol > 0.0 && tol < 1.0) {
                return Err(Failure::error(format!(
                    "tolerance must be in (0, 1), got {tol}"
                )));
            }
        }
        self.core.tolerance = tolerance;
        self.core.clock = Clock::new(start);
        self.core.last_successful_time = start;
        Ok(())
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> CallResult {
        self.core.phase = Phase::InitializationMode;
        self.outputs = None;
        Ok(())
    }

    fn initial_state(&self) -> [f64; 2] {
        let s = &self.core.settings;
        if s.prescribed_speed {
            [s.crank_angle_start, s.prescribed_crank_speed()]
        } else {
            [s.crank_angle_start, s.crank_speed_start]
        }
    }

    fn build_vehicle(settings: &Settings) -> CallResult<Vehicle> {
        settings.validate().map_err(Failure::error)?;
        Vehicle::new(settings.params.clone()).map_err(|e| Failure::error(e.to_string()))
    }

    /// fmi2ExitInitializationMode: validates the parameters and builds the vehicle.
    pub fn exit_initialization_mode(&mut self) -> CallResult {
        let vehicle = Self::build_vehicle(&self.core.settings)?;
        self.vehicle = Some(vehicle);
        self.core.y = self.initial_state();
        self.core.h_next = 0.0;
        self.core.last_successful_time = self.core.clock.time();
        self.core.last_step_status = Fmi2Status::Ok;
        self.core.phase = Phase::StepComplete;
        self.outputs = None;
        self.log(
            Fmi2Status::Ok,
            &format!(
                "initialised at t = {} s, crank angle {} rad, speed {} rad/s, {}",
                self.core.clock.time(),
                self.core.y[0],
                self.core.y[1],
                if self.core.settings.prescribed_speed {
                    "prescribed speed"
                } else {
                    "torque-driven"
                }
            ),
        );
        Ok(())
    }

    /// fmi2Terminate.
    pub fn terminate(&mut self) -> CallResult {
        self.core.phase = Phase::Terminated;
        Ok(())
    }

    /// fmi2Reset: back to Instantiated with every start value.
    pub fn reset(&mut self) -> CallResult {
        self.core = Core::default();
        self.vehicle = None;
        self.outputs = None;
        Ok(())
    }

    fn lookup(&self, base: BaseType, vr: u32) -> CallResult<&'static Variable> {
        variables::find(base, vr).ok_or_else(|| {
            let other = [BaseType::Real, BaseType::Integer, BaseType::Boolean]
                .into_iter()
                .filter_map(|b| variables::find(b, vr))
                .next()
                .map(|v| {
                    format!(
                        " (it is the {} variable `{}`)",
                        v.base_type().name(),
                        v.name
                    )
                })
                .unwrap_or_default();
            Failure::error(format!(
                "value reference {vr} is not a {} variable{other}; valid references are {}",
                base.name(),
                variables::vr_ranges(base)
            ))
        })
    }

    /// The outputs at the current time, state and input, computed on first use.
    fn outputs(&mut self) -> CallResult<Snapshot> {
        if let Some(s) = self.outputs {
            return Ok(s);
        }
        let built;
        let vehicle = match (&self.vehicle, self.core.phase) {
            (Some(v), _) if self.core.phase != Phase::InitializationMode => v,
            _ => {
                built = Self::build_vehicle(&self.core.settings).map_err(|f| {
                    Failure::error(format!("cannot compute the outputs: {}", f.message))
                })?;
                &built
            }
        };
        let y = if self.core.phase == Phase::InitializationMode {
            self.initial_state()
        } else {
            self.core.y
        };
        let snap = if self.core.settings.prescribed_speed {
            vehicle.snapshot(y[0], y[1], 0.0)
        } else {
            vehicle
                .snapshot_torque_driven(y[0], y[1], self.core.crank_torque)
                .map_err(|e| {
                    Failure::error(format!(
                        "cannot compute the outputs at t = {} s: {e}",
                        self.core.clock.time()
                    ))
                })?
        };
        self.outputs = Some(snap);
        Ok(snap)
    }

    /// fmi2GetReal.
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> CallResult {
        let vars = vrs
            .iter()
            .map(|&vr| self.lookup(BaseType::Real, vr))
            .collect::<CallResult<Vec<_>>>()?;
        for (var, out) in vars.into_iter().zip(values.iter_mut()) {
            *out = match var.access {
                Access::RealParameter { get, .. } => get(&self.core.settings),
                Access::RealInput => self.core.crank_torque,
                Access::RealOutput { get, .. } => get(&self.outputs()?),
                _ => unreachable!("lookup returned a Real variable"),
            };
        }
        Ok(())
    }

    /// fmi2GetInteger.
    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> CallResult {
        let vars = vrs
            .iter()
            .map(|&vr| self.lookup(BaseType::Integer, vr))
            .collect::<CallResult<Vec<_>>>()?;
        for (var, out) in vars.into_iter().zip(values.iter_mut()) {
            if let Access::IntegerParameter { get, .. } = var.access {
                *out = get(&self.core.settings);
            }
        }
        Ok(())
    }

    /// fmi2GetBoolean.
    pub fn get_boolean(&mut self, vrs: &[u32], values: &mut [bool]) -> CallResult {
        let vars = vrs
            .iter()
            .map(|&vr| self.lookup(BaseType::Boolean, vr))
            .collect::<CallResult<Vec<_>>>()?;
        for (var, out) in vars.into_iter().zip(values.iter_mut()) {
            if let Access::BooleanParameter { get, .. } = var.access {
                *out = get(&self.core.settings);
            }
        }
        Ok(())
    }

    /// fmi2GetString / fmi2SetString: there are no String variables.
    pub fn no_strings(&self, vrs: &[u32]) -> CallResult {
        match vrs.first() {
            None => Ok(()),
            Some(vr) => Err(Failure::error(format!(
                "value reference {vr} is not a String variable; this FMU has no String variables"
            ))),
        }
    }

    fn check_settable(&self, var: &Variable) -> CallResult {
        match var.access {
            Access::RealOutput { .. } => Err(Failure::error(format!(
                "`{}` (value reference {}) is an output; only inputs and parameters can be set",
                var.name, var.vr
            ))),
            Access::RealInput => Ok(()),
            _ if matches!(self.core.phase, Phase::Instantiated | Phase::InitializationMode) => Ok(()),
            _ => Err(Failure::error(format!(
                "parameter `{}` has variability fixed and cannot be set in state {}; set it before fmi2ExitInitializationMode",
                var.name,
                self.core.phase.name()
            ))),
        }
    }

    /// fmi2SetReal: all value references are checked before any value is set.
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        let mut vars = Vec::with_capacity(vrs.len());
        for (&vr, &x) in vrs.iter().zip(values) {
            let var = self.lookup(BaseType::Real, vr)?;
            self.check_settable(var)?;
            if matches!(var.access, Access::RealInput) && !x.is_finite() {
                return Err(Failure::error(format!(
                    "input `{}` must be finite, got {x}",
                    var.name
                )));
            }
            vars.push(var);
        }
        for (var, &x) in vars.into_iter().zip(values) {
            match var.access {
                Access::RealParameter { set, .. } => set(&mut self.core.settings, x),
                Access::RealInput => self.core.crank_torque = x,
                _ => unreachable!("checked settable"),
            }
        }
        self.outputs = None;
        Ok(())
    }

    /// fmi2SetInteger.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        let mut next = self.core.settings.clone();
        for (&vr, &x) in vrs.iter().zip(values) {
            let var = self.lookup(BaseType::Integer, vr)?;
            self.check_settable(var)?;
            if let Access::IntegerParameter { set, .. } = var.access {
                set(&mut next, x).map_err(Failure::error)?;
            }
        }
        self.core.settings = next;
        self.outputs = None;
        Ok(())
    }

    /// fmi2SetBoolean.
    pub fn set_boolean(&mut self, vrs: &[u32], values: &[bool]) -> CallResult {
        let mut next = self.core.settings.clone();
        for (&vr, &x) in vrs.iter().zip(values) {
            let var = self.lookup(BaseType::Boolean, vr)?;
            self.check_settable(var)?;
            if let Access::BooleanParameter { set, .. } = var.access {
                set(&mut next, x);
            }
        }
        self.core.settings = next;
        self.outputs = None;
        Ok(())
    }

    /// fmi2SetRealInputDerivatives: first derivatives of `crankTorque` only; the input is
    /// extrapolated linearly from the current communication point during the next steps.
    pub fn set_real_input_derivatives(
        &mut self,
        vrs: &[u32],
        orders: &[i32],
        values: &[f64],
    ) -> CallResult {
        for ((&vr, &order), &x) in vrs.iter().zip(orders).zip(values) {
            if vr != VR_CRANK_TORQUE {
                return Err(Failure::error(format!("value reference {vr} is not a Real input; the only input is crankTorque ({VR_CRANK_TORQUE})")));
            }
            if order != 1 {
                return Err(Failure::error(format!("derivative order {order} is not supported; only order 1 is (maxOutputDerivativeOrder and interpolation are first order)")));
            }
            if !x.is_finite() {
                return Err(Failure::error(format!(
                    "the derivative of crankTorque must be finite, got {x}"
                )));
            }
        }
        if let Some(&x) = values.get(..vrs.len()).and_then(|v| v.last()) {
            self.core.crank_torque_derivative = x;
        }
        Ok(())
    }

    /// fmi2DoStep: integrates from the current communication point to the next.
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
        let settings = &self.core.settings;
        if settings.prescribed_speed {
            let w = settings.prescribed_crank_speed();
            self.core.y = [settings.crank_angle_start + w * (t_end - clock.start), w];
        } else {
            let vehicle = self
                .vehicle
                .as_ref()
                .ok_or_else(|| Failure::error("no vehicle: the instance was not initialised"))?;
            let (u0, du) = (self.core.crank_torque, self.core.crank_torque_derivative);
            let rhs = |t: f64, y: &[f64; 2]| {
                vehicle
                    .crank_acceleration(y[0], y[1], u0 + du * (t - now))
                    .map(|a| [y[1], a])
            };
            let mut opts = solver::Options::default();
            if let Some(tol) = self.core.tolerance {
                opts.rtol = tol;
                opts.atol = tol * 1e-2;
            }
            match solver::integrate(rhs, now, self.core.y, t_end, self.core.h_next, &opts) {
                Ok(out) => {
                    self.core.y = out.y;
                    self.core.h_next = out.h_next;
                }
                Err(e) => {
                    let (t, y) = last_accepted(&e).unwrap_or((now, self.core.y.to_vec()));
                    if let [a, b] = y[..] {
                        self.core.y = [a, b];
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
        }
        self.core.clock = clock;
        self.core.last_successful_time = t_end;
        self.core.last_step_status = Fmi2Status::Ok;
        self.outputs = None;
        Ok(())
    }

    /// fmi2GetStatus(fmi2DoStepStatus).
    pub fn status(&self, kind: Fmi2StatusKind) -> CallResult<Fmi2Status> {
        match kind {
            Fmi2StatusKind::DoStepStatus => Ok(self.core.last_step_status),
            _ => Err(Failure::error(format!(
                "fmi2GetStatus answers fmi2DoStepStatus only, got {kind:?}"
            ))),
        }
    }

    /// fmi2GetRealStatus(fmi2LastSuccessfulTime).
    pub fn real_status(&self, kind: Fmi2StatusKind) -> CallResult<f64> {
        match kind {
            Fmi2StatusKind::LastSuccessfulTime => Ok(self.core.last_successful_time),
            _ => Err(Failure::error(format!(
                "fmi2GetRealStatus answers fmi2LastSuccessfulTime only, got {kind:?}"
            ))),
        }
    }

    /// fmi2GetBooleanStatus(fmi2Terminated): this FMU never asks to terminate.
    pub fn boolean_status(&self, kind: Fmi2StatusKind) -> CallResult<bool> {
        match kind {
            Fmi2StatusKind::Terminated => Ok(false),
            _ => Err(Failure::error(format!(
                "fmi2GetBooleanStatus answers fmi2Terminated only, got {kind:?}"
            ))),
        }
    }

    /// fmi2SetFMUstate / fmi2DeSerializeFMUstate then fmi2SetFMUstate: restores a saved core.
    pub fn restore(&mut self, core: &Core) -> CallResult {
        let vehicle = match core.phase {
            Phase::StepComplete | Phase::StepFailed | Phase::Terminated => {
                Some(Self::build_vehicle(&core.settings)?)
            }
            _ => None,
        };
        self.core = core.clone();
        self.vehicle = vehicle;
        self.outputs = None;
        Ok(())
    }
}

fn last_accepted(e: &solver::SolverError) -> Option<(f64, Vec<f64>)> {
    use solver::SolverError as S;
    match e {
        S::StepSizeTooSmall { t, y, .. }
        | S::NonFinite { t, y }
        | S::TooManySteps { t, y, .. }
        | S::Rhs { t, y, .. } => Some((*t, y.clone())),
        S::InvalidRequest(_) => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use std::cell::RefCell;
    use std::rc::Rc;

    #[derive(Clone, Default)]
    struct Captured(Rc<RefCell<Vec<(Fmi2Status, String, String)>>>);

    impl Logger for Captured {
        fn log(&self, status: Fmi2Status, category: &str, message: &str) {
            self.0
                .borrow_mut()
                .push((status, category.into(), message.into()));
        }
    }

    fn instance() -> (Instance, Captured) {
        let log = Captured::default();
        (Instance::new("test", Box::new(log.clone()), false), log)
    }

    #[test]
    fn wrong_state_is_refused_with_the_allowed_states() {
        let (inst, _) = instance();
        let f = inst.check(Call::DoStep).unwrap_err();
        assert_eq!(f.status, Fmi2Status::Error);
        assert!(f.message.contains("state Instantiated"), "{}", f.message);
        assert!(f.message.contains("StepComplete"), "{}", f.message);
    }

    #[test]
    fn unknown_value_reference_names_the_valid_ones() {
        let (mut inst, _) = instance();
        inst.enter_initialization_mode().unwrap();
        let mut v = [0.0];
        let f = inst.get_real(&[99], &mut v).unwrap_err();
        assert!(
            f.message.starts_with(
                "value reference 99 is not a Real variable; valid references are 0..=31"
            ),
            "{}",
            f.message
        );
        let f = inst.get_real(&[100], &mut v).unwrap_err();
        assert!(
            f.message.contains("Integer variable `strips`"),
            "{}",
            f.message
        );
    }

    #[test]
    fn parameters_read_back_and_reset_restores_starts() {
        let (mut inst, _) = instance();
        inst.set_real(&[12], &[0.2]).unwrap();
        inst.set_boolean(&[200], &[true]).unwrap();
        inst.enter_initialization_mode().unwrap();
        let mut v = [0.0];
        inst.get_real(&[12], &mut v).unwrap();
        assert_eq!(v[0], 0.2);
        inst.reset().unwrap();
        assert_eq!(inst.core(), &Core::default());
    }

    #[test]
    fn outputs_cannot_be_set_and_fixed_parameters_only_before_initialisation() {
        let (mut inst, _) = instance();
        let f = inst.set_real(&[59], &[1.0]).unwrap_err();
        assert!(
            f.message
                .contains("`lift` (value reference 59) is an output"),
            "{}",
            f.message
        );
        inst.core.phase = Phase::StepComplete;
        let f = inst.set_real(&[12], &[1.0]).unwrap_err();
        assert!(
            f.message.contains("cannot be set in state StepComplete"),
            "{}",
            f.message
        );
        inst.set_real(&[VR_CRANK_TORQUE], &[0.01]).unwrap();
        assert!(inst.set_real(&[VR_CRANK_TORQUE], &[f64::NAN]).is_err());
    }

    #[test]
    fn invalid_parameters_are_refused_at_exit_with_the_model_message() {
        let (mut inst, _) = instance();
        inst.set_real(&[12], &[f64::NAN]).unwrap();
        inst.enter_initialization_mode().unwrap();
        let f = inst.exit_initialization_mode().unwrap_err();
        assert!(f.message.contains("aero.chord"), "{}", f.message);
        assert_eq!(inst.phase(), Phase::InitializationMode);
    }

    #[test]
    fn debug_logging_categories_are_honoured() {
        let (mut inst, log) = instance();
        inst.log(Fmi2Status::Ok, "hidden");
        inst.log(Fmi2Status::Error, "shown");
        assert_eq!(log.0.borrow().len(), 1);
        inst.set_debug_logging(true, &["logEvents"]).unwrap();
        inst.log(Fmi2Status::Ok, "shown");
        inst.log(Fmi2Status::Error, "hidden");
        assert_eq!(log.0.borrow().len(), 2);
        assert_eq!(log.0.borrow()[1].1, "logEvents");
        let f = inst.set_debug_logging(true, &["logNothing"]).unwrap_err();
        assert!(
            f.message.contains("unknown log category `logNothing`"),
            "{}",
            f.message
        );
    }

    #[test]
    fn clock_counts_steps_and_absorbs_host_rounding() {
        let mut c = Clock::new(0.0);
        for k in 1..=1000u32 {
            let next = f64::from(k) * 1e-3;
            c = c.advanced(next - c.time());
        }
        assert_eq!(c.n, 1000);
        assert_eq!(c.time(), 1000.0 * 1e-3);
    }

    #[test]
    fn prescribed_speed_steps_need_no_physics_to_advance_the_crank() {
        let (mut inst, _) = instance();
        inst.set_boolean(&[200], &[true]).unwrap();
        inst.setup_experiment(None, 0.0, None).unwrap();
        inst.enter_initialization_mode().unwrap();
        inst.exit_initialization_mode().unwrap();
        inst.do_step(0.0, 0.1).unwrap();
        let w = std::f64::consts::TAU * 3.5;
        assert_eq!(inst.core().y, [w * 0.1, w]);
        let f = inst.do_step(0.5, 0.1).unwrap_err();
        assert!(
            f.message
                .contains("currentCommunicationPoint 0.5 does not match the instance's time 0.1"),
            "{}",
            f.message
        );
        assert!(inst.do_step(0.1, 0.0).is_err());
    }
}
