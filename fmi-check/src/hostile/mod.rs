//! A hostile host: random call sequences, legal and illegal, through the exported C
//! functions of an FMU, each checked against an independent transcript of the standard's
//! state tables: FMI 2.0.4 sections 3.2.3 and 4.2.4, with the error and fatal states of
//! 2.1.3 ([`allowed`]), and FMI 3.0.2 read table by table, sections 2.3, 3.2.1 and 4.2.1
//! ([`allowed3`]). Used by the FMUs' property tests (in CI) and by `scripts/hostile.sh` (long
//! runs).
//!
//! The oracle knows only the standard: which call is allowed in which state, where a
//! successful call leads, that fmi2Error leads to Error (fmi3Error to Terminated) and which
//! calls remain there. The session adds what depends on arguments and history as the
//! standard states it: a bad step size, a step past a defined stop time, fmi3SetTime before
//! its bounds, a non-finite value must fail; a 1 ms fmi3DoStep after a discarded one must
//! succeed from a tame state. Calls whose success depends on the model (a step that may be
//! discarded, a getter in Error) are accepted with any status the standard allows, and the
//! oracle follows the returned status.
#![allow(non_snake_case)]
//!
//! - this module: the oracle (the standard's states, the operations, [`allowed`],
//!   [`allowed3`], [`past_stop`], [`EVENTS`]).
//! - [`session`]: one instance driven through the exported functions, checked against the oracle.
//! - [`long_runs`]: child processes, a soak and threads for `scripts/hostile.sh`.

pub mod long_runs;
pub mod session;

pub use long_runs::*;
pub use session::*;

use std::ffi::c_int;

use fmi_export::instance::Phase;
use fmi_export::types::*;

/// The states of the standard's tables, as the oracle tracks them.
#[derive(Debug, Clone, Copy, PartialEq, Eq)]
pub enum S {
    /// instantiated
    Instantiated,
    /// initializationMode
    Init,
    /// stepComplete (co-simulation)
    StepComplete,
    /// stepFailed (co-simulation)
    StepFailed,
    /// eventMode (model exchange)
    Event,
    /// continuousTimeMode (model exchange)
    Continuous,
    /// terminated
    Terminated,
    /// error
    Error,
    /// fatal
    Fatal,
    /// configurationMode (FMI 3.0 only)
    Configuration,
}

impl S {
    /// The oracle's name of an instance state.
    pub fn of(p: Phase) -> S {
        match p {
            Phase::Instantiated => S::Instantiated,
            Phase::InitializationMode => S::Init,
            Phase::StepComplete => S::StepComplete,
            Phase::StepFailed => S::StepFailed,
            Phase::EventMode => S::Event,
            Phase::ContinuousTimeMode => S::Continuous,
            Phase::Terminated => S::Terminated,
            Phase::Error => S::Error,
            Phase::Fatal => S::Fatal,
            Phase::ConfigurationMode => S::Configuration,
        }
    }
}

