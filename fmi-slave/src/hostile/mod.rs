//! A hostile host: random FMI 2.0 call sequences, legal and illegal, through the exported C
//! functions of an FMU, each checked against an independent transcript of the FMI 2.0.4
//! state tables (sections 3.2.3 and 4.2.4, with the error and fatal states of 2.1.3).
//! Used by the FMUs' property tests (in CI) and by `scripts/hostile.sh` (long runs).
//!
//! The oracle knows only the standard: which call is allowed in which state, where a
//! successful call leads, that fmi2Error leads to Error and that in Error only the get
//! functions, the FMU-state functions, fmi2SetDebugLogging, fmi2Reset and fmi2FreeInstance
//! are allowed. Calls whose success depends on data (a step that may be discarded, a getter
//! in Error) are accepted with any status the standard allows, and the oracle follows the
//! returned status.
#![allow(non_snake_case)]
//!
//! - this module: the oracle (the standard's states, the operations, [`allowed`]).
//! - [`session`]: one instance driven through the exported functions, checked against the oracle.
//! - [`long_runs`]: child processes, a soak and threads for `scripts/hostile.sh`.

pub mod long_runs;
pub mod session;

pub use long_runs::*;
pub use session::*;

use std::ffi::c_int;

use crate::instance::Phase;
use crate::types::*;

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
}

const STEPS: [f64; 8] = [1e-3, 1e-3, 1e-2, 0.1, 1e9, 0.0, -1e-3, f64::NAN];
const VALUES: [f64; 6] = [0.0, 1e-3, -1.0, 1e12, f64::NAN, f64::INFINITY];

impl Op {
    /// The op of a code (any u32): the distribution of random sequences. Life-cycle calls
    /// are frequent so that sequences reach every state.
    pub fn from_code(code: u32) -> Op {
        let a = (code >> 8) as usize;
        match code % 40 {
            0 | 1 => Op::SetupExperiment,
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
                Op::MoveStates(1e-3),
                Op::MoveStates(f64::NAN),
            ][a % 3],
            _ => Op::GetDerivatives,
        }
    }
}

impl Op {
    /// The op of an FMI 3.0 sequence: FMI 2.0's calls that FMI 3.0 has not
    /// (fmi2SetupExperiment, part of fmi3EnterInitializationMode; fmi2CancelStep; the status
    /// queries) become FMI 3.0's own (Configuration Mode, a wrong nValues).
    pub fn in_fmi3(self) -> Op {
        match self {
            Op::SetupExperiment => Op::ExitConfiguration,
            Op::CancelStep => Op::EnterConfiguration,
            Op::GetStatus(0) => Op::WrongValueCount,
            Op::GetStatus(1) => Op::SetStructural(7),
            Op::GetStatus(2) => Op::SetStructural(0),
            Op::GetStatus(_) => Op::GetArrays,
            op => op,
        }
    }
}

const ME: u8 = 1;
const CS: u8 = 2;

/// The FMI 3.0 table: may `op` be called in state `s` of an instance of `kind`? Written
/// from FMI 3.0.2 sections 2.3 (common states), 3.2 (model exchange) and 4.2
/// (co-simulation), for an FMU without event mode in co-simulation, clocks or
/// reconfiguration. An error leads to Terminated; there is no Error state.
pub fn allowed3(kind: Fmi2Type, s: S, op: Op) -> bool {
    use S::*;
    let k = match kind {
        Fmi2Type::ModelExchange => ME,
        Fmi2Type::CoSimulation => CS,
    };
    let only = |iface: u8, states: &[S]| iface & k != 0 && states.contains(&s);
    let alive = [
        Instantiated,
        Configuration,
        Init,
        StepComplete,
        StepFailed,
        Event,
        Continuous,
        Terminated,
    ];
    match op {
        Op::EnterInit | Op::EnterConfiguration => only(ME | CS, &[Instantiated]),
        Op::ExitConfiguration => only(ME | CS, &[Configuration]),
        Op::ExitInit => only(ME | CS, &[Init]),
        Op::DoStep(_) => only(CS, &[StepComplete]),
        Op::Terminate => only(ME | CS, &[StepComplete, StepFailed, Event, Continuous]),
        Op::Reset | Op::SetDebugLogging => only(ME | CS, &alive),
        Op::GetReals
        | Op::GetOthers
        | Op::NullArgument
        | Op::UnknownReference
        | Op::WrongValueCount => only(ME | CS, &alive),
        // fmi3SetFloat64 is allowed in these states; a fixed parameter only before
        // initialisation ends, an input not in Configuration Mode (there: an error).
        Op::SetInputs(_) => only(
            ME | CS,
            &[
                Instantiated,
                Configuration,
                Init,
                StepComplete,
                Event,
                Continuous,
            ],
        ),
        Op::SetParameter | Op::BadParameter => only(ME | CS, &[Instantiated, Init]),
        // A structural parameter in Configuration Mode only (there is none in an FMU without
        // structural parameters, which never enters it).
        Op::SetStructural(_) => only(ME | CS, &[Configuration]),
        Op::GetArrays => only(ME | CS, &alive),
        Op::GetState
        | Op::SetState(_)
        | Op::FreeState(_)
        | Op::SerializeRoundTrip(_)
        | Op::DamagedBlob(_) => only(ME | CS, &alive),
        Op::SetupExperiment | Op::GetStatus(_) | Op::CancelStep => false,
        Op::EnterEventMode => only(ME, &[Continuous]),
        Op::NewDiscreteStates | Op::EnterContinuousTimeMode => only(ME, &[Event]),
        Op::CompletedIntegratorStep | Op::MoveStates(_) => only(ME, &[Continuous]),
        Op::SetTime(_) => only(ME, &[Event, Continuous]),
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
        Op::SetupExperiment => only(ME | CS, &[Instantiated]),
        Op::EnterInit => only(ME | CS, &[Instantiated]),
        Op::ExitInit => only(ME | CS, &[Init]),
        Op::DoStep(_) => only(CS, &[StepComplete]),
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
        Op::SetTime(_) => only(ME, &[Event, Continuous]),
        Op::EnterConfiguration
        | Op::ExitConfiguration
        | Op::WrongValueCount
        | Op::SetStructural(_)
        | Op::GetArrays => false,
        Op::GetDerivatives => only(ME, &[Event, Continuous, Terminated, Error]),
    }
}
