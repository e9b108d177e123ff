//! One FMU instance: the FMI 2.0 state machines of model exchange and co-simulation, the
//! step bookkeeping, the integrator calls and the get/set dispatch through the model's
//! variable table. Safe Rust: the C side lives in `exports.rs`.

use crate::model::{Model, States};
use crate::types::{Fmi2EventInfo, Fmi2Status, Fmi2StatusKind, Fmi2Type, FMI2_FALSE};
use crate::variables::{Access, BaseType, Table, Variable};

/// The states of the FMI 2.0 state machines (model exchange: FMI 2.0.4 section 3.2.3,
/// co-simulation: section 4.2.4), as bits.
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
    /// Model exchange: after fmi2ExitInitializationMode or fmi2EnterEventMode.
    EventMode = 64,
    /// Model exchange: after fmi2EnterContinuousTimeMode.
    ContinuousTimeMode = 128,
    /// A call returned fmi2Error (FMI 2.0.4 sections 2.1.3, 3.2.3, 4.2.4): only the get
    /// functions, the FMU-state functions, fmi2SetDebugLogging, fmi2Reset and
    /// fmi2FreeInstance are allowed; fmi2SetFMUstate or fmi2Reset leave it.
    Error = 256,
}

/// The states an instance of each interface can be in, in the order messages list them.
fn phases_of(kind: Fmi2Type) -> &'static [Phase] {
    match kind {
        Fmi2Type::CoSimulation => &[
            Phase::Instantiated,
            Phase::InitializationMode,
            Phase::StepComplete,
            Phase::StepFailed,
            Phase::Terminated,
            Phase::Error,
        ],
        Fmi2Type::ModelExchange => &[
            Phase::Instantiated,
            Phase::InitializationMode,
            Phase::EventMode,
            Phase::ContinuousTimeMode,
            Phase::Terminated,
            Phase::Error,
        ],
    }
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
            Phase::EventMode => "EventMode",
            Phase::ContinuousTimeMode => "ContinuousTimeMode",
            Phase::Error => "Error",
        }
    }

    /// The state as a byte (for serialized FMU states); Error, stored as 0.
    pub fn to_byte(self) -> u8 {
        match self {
            Phase::Error => 0,
            p => p as u8,
        }
    }

    /// The state of a byte; `None` for Fatal, which is never saved, and unknown bytes.
    pub fn from_byte(b: u8) -> Option<Phase> {
        [
            Phase::Instantiated,
            Phase::InitializationMode,
            Phase::StepComplete,
            Phase::StepFailed,
            Phase::Terminated,
            Phase::EventMode,
            Phase::ContinuousTimeMode,
            Phase::Error,
        ]
        .into_iter()
        .find(|p| p.to_byte() == b)
    }
}

const INST: u32 = Phase::Instantiated as u32;
const INIT: u32 = Phase::InitializationMode as u32;
const DONE: u32 = Phase::StepComplete as u32;
const FAIL: u32 = Phase::StepFailed as u32;
const TERM: u32 = Phase::Terminated as u32;
const EVNT: u32 = Phase::EventMode as u32;
const CONT: u32 = Phase::ContinuousTimeMode as u32;
const ERR: u32 = Phase::Error as u32;
const ANY_ALIVE: u32 = INST | INIT | DONE | FAIL | TERM | EVNT | CONT | ERR;

/// Which interface a function belongs to.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum Interface {
    /// Both model exchange and co-simulation.
    Common,
    /// Model exchange only.
    ModelExchange,
    /// Co-simulation only.
    CoSimulation,
}

