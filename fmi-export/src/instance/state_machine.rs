//! The state machines of FMI 2.0 and FMI 3.0: the phases as bits and the calls with the
//! phases each is allowed in, per standard.

use crate::types::Fmi2Type;

pub use crate::standard::Standard;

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
    /// fmi2DoStep returned fmi2Discard (FMI 2.0 only: FMI 3.0 has no such state, an fmi3Discard
    /// of fmi3DoStep leaves the FMU in Step Mode at the time before the call, section 2.2.3).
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
    /// fmi2FreeInstance are allowed; fmi2SetFMUstate or fmi2Reset leave it. FMI 3.0 has no
    /// such state: an fmi3Error leads to Terminated.
    Error = 256,
    /// FMI 3.0: between fmi3EnterConfigurationMode and fmi3ExitConfigurationMode (only
    /// structural parameters may be set).
    ConfigurationMode = 512,
}

/// The states an instance of each interface and standard can be in, in the order messages
/// list them.
pub(super) fn phases_of(kind: Fmi2Type, standard: Standard) -> &'static [Phase] {
    match (kind, standard) {
        (Fmi2Type::CoSimulation, Standard::Fmi3) => &[
            Phase::Instantiated,
            Phase::ConfigurationMode,
            Phase::InitializationMode,
            Phase::StepComplete,
            Phase::Terminated,
        ],
        (Fmi2Type::ModelExchange, Standard::Fmi3) => &[
            Phase::Instantiated,
            Phase::ConfigurationMode,
            Phase::InitializationMode,
            Phase::EventMode,
            Phase::ContinuousTimeMode,
            Phase::Terminated,
        ],
        (Fmi2Type::CoSimulation, Standard::Fmi2) => &[
            Phase::Instantiated,
            Phase::InitializationMode,
            Phase::StepComplete,
            Phase::StepFailed,
            Phase::Terminated,
            Phase::Error,
        ],
        (Fmi2Type::ModelExchange, Standard::Fmi2) => &[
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
    /// The standard's name of the state (FMI 3.0 calls StepComplete StepMode).
    pub fn name_in(self, standard: Standard) -> &'static str {
        match (self, standard) {
            (Phase::StepComplete, Standard::Fmi3) => "StepMode",
            _ => self.name(),
        }
    }

    /// FMI 3.0: the section of the standard that lists the calls allowed in this state (the
    /// rule a refusal in it names).
    pub fn section3(self) -> &'static str {
        match self {
            Phase::Instantiated => "2.3.2",
            Phase::InitializationMode => "2.3.3",
            Phase::EventMode => "2.3.5",
            Phase::ConfigurationMode => "2.3.6",
            Phase::Terminated => "2.3.8",
            Phase::ContinuousTimeMode => "3.2.1",
            Phase::StepComplete => "4.2.1",
            // Not FMI 3.0 states: FMU State Settable (every state) is 2.3.1.
            Phase::StepFailed | Phase::Error | Phase::Fatal => "2.3.1",
        }
    }

    /// The name of the state in FMI 2.0.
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
            Phase::ConfigurationMode => "ConfigurationMode",
        }
    }

    /// The state as a byte (for serialized FMU states): its bit, Error stored as 0 and
    /// ConfigurationMode as 3 (a byte no bit is).
    pub fn to_byte(self) -> u8 {
        match self {
            Phase::Error => 0,
            Phase::ConfigurationMode => 3,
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
            Phase::ConfigurationMode,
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
const CONF: u32 = Phase::ConfigurationMode as u32;
const ANY_ALIVE: u32 = INST | INIT | DONE | FAIL | TERM | EVNT | CONT | ERR | CONF;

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
    /// fmi3EnterConfigurationMode (FMI 3.0).
    EnterConfigurationMode,
    /// fmi3ExitConfigurationMode (FMI 3.0).
    ExitConfigurationMode,
    /// fmi3EnterStepMode (FMI 3.0, co-simulation with event mode: never allowed here).
    EnterStepMode,
    /// fmi3GetNumberOfContinuousStates and fmi3GetNumberOfEventIndicators (FMI 3.0).
    GetNumberOf,
    /// fmi3GetNumberOfVariableDependencies and fmi3GetVariableDependencies (FMI 3.0).
    GetVariableDependencies,
    /// A function of FMI 3.0 for what this FMU does not have (clocks, Binary variables,
    /// adjoint derivatives, model partitions, Float32 and the integer types it has no
    /// variable of): allowed in every state, it refuses with a message.
    NotProvided,
}

impl Call {
    /// The states in which the call is allowed in a standard.
    #[inline]
    pub fn mask_in(self, standard: Standard) -> u32 {
        match standard {
            Standard::Fmi2 => self.mask_fmi2(),
            Standard::Fmi3 => self.mask_fmi3(),
        }
    }

    /// FMI 3.0.2, table by table: a call is allowed in a state when the state's section lists
    /// it among its allowed calls or its functions influencing equations, or when a super
    /// state does (FMU State Settable, 2.3.1: every state; Initialized, 2.3.4: Event Mode,
    /// Continuous-Time Mode and Step Mode). The states: Instantiated 2.3.2, Initialization
    /// Mode 2.3.3, Event Mode 2.3.5, Configuration Mode 2.3.6, Terminated 2.3.8,
    /// Continuous-Time Mode 3.2.1, Step Mode 4.2.1. Narrowed to what this FMU has: no event
    /// mode in co-simulation, no clocks, no tunable structural parameters (so no
    /// Reconfiguration Mode). There is no StepDiscarded state (an fmi3Discard leaves the FMU
    /// where it was, 2.2.3) and no Error state: an fmi3Error leads to Terminated (2.3.1).
    /// Which variables a set may set in a state is checked by value (`check_settable`).
    #[inline]
    fn mask_fmi3(self) -> u32 {
        const ANY: u32 = INST | CONF | INIT | DONE | TERM | EVNT | CONT;
        match self {
            // 2.3.1: FMU State Settable, every state. The functions this FMU does not have
            // (clocks, Binary, partitions, per-element dependencies) refuse with a reason.
            Call::SetDebugLogging | Call::Reset | Call::NotProvided => ANY,
            Call::GetVariableDependencies => ANY,
            Call::GetFmuState
            | Call::SetFmuState
            | Call::FreeFmuState
            | Call::SerializedFmuStateSize
            | Call::SerializeFmuState
            | Call::DeSerializeFmuState => ANY,
            // 2.3.2 (Instantiated) and 2.3.5 (Event Mode), model exchange only: "This
            // function can only be called in Model Exchange".
            Call::GetNumberOf => INST | EVNT,
            // 2.3.2; from Event Mode or Step Mode only with tunable structural parameters
            // (2.3.5, 4.2.1), which this FMU has not.
            Call::EnterConfigurationMode => INST,
            // 2.3.6.
            Call::ExitConfigurationMode => CONF,
            Call::SetupExperiment | Call::EnterInitializationMode => INST,
            // 2.3.3.
            Call::ExitInitializationMode => INIT,
            // 2.3.4: the super state Initialized.
            Call::Terminate => DONE | EVNT | CONT,
            // Instantiated (start values, 2.3.2), 2.3.3, 2.3.5, 3.2.1, 4.2.1, 2.3.8; not
            // Configuration Mode (2.3.6 lists only fmi3Set{VariableType} of structural
            // parameters and fmi3ExitConfigurationMode).
            Call::GetReal | Call::GetInteger | Call::GetBoolean | Call::GetString => {
                INST | INIT | DONE | TERM | EVNT | CONT
            }
            // 2.3.2, 2.3.6 (structural parameters), 2.3.3, 2.3.5, 3.2.1 (continuous inputs and
            // continuous-time states only: no Int32 or Boolean), 4.2.1; not Terminated.
            Call::SetReal => INST | CONF | INIT | DONE | EVNT | CONT,
            Call::SetInteger | Call::SetBoolean | Call::SetString => {
                INST | CONF | INIT | DONE | EVNT
            }
            // 2.3.3, 2.3.5, 3.2.1, 4.2.1, 2.3.8.
            Call::GetDirectionalDerivative => INIT | DONE | TERM | EVNT | CONT,
            Call::SetRealInputDerivatives => 0,
            // fmi3GetOutputDerivatives: 4.2.1 and 2.3.8.
            Call::GetRealOutputDerivatives => DONE | TERM,
            // 4.2.1.
            Call::DoStep => DONE,
            Call::CancelStep | Call::GetStatus | Call::EnterStepMode => 0,
            // 3.2.1 (from Step Mode only with event mode in co-simulation).
            Call::EnterEventMode => CONT,
            // fmi3UpdateDiscreteStates and fmi3EnterContinuousTimeMode: 2.3.5.
            Call::NewDiscreteStates => EVNT,
            Call::EnterContinuousTimeMode => EVNT,
            // 3.2.1.
            Call::CompletedIntegratorStep => CONT,
            // 3.2.1 only: Event Mode (2.3.5) does not list fmi3SetTime (FMI 2.0 did).
            Call::SetTime => CONT,
            Call::SetContinuousStates => CONT,
            // 2.3.3, 2.3.5, 3.2.1, 2.3.8 (fmi3GetNominalsOfContinuousStates also in the
            // super state Initialized, 2.3.4).
            Call::GetEventIndicators
            | Call::GetContinuousStates
            | Call::GetDerivatives
            | Call::GetNominalsOfContinuousStates => INIT | EVNT | CONT | TERM,
        }
    }

    #[inline]
    fn mask_fmi2(self) -> u32 {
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
            Call::EnterConfigurationMode
            | Call::ExitConfigurationMode
            | Call::EnterStepMode
            | Call::GetNumberOf
            | Call::GetVariableDependencies
            | Call::NotProvided => 0,
        }
    }

    /// The interface the call belongs to.
    #[inline]
    pub fn interface(self) -> Interface {
        match self {
            Call::SetRealInputDerivatives
            | Call::GetRealOutputDerivatives
            | Call::DoStep
            | Call::CancelStep
            | Call::GetStatus
            | Call::EnterStepMode => Interface::CoSimulation,
            Call::EnterEventMode
            | Call::NewDiscreteStates
            | Call::EnterContinuousTimeMode
            | Call::CompletedIntegratorStep
            | Call::SetTime
            | Call::SetContinuousStates
            | Call::GetDerivatives
            | Call::GetEventIndicators
            | Call::GetContinuousStates
            | Call::GetNominalsOfContinuousStates
            | Call::GetNumberOf => Interface::ModelExchange,
            _ => Interface::Common,
        }
    }

    /// Names of the states of an instance of `kind` and `standard` in which the call is
    /// allowed, for messages.
    pub fn allowed_states_in(self, kind: Fmi2Type, standard: Standard) -> String {
        let m = self.mask_in(standard);
        let names: Vec<_> = phases_of(kind, standard)
            .iter()
            .filter(|p| m & (**p as u32) != 0)
            .map(|p| p.name_in(standard))
            .collect();
        if names.is_empty() {
            "none".into()
        } else {
            names.join(", ")
        }
    }
}