/// One call of a random sequence.
#[derive(Debug, Clone, Copy, PartialEq)]
pub enum Op {
    /// fmi2SetupExperiment(no tolerance, start 0, no stop).
    SetupExperiment,
    /// fmi2SetupExperiment(no tolerance, start 0, stop at this time): a step past it must be
    /// refused (FMI 2.0.4 section 2.1.6).
    SetupStop(f64),
    /// fmi2EnterInitializationMode.
    EnterInit,
    /// fmi2ExitInitializationMode.
    ExitInit,
    /// fmi2DoStep from the current time with this step (may be 0, negative, NaN or huge).
    DoStep(f64),
    /// fmi2Terminate.
    Terminate,
    /// fmi2Reset.
    Reset,
    /// fmi2GetReal of every Real variable.
    GetReals,
    /// fmi2GetInteger and fmi2GetBoolean of every such variable.
    GetOthers,
    /// fmi2SetReal of every input (NaN must be refused).
    SetInputs(f64),
    /// fmi2SetReal of the first Real parameter to its start value.
    SetParameter,
    /// fmi2SetReal of the first Real parameter to NaN: fmi2ExitInitializationMode must fail.
    BadParameter,
    /// fmi2GetReal with a NULL value array.
    NullArgument,
    /// fmi2GetReal of an unknown value reference.
    UnknownReference,
    /// fmi2GetFMUstate into a new state.
    GetState,
    /// fmi2SetFMUstate of saved state i (modulo the count).
    SetState(usize),
    /// fmi2FreeFMUstate of saved state i.
    FreeState(usize),
    /// fmi2SerializeFMUstate of saved state i, then fmi2DeSerializeFMUstate into a new one.
    SerializeRoundTrip(usize),
    /// fmi2DeSerializeFMUstate of a damaged copy of saved state i (must be refused).
    DamagedBlob(usize),
    /// fmi2SetDebugLogging(on, all categories).
    SetDebugLogging,
    /// fmi2GetStatus / fmi2GetRealStatus / fmi2GetBooleanStatus with this kind.
    GetStatus(c_int),
    /// fmi2CancelStep (never allowed: no step is ever in progress).
    CancelStep,
    /// fmi2EnterEventMode.
    EnterEventMode,
    /// fmi2NewDiscreteStates.
    NewDiscreteStates,
    /// fmi2EnterContinuousTimeMode.
    EnterContinuousTimeMode,
    /// fmi2CompletedIntegratorStep.
    CompletedIntegratorStep,
    /// fmi2SetTime(t).
    SetTime(f64),
    /// fmi2GetContinuousStates then fmi2SetContinuousStates of them, moved by this much.
    MoveStates(f64),
    /// fmi2GetDerivatives, fmi2GetEventIndicators(0), fmi2GetNominalsOfContinuousStates.
    GetDerivatives,
    /// fmi3EnterConfigurationMode (FMI 3.0 sequences only).
    EnterConfiguration,
    /// fmi3ExitConfigurationMode (FMI 3.0 sequences only).
    ExitConfiguration,
    /// fmi3GetFloat64 with nValues one more than the references hold (FMI 3.0 only; must be
    /// refused).
    WrongValueCount,
    /// fmi3SetUInt64 of the structural parameters to this value (FMI 3.0 only): 7 is valid,
    /// 0 is no array size (fmi3ExitInitializationMode must then fail).
    SetStructural(u64),
    /// fmi3GetFloat64 of every array at its current size (FMI 3.0 only).
    GetArrays,
    /// fmi3EnterInitializationMode(no tolerance, start 0, stop at this time) (FMI 3.0 only;
    /// a step past the stop time must be refused, section 2.3.2).
    EnterInitStop(f64),
    /// fmi3EnterInitializationMode(tolerance 1e-17, start 0, no stop) (FMI 3.0 only): steps
    /// an FMU may discard (and a retry may discard again).
    EnterInitTight,
    /// The set function of the Real variables (fmi2SetReal, fmi3SetFloat64) of every
    /// continuous-time state to this value: as fmiSetContinuousStates where the standard
    /// allows it (FMI 3.0: Event Mode and Continuous-Time Mode, sections 2.3.5 and 3.2.1;
    /// FMI 2.0.4: Continuous-Time Mode, section 3.2.3 condition 5).
    SetStates(f64),
    /// fmi3GetNumberOfContinuousStates and fmi3GetNumberOfEventIndicators (FMI 3.0 only;
    /// model exchange in Instantiated and Event Mode, sections 2.3.2 and 2.3.5).
    GetNumberOf,
    /// FMI 3.0: fmi3DoStep of 1 ms right after a discarded fmi3DoStep (made by the session,
    /// not drawn): the FMU is in Step Mode at the time before the discarded call (section
    /// 2.2.3), so from a tame state the shorter step must succeed and the run continue.
    Retry,
}

const STEPS: [f64; 8] = [1e-3, 1e-3, 1e-2, 0.1, 1e9, 0.0, -1e-3, f64::NAN];
const VALUES: [f64; 6] = [0.0, 1e-3, -1.0, 1e12, f64::NAN, f64::INFINITY];
/// Stop times: at the start (every step is past it), within a few steps, later.
const STOPS: [f64; 4] = [0.0, 5e-3, 0.05, 1.0];

/// The step of [`Op::Retry`] [s].
pub const RETRY_STEP: f64 = 1e-3;

/// Whether a step of `h` from `t` ends past `stop`: by more than the rounding of a host's
/// summed time, a relative 1e-9 (of the stop time, the step or 1 s, the largest), as the
/// FMUs accept a communication point.
pub fn past_stop(t: f64, h: f64, stop: Option<f64>) -> bool {
    stop.is_some_and(|s| t + h - s > 1e-9 * s.abs().max(h).max(1.0))
}