/// Every FMI 2.0 function that takes an instance, with the states it is allowed in (the
/// state tables of FMI 2.0.4 sections 3.2.3 and 4.2.4, as the `MASK_fmi2*` of the
/// Modelica Association's Reference FMUs write them; the two interfaces' states are
/// distinct bits, so one mask serves both). In state Error the table allows the get
/// functions (for diagnosis), the FMU-state functions, fmi2SetDebugLogging, fmi2Reset and
/// fmi2FreeInstance; in state Fatal only fmi2FreeInstance.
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
    /// fmi2EnterEventMode.
    EnterEventMode,
    /// fmi2NewDiscreteStates.
    NewDiscreteStates,
    /// fmi2EnterContinuousTimeMode.
    EnterContinuousTimeMode,
    /// fmi2CompletedIntegratorStep.
    CompletedIntegratorStep,
    /// fmi2SetTime.
    SetTime,
    /// fmi2SetContinuousStates.
    SetContinuousStates,
    /// fmi2GetDerivatives.
    GetDerivatives,
    /// fmi2GetEventIndicators.
    GetEventIndicators,
    /// fmi2GetContinuousStates.
    GetContinuousStates,
    /// fmi2GetNominalsOfContinuousStates.
    GetNominalsOfContinuousStates,
}

impl Call {
    /// The states in which the call is allowed.
    pub fn mask(self) -> u32 {
        match self {
            Call::SetDebugLogging => ANY_ALIVE,
            Call::SetupExperiment | Call::EnterInitializationMode => INST,
            Call::ExitInitializationMode => INIT,
            Call::Terminate => DONE | FAIL | EVNT | CONT,
            Call::Reset => ANY_ALIVE,
            Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString => {
                INIT | DONE | FAIL | TERM | EVNT | CONT | ERR
            }
            Call::SetReal => INST | INIT | DONE | EVNT | CONT,
            Call::SetInteger | Call::SetBoolean | Call::SetString => INST | INIT | DONE | EVNT,
            Call::GetFmuState
            | Call::SetFmuState
            | Call::FreeFmuState
            | Call::SerializedFmuStateSize
            | Call::SerializeFmuState
            | Call::DeSerializeFmuState => ANY_ALIVE,
            Call::GetDirectionalDerivative => INIT | DONE | FAIL | TERM | EVNT | CONT | ERR,
            Call::SetRealInputDerivatives => INST | INIT | DONE,
            Call::GetRealOutputDerivatives => DONE | FAIL | TERM | ERR,
            Call::DoStep => DONE,
            Call::CancelStep => 0,
            Call::GetStatus => DONE | FAIL | TERM,
            Call::EnterEventMode => EVNT | CONT,
            Call::NewDiscreteStates => EVNT,
            Call::EnterContinuousTimeMode => EVNT,
            Call::CompletedIntegratorStep => CONT,
            Call::SetTime => EVNT | CONT,
            Call::SetContinuousStates => CONT,
            Call::GetEventIndicators | Call::GetContinuousStates => INIT | EVNT | CONT | TERM | ERR,
            Call::GetDerivatives => INIT | EVNT | CONT | TERM | ERR,
            Call::GetNominalsOfContinuousStates => INST | EVNT | CONT | TERM | ERR,
        }
    }

    /// The interface the call belongs to.
    pub fn interface(self) -> Interface {
        match self {
            Call::SetRealInputDerivatives
            | Call::GetRealOutputDerivatives
            | Call::DoStep
            | Call::CancelStep
            | Call::GetStatus => Interface::CoSimulation,
            Call::EnterEventMode
            | Call::NewDiscreteStates
            | Call::EnterContinuousTimeMode
            | Call::CompletedIntegratorStep
            | Call::SetTime
            | Call::SetContinuousStates
            | Call::GetDerivatives
            | Call::GetEventIndicators
            | Call::GetContinuousStates
            | Call::GetNominalsOfContinuousStates => Interface::ModelExchange,
            _ => Interface::Common,
        }
    }