impl Op {
    /// The op of a code (any u32): the distribution of random sequences. Life-cycle calls
    /// are frequent so that sequences reach every state.
    pub fn from_code(code: u32) -> Op {
        let a = (code >> 8) as usize;
        match code % 42 {
            0 => Op::SetupExperiment,
            1 => Op::SetupStop(STOPS[a % STOPS.len()]),
            2..=4 => Op::EnterInit,
            5..=7 => Op::ExitInit,
            8..=12 => Op::DoStep(STEPS[a % STEPS.len()]),
            13 => Op::Terminate,
            14 => Op::Reset,
            15 | 16 => Op::GetReals,
            17 => Op::GetOthers,
            18 | 19 => Op::SetInputs(VALUES[a % VALUES.len()]),
            20 => Op::SetParameter,
            21 => Op::BadParameter,
            22 => Op::NullArgument,
            23 => Op::UnknownReference,
            24 | 25 => Op::GetState,
            26 | 27 => Op::SetState(a),
            28 => Op::FreeState(a),
            29 => Op::SerializeRoundTrip(a),
            30 => Op::DamagedBlob(a),
            31 => Op::SetDebugLogging,
            32 => Op::GetStatus([0, 1, 2, 3, 7][a % 5]),
            33 => Op::CancelStep,
            34 => Op::EnterEventMode,
            35 => Op::NewDiscreteStates,
            36 => Op::EnterContinuousTimeMode,
            37 => Op::CompletedIntegratorStep,
            38 => [
                Op::SetTime(1e-3 * (a % 7) as f64),
                Op::SetTime(-1e300),
                Op::MoveStates(1e-3),
                Op::MoveStates(f64::NAN),
            ][a % 4],
            39 => Op::GetDerivatives,
            40 => Op::SetStates([1e-3, 0.5, f64::NAN][a % 3]),
            _ => Op::GetStatus([4, 4, 5][a % 3]),
        }
    }
}

impl Op {
    /// The op of an FMI 3.0 sequence: FMI 2.0's calls that FMI 3.0 has not
    /// (fmi2SetupExperiment, part of fmi3EnterInitializationMode; fmi2CancelStep; the status
    /// queries) become FMI 3.0's own (Configuration Mode, a stop time, a wrong nValues, the
    /// structural parameters, the arrays, the numbers of states and event indicators).
    pub fn in_fmi3(self) -> Op {
        match self {
            Op::SetupExperiment => Op::ExitConfiguration,
            Op::SetupStop(stop) => Op::EnterInitStop(stop),
            Op::CancelStep => Op::EnterConfiguration,
            Op::GetStatus(0) => Op::WrongValueCount,
            Op::GetStatus(1) => Op::SetStructural(7),
            Op::GetStatus(2) => Op::SetStructural(0),
            Op::GetStatus(4) => Op::GetNumberOf,
            Op::GetStatus(5) => Op::EnterInitTight,
            Op::GetStatus(_) => Op::GetArrays,
            op => op,
        }
    }
}

/// What the sessions count of the rules issue 25 added to the oracle (in [`Report::events`]),
/// so that a run shows it exercised them.
pub const EVENTS: [&str; 10] = [
    "steps past stopTime refused",
    "steps made with a stopTime",
    "fmi3DoStep discards (each retried)",
    "retries made",
    "state sets made",
    "fmi3SetTime backwards refused",
    "fmi3SetTime in Event Mode refused",
    "fmi3GetNumberOf* answered",
    "fmi3GetNumberOf* refused in co-simulation",
    "gets refused in Configuration Mode",
];

const ME: u8 = 1;
const CS: u8 = 2;