    /// Names of the states of an instance of `kind` in which the call is allowed, for
    /// messages.
    pub fn allowed_states(self, kind: Fmi2Type) -> String {
        let m = self.mask();
        let names: Vec<_> = phases_of(kind)
            .iter()
            .filter(|p| m & (**p as u32) != 0)
            .map(|p| p.name())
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

    /// An fmi2Discard with a message (the call did nothing; the state is unchanged).
    pub fn discard(message: impl Into<String>) -> Self {
        Self {
            status: Fmi2Status::Discard,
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
    /// A clock at `start` with no step taken.
    pub fn new(start: f64) -> Self {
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
    pub fn advanced(&self, h: f64) -> Clock {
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
        }
    }
}

impl<M: Model> Core<M> {
    /// Checks a restored or deserialised core by content, as set values are checked: finite
    /// inputs, input derivatives, states and times, a valid tolerance, a step status that
    /// fits the state, and settings that build the model in every state after
    /// initialisation. The first violation is returned.
    pub fn validate_content(&self) -> Result<(), String> {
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
        if !matches!(
            self.phase,
            Phase::Instantiated | Phase::InitializationMode | Phase::Error
        ) {
            M::build(&self.settings).map(drop)?;
        }
        Ok(())
    }
}

/// The variable table of a model.
pub fn table<M: Model>() -> Table<M::Settings, M::Outputs> {
    Table(M::variables())
}

/// One instance of the FMU.
pub struct Instance<M: Model> {
    name: String,
    kind: Fmi2Type,
    logger: Box<dyn Logger>,
    categories: u32,
    core: Core<M>,
    model: Option<M>,
    outputs: Option<M::Outputs>,
    /// The derivative at the end of the last fmi2DoStep, reused as the first stage of the next
    /// when time, states and inputs are bit-for-bit those it was evaluated at.
    fsal: Fsal<M::States>,
}

/// The last stage of an integration and where it was evaluated (time, states, inputs).
struct Fsal<X> {
    at: Option<(f64, X, X)>,
    inputs: Vec<f64>,
}

impl<X: crate::model::States> Fsal<X> {
    fn empty() -> Self {
        Self {
            at: None,
            inputs: Vec::new(),
        }
    }

    /// The stored derivative if it was evaluated at exactly (t, x, u).
    fn get(&self, t: f64, x: &X, u: &[f64]) -> Option<X> {
        let same = |a: &[f64], b: &[f64]| {
            a.len() == b.len() && a.iter().zip(b).all(|(p, q)| p.to_bits() == q.to_bits())
        };
        match &self.at {
            Some((tc, xc, dx))
                if tc.to_bits() == t.to_bits()
                    && same(xc.as_slice(), x.as_slice())
                    && same(&self.inputs, u) =>
            {
                Some(*dx)
            }
            _ => None,
        }
    }
}

impl<M: Model> Instance<M> {
    /// A new co-simulation instance in state Instantiated; see [`Instance::with_type`].
    pub fn new(name: &str, logger: Box<dyn Logger>, logging_on: bool) -> Self {
        Self::with_type(name, Fmi2Type::CoSimulation, logger, logging_on)
    }

    /// A new instance of `kind` in state Instantiated. With `logging_on` every category is
    /// logged; without it every category but logEvents (warnings, discards, errors and fatal
    /// errors are always reported unless fmi2SetDebugLogging turns them off).
    pub fn with_type(
        name: &str,
        kind: Fmi2Type,
        logger: Box<dyn Logger>,
        logging_on: bool,
    ) -> Self {
        let events = category_bit("logEvents").unwrap_or(0);
        let categories = if logging_on {
            ALL_CATEGORIES
        } else {
            ALL_CATEGORIES & !events
        };
        Self {
            name: name.to_owned(),
            kind,
            logger,
            categories,
            core: Core::default(),
            model: None,
            outputs: None,
            fsal: Fsal::empty(),
        }
    }

    /// The instance name.
    pub fn name(&self) -> &str {
        &self.name
    }

    /// The interface the instance was created for.
    pub fn kind(&self) -> Fmi2Type {
        self.kind
    }

    /// The current state.
    pub fn phase(&self) -> Phase {
        self.core.phase
    }

    /// Everything an FMU state captures.
    pub fn core(&self) -> &Core<M> {
        &self.core
    }

    /// The current time: the communication time (co-simulation) or the time of
    /// fmi2SetTime (model exchange) [s].
    pub fn time(&self) -> f64 {
        match self.kind {
            Fmi2Type::CoSimulation => self.core.clock.time(),
            Fmi2Type::ModelExchange => self.core.time,
        }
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

    /// The state after a call returned `status`: fmi2Error moves to Error, fmi2Fatal to
    /// Fatal (FMI 2.0.4 section 2.1.3); other statuses leave the state as the call set it.
    pub fn after_status(&mut self, status: Fmi2Status) {
        match status {
            Fmi2Status::Fatal => self.core.phase = Phase::Fatal,
            Fmi2Status::Error if self.core.phase != Phase::Fatal => {
                self.core.phase = Phase::Error;
                self.outputs = None;
            }
            _ => {}
        }
    }

    /// Checks that `call` is allowed for this instance's interface and in the current state.
    pub fn check(&self, call: Call) -> CallResult {
        if self.core.phase == Phase::Fatal {
            return Err(Failure { status: Fmi2Status::Fatal, message: "the instance is in state Fatal after an earlier fatal error; only fmi2FreeInstance is allowed".into() });
        }
        match (call.interface(), self.kind) {
            (Interface::ModelExchange, Fmi2Type::CoSimulation) => {
                return Err(Failure::error(
                    "a model-exchange function; this instance was instantiated for co-simulation (fmi2CoSimulation)",
                ))
            }
            (Interface::CoSimulation, Fmi2Type::ModelExchange) => {
                return Err(Failure::error(
                    "a co-simulation function; this instance was instantiated for model exchange (fmi2ModelExchange)",
                ))
            }
            _ => {}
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
                call.allowed_states(self.kind)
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
        self.core.time = start;
        self.core.last_successful_time = start;
        Ok(())
    }

    /// fmi2EnterInitializationMode.
    pub fn enter_initialization_mode(&mut self) -> CallResult {
        self.core.phase = Phase::InitializationMode;
        self.outputs = None;
        Ok(())
    }

    /// fmi2ExitInitializationMode: validates the settings and builds the model; co-simulation
    /// goes to StepComplete, model exchange to EventMode.
    pub fn exit_initialization_mode(&mut self) -> CallResult {
        let model = M::build(&self.core.settings).map_err(Failure::error)?;
        self.core.x = M::initial_states(&self.core.settings);
        self.core.h_next = 0.0;
        self.core.last_successful_time = self.core.clock.time();
        self.core.last_step_status = Fmi2Status::Ok;
        self.core.phase = match self.kind {
            Fmi2Type::CoSimulation => Phase::StepComplete,
            Fmi2Type::ModelExchange => Phase::EventMode,
        };
        self.outputs = None;
        self.log(
            Fmi2Status::Ok,
            &format!(
                "initialised at t = {} s, {}",
                self.time(),
                model.describe(&self.core.x)
            ),
        );
        self.model = Some(model);
        self.fsal.at = None;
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
        self.model = None;
        self.fsal.at = None;
        self.outputs = None;
        Ok(())
    }

    fn lookup(
        &self,
        base: BaseType,
        vr: u32,
    ) -> CallResult<&'static Variable<M::Settings, M::Outputs>> {
        let t = table::<M>();
        t.find(base, vr).ok_or_else(|| {
            let other = [BaseType::Real, BaseType::Integer, BaseType::Boolean]
                .into_iter()
                .filter_map(|b| t.find(b, vr))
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
                t.vr_ranges(base)
            ))
        })
    }

    /// The model and the states to evaluate: in initialization mode a model built from the
    /// current settings and the initial states, else the built model and the current states.
    fn with_model<T>(
        &self,
        what: &str,
        f: impl FnOnce(&M, &M::States) -> Result<T, String>,
    ) -> CallResult<T> {
        let t = self.time();
        let r = match (&self.model, self.core.phase) {
            (Some(m), p) if p != Phase::InitializationMode => f(m, &self.core.x),
            _ => {
                let m = M::build(&self.core.settings)
                    .map_err(|e| Failure::error(format!("cannot compute the {what}: {e}")))?;
                f(&m, &M::initial_states(&self.core.settings))
            }
        };
        r.map_err(|e| Failure::error(format!("cannot compute the {what} at t = {t} s: {e}")))
    }

    /// The outputs at the current time, state and input, computed on first use.
    fn outputs(&mut self) -> CallResult<M::Outputs> {
        if let Some(s) = &self.outputs {
            return Ok(s.clone());
        }
        let (t, u) = (self.time(), self.core.inputs.clone());
        let out = self.with_model("outputs", |m, x| m.outputs(t, x, &u))?;
        self.outputs = Some(out.clone());
        Ok(out)
    }

    /// fmi2GetReal.
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> CallResult {
        let vars = vrs
            .iter()
            .map(|&vr| self.lookup(BaseType::Real, vr))
            .collect::<CallResult<Vec<_>>>()?;
        let t = table::<M>();
        for (var, out) in vars.into_iter().zip(values.iter_mut()) {
            *out = match var.access {
                Access::RealParameter { get, .. } => get(&self.core.settings),
                Access::RealInput { .. } => {
                    let i = t.input_position(var.vr).expect("an input of the table");
                    self.core.inputs[i]
                }
                Access::RealOutput { get, .. } | Access::RealDerivative { get, .. } => {
                    get(&self.outputs()?)
                }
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

    fn check_settable(&self, var: &Variable<M::Settings, M::Outputs>) -> CallResult {
        match var.access {
            Access::RealOutput { .. } | Access::RealDerivative { .. } => Err(Failure::error(format!(
                "`{}` (value reference {}) is {}; only inputs and parameters can be set",
                var.name, var.vr,
                if matches!(var.access, Access::RealOutput { .. }) { "an output" } else { "a calculated local" }
            ))),
            Access::RealInput { .. } => Ok(()),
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
            if matches!(var.access, Access::RealInput { .. }) && !x.is_finite() {
                return Err(Failure::error(format!(
                    "input `{}` must be finite, got {x}",
                    var.name
                )));
            }
            vars.push(var);
        }
        let t = table::<M>();
        for (var, &x) in vars.into_iter().zip(values) {
            match var.access {
                Access::RealParameter { set, .. } => set(&mut self.core.settings, x),
                Access::RealInput { .. } => {
                    let i = t.input_position(var.vr).expect("an input of the table");
                    self.core.inputs[i] = x;
                }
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
            let Some(i) = t.input_position(vr) else {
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
        let mut evaluations = 0u64;
        let rhs = |t: f64, x: &M::States| {
            evaluations += 1;
            if evaluations > budget {
                return Err(format!("work budget exhausted ({budget} right-hand-side evaluations per fmi2DoStep); retry with a shorter communication step"));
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
        let result =
            M::States::integrate_from(rhs, now, self.core.x, f0, t_end, self.core.h_next, &opts);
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

    // -----------------------------------------------------------------------------------
    // Model exchange

    fn check_length(&self, what: &str, n: usize, expected: usize) -> CallResult {
        if n == expected {
            Ok(())
        } else {
            Err(Failure::error(format!(
                "{what} is {n}; this FMU has {expected}"
            )))
        }
    }

    /// fmi2EnterEventMode.
    pub fn enter_event_mode(&mut self) -> CallResult {
        self.core.phase = Phase::EventMode;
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
    pub fn completed_integrator_step(&mut self) -> CallResult<(bool, bool)> {
        Ok((false, false))
    }

    /// fmi2SetTime.
    pub fn set_time(&mut self, t: f64) -> CallResult {
        if !t.is_finite() {
            return Err(Failure::error(format!("time must be finite, got {t}")));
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

    /// fmi2SetFMUstate / fmi2DeSerializeFMUstate then fmi2SetFMUstate: restores a saved core.
    pub fn restore(&mut self, core: &Core<M>) -> CallResult {
        core.validate_content()
            .map_err(|e| Failure::error(format!("the FMU state is invalid: {e}")))?;
        if !phases_of(self.kind).contains(&core.phase) {
            return Err(Failure::error(format!(
                "the FMU state is in state {}, which a {} instance cannot be in",
                core.phase.name(),
                match self.kind {
                    Fmi2Type::CoSimulation => "co-simulation",
                    Fmi2Type::ModelExchange => "model-exchange",
                }
            )));
        }
        let model = match core.phase {
            Phase::Instantiated | Phase::InitializationMode => None,
            // A state saved in Error may hold settings that never built.
            Phase::Error => M::build(&core.settings).ok(),
            _ => Some(M::build(&core.settings).map_err(Failure::error)?),
        };
        self.core = core.clone();
        self.model = model;
        self.fsal.at = None;
        self.outputs = None;
        Ok(())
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