/// The FMI 3.0 table: may `op` be called in state `s` of an instance of `kind`? Written
/// from FMI 3.0.2, table by table: a call is allowed in a state when that state's section
/// lists it (its allowed function calls, or its functions influencing equations) or a
/// super state's does: FMU State Settable (2.3.1, every state), Instantiated (2.3.2),
/// Initialization Mode (2.3.3), Initialized (2.3.4: Event, Continuous-Time and Step Mode),
/// Event Mode (2.3.5), Configuration Mode (2.3.6), Terminated (2.3.8), Continuous-Time Mode
/// (3.2.1), Step Mode (4.2.1). For an FMU without event mode in co-simulation, clocks or
/// tunable structural parameters (so no Reconfiguration Mode, 2.3.7). A call is allowed
/// here when its function is allowed in the state and the variables it sets are ones the
/// state lets a host set. There is no StepDiscarded state (fmi3Discard: "the FMU is in the
/// same state as before the call", 2.2.3) and no Error state: an fmi3Error leads to
/// Terminated (2.3.1). What depends on data (a stop time, the time bounds of fmi3SetTime,
/// a discarded step) is the session's, which follows the returned status.
pub fn allowed3(kind: Fmi2Type, s: S, op: Op) -> bool {
    use S::*;
    let k = match kind {
        Fmi2Type::ModelExchange => ME,
        Fmi2Type::CoSimulation => CS,
    };
    let only = |iface: u8, states: &[S]| iface & k != 0 && states.contains(&s);
    // 2.3.1: FMU State Settable holds every state.
    let alive = [
        Instantiated,
        Configuration,
        Init,
        StepComplete,
        Event,
        Continuous,
        Terminated,
    ];
    // fmi3Get{VariableType}: Instantiated (the start values, 2.3.2), 2.3.3, 2.3.5, 3.2.1,
    // 4.2.1 and 2.3.8; not Configuration Mode, whose only calls are fmi3Set{VariableType}
    // of structural parameters and fmi3ExitConfigurationMode (2.3.6).
    let getters = [
        Instantiated,
        Init,
        StepComplete,
        Event,
        Continuous,
        Terminated,
    ];
    match op {
        // 2.3.2; fmi3EnterConfigurationMode from Event or Step Mode only with tunable
        // structural parameters (2.3.5, 4.2.1), and never in an FMU without structural
        // parameters (2.3.6: the session checks that).
        Op::EnterInit | Op::EnterInitStop(_) | Op::EnterInitTight | Op::EnterConfiguration => {
            only(ME | CS, &[Instantiated])
        }
        // 2.3.6.
        Op::ExitConfiguration => only(ME | CS, &[Configuration]),
        // 2.3.3.
        Op::ExitInit => only(ME | CS, &[Init]),
        // 4.2.1 (a step past a defined stop time is an error, 2.3.2: the session's).
        Op::DoStep(_) | Op::Retry => only(CS, &[StepComplete]),
        // 2.3.4: the super state Initialized.
        Op::Terminate => only(ME | CS, &[StepComplete, Event, Continuous]),
        // 2.3.1.
        Op::Reset | Op::SetDebugLogging => only(ME | CS, &alive),
        Op::GetReals
        | Op::GetOthers
        | Op::NullArgument
        | Op::UnknownReference
        | Op::WrongValueCount
        | Op::GetArrays => only(ME | CS, &getters),
        // fmi3SetFloat64 of the inputs: Instantiated and Initialization Mode (2.3.2, 2.3.3:
        // "Inputs u ... are included here"), Event Mode (2.3.5), Continuous-Time Mode (3.2.1:
        // inputs with variability continuous; these are), Step Mode (4.2.1); not
        // Configuration Mode (2.3.6: structural parameters only) nor Terminated (2.3.8).
        Op::SetInputs(_) => only(
            ME | CS,
            &[Instantiated, Init, StepComplete, Event, Continuous],
        ),
        // Fixed parameters: initial = exact, so Instantiated (2.3.2) and Initialization Mode
        // (2.3.3); Event and Step Mode set tunable ones only (2.3.5, 4.2.1).
        Op::SetParameter | Op::BadParameter => only(ME | CS, &[Instantiated, Init]),
        // 2.3.6: structural parameters in Configuration Mode only (an FMU without them never
        // enters it).
        Op::SetStructural(_) => only(ME | CS, &[Configuration]),
        // fmi3SetFloat64 of the continuous-time states (initial = calculated, so not in
        // Instantiated or Initialization Mode, 2.3.2, 2.3.3): Event Mode (2.3.5: "continuous-
        // time states with reinit = false"; these are) and Continuous-Time Mode (3.2.1:
        // "and continuous-time states"); not Step Mode (4.2.1: inputs and tunable
        // parameters).
        Op::SetStates(_) => only(ME, &[Event, Continuous]),
        // 2.3.2 and 2.3.5: "This function can only be called in Model Exchange"; no other
        // state lists it.
        Op::GetNumberOf => only(ME, &[Instantiated, Event]),
        // 2.3.1.
        Op::GetState
        | Op::SetState(_)
        | Op::FreeState(_)
        | Op::SerializeRoundTrip(_)
        | Op::DamagedBlob(_) => only(ME | CS, &alive),
        Op::SetupExperiment | Op::SetupStop(_) | Op::GetStatus(_) | Op::CancelStep => false,
        // 3.2.1 (from Step Mode only with event mode in co-simulation, 4.2.1).
        Op::EnterEventMode => only(ME, &[Continuous]),
        // fmi3UpdateDiscreteStates and fmi3EnterContinuousTimeMode: 2.3.5.
        Op::NewDiscreteStates | Op::EnterContinuousTimeMode => only(ME, &[Event]),
        // 3.2.1; MoveStates ends with fmi3SetContinuousStates, Continuous-Time Mode only.
        Op::CompletedIntegratorStep | Op::MoveStates(_) => only(ME, &[Continuous]),
        // 3.2.1 only (Event Mode, 2.3.5, does not list it); no earlier than startTime, the
        // second-last fmi3CompletedIntegratorStep and the last fmi3EnterEventMode (the
        // session's).
        Op::SetTime(_) => only(ME, &[Continuous]),
        // fmi3GetContinuousStateDerivatives, fmi3GetEventIndicators and
        // fmi3GetNominalsOfContinuousStates: 2.3.3, 2.3.5, 3.2.1, 2.3.8.
        Op::GetDerivatives => only(ME, &[Init, Event, Continuous, Terminated]),
    }
}

/// The standard's table: may `op` be called in state `s` of an instance of `kind`?
/// Written from FMI 2.0.4 sections 3.2.3 (model exchange) and 4.2.4 (co-simulation).
pub fn allowed(kind: Fmi2Type, s: S, op: Op) -> bool {
    use S::*;
    let k = match kind {
        Fmi2Type::ModelExchange => ME,
        Fmi2Type::CoSimulation => CS,
    };
    let only = |iface: u8, states: &[S]| iface & k != 0 && states.contains(&s);
    let getters = [
        Init,
        StepComplete,
        StepFailed,
        Event,
        Continuous,
        Terminated,
        Error,
    ];
    let alive = [
        Instantiated,
        Init,
        StepComplete,
        StepFailed,
        Event,
        Continuous,
        Terminated,
        Error,
    ];
    match op {
        // (A step past a defined stop time is an error, section 2.1.6: the session's.)
        Op::SetupExperiment | Op::SetupStop(_) => only(ME | CS, &[Instantiated]),
        Op::EnterInit => only(ME | CS, &[Instantiated]),
        Op::ExitInit => only(ME | CS, &[Init]),
        Op::DoStep(_) | Op::Retry => only(CS, &[StepComplete]),
        Op::Terminate => only(ME | CS, &[StepComplete, StepFailed, Event, Continuous]),
        Op::Reset | Op::SetDebugLogging => only(ME | CS, &alive),
        Op::GetReals | Op::GetOthers | Op::NullArgument | Op::UnknownReference => {
            only(ME | CS, &getters)
        }
        Op::SetInputs(_) => only(
            ME | CS,
            &[Instantiated, Init, StepComplete, Event, Continuous],
        ),
        Op::SetParameter | Op::BadParameter => only(ME | CS, &[Instantiated, Init]),
        Op::GetState
        | Op::SetState(_)
        | Op::FreeState(_)
        | Op::SerializeRoundTrip(_)
        | Op::DamagedBlob(_) => only(ME | CS, &alive),
        Op::GetStatus(_) => only(CS, &[StepComplete, StepFailed, Terminated]),
        Op::CancelStep => false,
        Op::EnterEventMode => only(ME, &[Event, Continuous]),
        Op::NewDiscreteStates | Op::EnterContinuousTimeMode => only(ME, &[Event]),
        Op::CompletedIntegratorStep | Op::MoveStates(_) => only(ME, &[Continuous]),
        // fmi2SetReal of a continuous-time state: condition 5 of the table (Continuous-Time
        // Mode, "and for a continuous-time state variable", a clarification of FMI 2.0.1);
        // Event Mode's condition 4 is inputs and tunable parameters only.
        Op::SetStates(_) => only(ME, &[Continuous]),
        // The table allows it in Event Mode under condition 8 only ("only for a Pure
        // Discrete-Time FMU"), which these FMUs are not; the FMUs and this oracle keep the
        // Reference FMUs' MASK_fmi2SetTime (Event Mode and Continuous-Time Mode).
        Op::SetTime(_) => only(ME, &[Event, Continuous]),
        Op::EnterConfiguration
        | Op::ExitConfiguration
        | Op::WrongValueCount
        | Op::SetStructural(_)
        | Op::GetArrays
        | Op::EnterInitStop(_)
        | Op::EnterInitTight
        | Op::GetNumberOf => false,
        Op::GetDerivatives => only(ME, &[Event, Continuous, Terminated, Error]),
    }
}
