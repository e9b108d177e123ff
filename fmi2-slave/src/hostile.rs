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

use std::ffi::c_int;
use std::ptr::{null, null_mut};
use std::time::{Duration, Instant};

use crate::exports::*;
use crate::instance::{table, Instance, Logger, Phase};
use crate::model::{Model, States};
use crate::types::*;
use crate::variables::{Access, BaseType};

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

const ME: u8 = 1;
const CS: u8 = 2;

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
        Op::GetDerivatives => only(ME, &[Event, Continuous, Terminated, Error]),
    }
}

/// Discards the messages (a test host that only checks statuses and states).
struct Quiet;

impl Logger for Quiet {
    fn log(&self, _: Fmi2Status, _: &str, _: &str) {}
}

/// A saved FMU state with what the oracle knew when it was taken.
struct Saved {
    ptr: Fmi2FmuState,
    state: S,
    time: f64,
    bad: bool,
}

/// What went wrong in a sequence.
#[derive(Debug, Clone, PartialEq)]
pub struct Violation {
    /// Index of the call in the sequence.
    pub index: usize,
    /// The call.
    pub op: String,
    /// Expected against actual.
    pub what: String,
}

/// Result of one sequence.
#[derive(Debug, Default, Clone)]
pub struct Report {
    /// Calls made.
    pub calls: usize,
    /// The longest call.
    pub slowest: Duration,
    /// The call that took longest.
    pub slowest_op: String,
}

/// One instance driven by a sequence, with the oracle's view of it.
pub struct Session<M: Model> {
    c: Fmi2Component,
    kind: Fmi2Type,
    state: S,
    time: f64,
    bad: bool,
    saved: Vec<Saved>,
    _m: std::marker::PhantomData<M>,
}

impl<M: Model> Session<M> {
    /// A fresh instance of `kind` (created as fmi2Instantiate does, with a silent logger).
    pub fn new(kind: Fmi2Type) -> Self {
        let inst = Instance::<M>::with_type("hostile", kind, Box::new(Quiet), true);
        Self {
            c: Box::into_raw(Box::new(inst)) as Fmi2Component,
            kind,
            state: S::Instantiated,
            time: 0.0,
            bad: false,
            saved: Vec::new(),
            _m: std::marker::PhantomData,
        }
    }

    /// The component pointer, for calls the op repertoire lacks.
    pub fn component(&self) -> Fmi2Component {
        self.c
    }

    /// The instance's own state.
    pub fn phase(&self) -> Phase {
        // SAFETY: `c` is the live Box<Instance<M>> made in `new`, freed only in Drop.
        unsafe { &*(self.c as *const Instance<M>) }.phase()
    }

    /// Puts the instance in the Fatal state, as a caught panic does.
    pub fn make_fatal(&mut self) {
        // SAFETY: as in `phase`; no other reference exists during this call.
        unsafe { &mut *(self.c as *mut Instance<M>) }.set_fatal();
        self.state = S::Fatal;
    }

    fn real_vrs() -> Vec<u32> {
        table::<M>()
            .0
            .iter()
            .filter(|v| v.base_type() == BaseType::Real)
            .map(|v| v.vr)
            .collect()
    }

    fn first_real_parameter() -> Option<(u32, f64)> {
        M::variables().iter().find_map(|v| match v.access {
            Access::RealParameter { get, .. } => Some((v.vr, get(&M::Settings::default()))),
            _ => None,
        })
    }

    /// Makes one call; returns its status and whether the oracle accepts it.
    fn call(&mut self, op: Op) -> Result<Fmi2Status, String> {
        let c = self.c;
        let ok_now = allowed(self.kind, self.state, op);
        let nx = M::States::LEN;
        let inputs: Vec<u32> = table::<M>().inputs().iter().map(|v| v.vr).collect();
        let n_saved = self.saved.len();
        // SAFETY: `c` is live; every array passed has the length passed; saved states are
        // live (freed ones are removed from `saved`).
        let status = unsafe {
            match op {
                Op::SetupExperiment => fmi2SetupExperiment::<M>(c, 0, 0.0, 0.0, 0, 0.0),
                Op::EnterInit => fmi2EnterInitializationMode::<M>(c),
                Op::ExitInit => fmi2ExitInitializationMode::<M>(c),
                Op::DoStep(h) => fmi2DoStep::<M>(c, self.time, h, FMI2_TRUE),
                Op::Terminate => fmi2Terminate::<M>(c),
                Op::Reset => fmi2Reset::<M>(c),
                Op::GetReals => {
                    let vrs = Self::real_vrs();
                    let mut v = vec![0.0; vrs.len()];
                    fmi2GetReal::<M>(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr())
                }
                Op::GetOthers => {
                    let t = table::<M>();
                    let ints: Vec<u32> =
                        t.0.iter()
                            .filter(|v| v.base_type() == BaseType::Integer)
                            .map(|v| v.vr)
                            .collect();
                    let bools: Vec<u32> =
                        t.0.iter()
                            .filter(|v| v.base_type() == BaseType::Boolean)
                            .map(|v| v.vr)
                            .collect();
                    let mut i = vec![0; ints.len()];
                    let mut b = vec![0; bools.len()];
                    let s1 = fmi2GetInteger::<M>(c, ints.as_ptr(), ints.len(), i.as_mut_ptr());
                    if s1 != Fmi2Status::Ok {
                        s1
                    } else {
                        fmi2GetBoolean::<M>(c, bools.as_ptr(), bools.len(), b.as_mut_ptr())
                    }
                }
                Op::SetInputs(x) => {
                    let v = vec![x; inputs.len()];
                    fmi2SetReal::<M>(c, inputs.as_ptr(), inputs.len(), v.as_ptr())
                }
                Op::SetParameter | Op::BadParameter => match Self::first_real_parameter() {
                    Some((vr, start)) => {
                        let x = if op == Op::BadParameter {
                            f64::NAN
                        } else {
                            start
                        };
                        fmi2SetReal::<M>(c, &vr, 1, &x)
                    }
                    None => return Ok(Fmi2Status::Ok),
                },
                Op::NullArgument => {
                    let vrs = Self::real_vrs();
                    fmi2GetReal::<M>(c, vrs.as_ptr(), 1, null_mut())
                }
                Op::UnknownReference => {
                    let mut v = 0.0;
                    fmi2GetReal::<M>(c, &u32::MAX, 1, &mut v)
                }
                Op::GetState => {
                    let mut p: Fmi2FmuState = null_mut();
                    let s = fmi2GetFMUstate::<M>(c, &mut p);
                    if s == Fmi2Status::Ok {
                        self.saved.push(Saved {
                            ptr: p,
                            state: self.state,
                            time: self.time,
                            bad: self.bad,
                        });
                    }
                    s
                }
                Op::SetState(i)
                | Op::FreeState(i)
                | Op::SerializeRoundTrip(i)
                | Op::DamagedBlob(i)
                    if n_saved == 0 =>
                {
                    let _ = i;
                    // No saved state: a NULL one, which must be refused.
                    match op {
                        Op::SetState(_) => fmi2SetFMUstate::<M>(c, null_mut()),
                        Op::FreeState(_) => fmi2FreeFMUstate::<M>(c, null_mut()),
                        _ => fmi2DeSerializeFMUstate::<M>(c, null(), 0, null_mut()),
                    }
                }
                Op::SetState(i) => fmi2SetFMUstate::<M>(c, self.saved[i % n_saved].ptr),
                Op::FreeState(i) => {
                    let mut p = self.saved[i % n_saved].ptr;
                    let s = fmi2FreeFMUstate::<M>(c, &mut p);
                    if s == Fmi2Status::Ok {
                        self.saved.remove(i % n_saved);
                    }
                    s
                }
                Op::SerializeRoundTrip(i) | Op::DamagedBlob(i) => {
                    let from = &self.saved[i % n_saved];
                    let (ptr, state, time, bad) = (from.ptr, from.state, from.time, from.bad);
                    let mut size = 0usize;
                    let s = fmi2SerializedFMUstateSize::<M>(c, ptr, &mut size);
                    if s != Fmi2Status::Ok {
                        return Ok(s);
                    }
                    let mut bytes = vec![0 as Fmi2Byte; size];
                    let s = fmi2SerializeFMUstate::<M>(c, ptr, bytes.as_mut_ptr(), size);
                    if s != Fmi2Status::Ok {
                        return Ok(s);
                    }
                    if op == Op::DamagedBlob(i) {
                        let k = i % size.max(1);
                        bytes[k] = bytes[k].wrapping_add(1);
                    }
                    let mut p: Fmi2FmuState = null_mut();
                    let s = fmi2DeSerializeFMUstate::<M>(c, bytes.as_ptr(), size, &mut p);
                    if s == Fmi2Status::Ok {
                        self.saved.push(Saved {
                            ptr: p,
                            state,
                            time,
                            bad,
                        });
                    }
                    s
                }
                Op::SetDebugLogging => fmi2SetDebugLogging::<M>(c, FMI2_TRUE, 0, null()),
                Op::GetStatus(kind) => {
                    let mut st = Fmi2Status::Ok;
                    match kind {
                        2 => {
                            let mut t = 0.0;
                            fmi2GetRealStatus::<M>(c, kind, &mut t)
                        }
                        3 => {
                            let mut b = 0;
                            fmi2GetBooleanStatus::<M>(c, kind, &mut b)
                        }
                        _ => fmi2GetStatus::<M>(c, kind, &mut st),
                    }
                }
                Op::CancelStep => fmi2CancelStep::<M>(c),
                Op::EnterEventMode => fmi2EnterEventMode::<M>(c),
                Op::NewDiscreteStates => {
                    let mut info = Fmi2EventInfo {
                        new_discrete_states_needed: 0,
                        terminate_simulation: 0,
                        nominals_of_continuous_states_changed: 0,
                        values_of_continuous_states_changed: 0,
                        next_event_time_defined: 0,
                        next_event_time: 0.0,
                    };
                    fmi2NewDiscreteStates::<M>(c, &mut info)
                }
                Op::EnterContinuousTimeMode => fmi2EnterContinuousTimeMode::<M>(c),
                Op::CompletedIntegratorStep => {
                    let (mut a, mut b) = (0, 0);
                    fmi2CompletedIntegratorStep::<M>(c, FMI2_TRUE, &mut a, &mut b)
                }
                Op::SetTime(t) => fmi2SetTime::<M>(c, t),
                Op::MoveStates(dx) => {
                    let mut x = vec![0.0; nx];
                    let s = fmi2GetContinuousStates::<M>(c, x.as_mut_ptr(), nx);
                    if s != Fmi2Status::Ok {
                        s
                    } else {
                        x.iter_mut().for_each(|v| *v += dx);
                        fmi2SetContinuousStates::<M>(c, x.as_ptr(), nx)
                    }
                }
                Op::GetDerivatives => {
                    let mut dx = vec![0.0; nx];
                    let s = fmi2GetDerivatives::<M>(c, dx.as_mut_ptr(), nx);
                    if s != Fmi2Status::Ok {
                        s
                    } else {
                        let s = fmi2GetEventIndicators::<M>(c, null_mut(), 0);
                        if s != Fmi2Status::Ok {
                            s
                        } else {
                            fmi2GetNominalsOfContinuousStates::<M>(c, dx.as_mut_ptr(), nx)
                        }
                    }
                }
            }
        };
        self.follow(op, ok_now, status)?;
        Ok(status)
    }

    /// Checks `status` against the table and moves the oracle.
    fn follow(&mut self, op: Op, ok_now: bool, status: Fmi2Status) -> Result<(), String> {
        use Fmi2Status as F;
        if self.state == S::Fatal {
            return match status {
                F::Fatal | F::Error => Ok(()),
                s => Err(format!("returned {s:?} in state Fatal")),
            };
        }
        if !ok_now {
            if status != F::Error {
                return Err(format!(
                    "not allowed in {:?} but returned {status:?}",
                    self.state
                ));
            }
            self.state = S::Error;
            return Ok(());
        }
        let must = |cond: bool, what: &str| {
            if cond {
                Ok(())
            } else {
                Err(format!("returned {status:?} in {:?}: {what}", self.state))
            }
        };
        match status {
            F::Fatal => return Err("fmi2Fatal: a panic was caught".into()),
            F::Pending | F::Warning => return Err(format!("unexpected {status:?}")),
            F::Error => {
                let data_dependent = match op {
                    Op::DoStep(h) => !(h > 0.0 && h.is_finite()),
                    Op::SetInputs(x) | Op::SetTime(x) | Op::MoveStates(x) => !x.is_finite(),
                    Op::ExitInit => self.bad,
                    Op::NullArgument | Op::UnknownReference | Op::DamagedBlob(_) => true,
                    Op::SetState(_) | Op::FreeState(_) | Op::SerializeRoundTrip(_) => {
                        self.saved.is_empty()
                    }
                    Op::GetStatus(k) => k == 7,
                    // Outputs may not be computable in Error (e.g. after refused settings)
                    // or after a model-exchange host moved the states far.
                    Op::GetReals | Op::GetDerivatives => {
                        matches!(
                            self.state,
                            S::Error | S::Init | S::Terminated | S::StepFailed
                        ) || self.bad
                            || self.kind == Fmi2Type::ModelExchange
                    }
                    _ => false,
                };
                must(
                    data_dependent,
                    "an allowed call with valid arguments failed",
                )?;
                self.state = S::Error;
                return Ok(());
            }
            F::Discard => {
                match op {
                    Op::DoStep(_) => self.state = S::StepFailed,
                    Op::GetStatus(k) => must(k != 0, "fmi2DoStepStatus is answered")?,
                    _ => must(false, "only fmi2DoStep and status queries discard")?,
                }
                return Ok(());
            }
            F::Ok => {}
        }
        match op {
            Op::DoStep(h) => {
                must(h > 0.0 && h.is_finite(), "a bad step size was accepted")?;
                self.time += h;
            }
            Op::SetInputs(x) | Op::SetTime(x) | Op::MoveStates(x) => {
                must(x.is_finite(), "a non-finite value was accepted")?
            }
            Op::NullArgument | Op::UnknownReference | Op::DamagedBlob(_) => {
                must(false, "a NULL, unknown or damaged argument was accepted")?
            }
            Op::GetStatus(k) => must(k == 0 || k == 2 || k == 3, "only kinds 0, 2, 3 answer")?,
            Op::ExitInit => {
                must(
                    !self.bad,
                    "fmi2ExitInitializationMode accepted a NaN parameter",
                )?;
                self.state = match self.kind {
                    Fmi2Type::CoSimulation => S::StepComplete,
                    Fmi2Type::ModelExchange => S::Event,
                };
            }
            Op::EnterInit => self.state = S::Init,
            Op::Terminate => self.state = S::Terminated,
            Op::Reset => {
                self.state = S::Instantiated;
                self.time = 0.0;
                self.bad = false;
            }
            Op::SetupExperiment => self.time = 0.0,
            Op::BadParameter => self.bad = true,
            Op::SetParameter => self.bad = false,
            Op::EnterEventMode => self.state = S::Event,
            Op::EnterContinuousTimeMode => self.state = S::Continuous,
            Op::SetState(i) => {
                let s = &self.saved[i % self.saved.len()];
                (self.state, self.time, self.bad) = (s.state, s.time, s.bad);
            }
            _ => {}
        }
        Ok(())
    }

    /// Runs a sequence; the first call the table disagrees with is a violation.
    pub fn run(&mut self, ops: &[Op]) -> Result<Report, Violation> {
        let mut report = Report::default();
        for (index, &op) in ops.iter().enumerate() {
            let t0 = Instant::now();
            let r = self.call(op);
            let dt = t0.elapsed();
            report.calls += 1;
            if dt > report.slowest {
                report.slowest = dt;
                report.slowest_op = format!("{op:?}");
            }
            let violation = |what: String| Violation {
                index,
                op: format!("{op:?}"),
                what,
            };
            r.map_err(violation)?;
            let actual = S::of(self.phase());
            if actual != self.state {
                return Err(violation(format!(
                    "the instance is in {actual:?}, the table says {:?}",
                    self.state
                )));
            }
        }
        Ok(report)
    }
}

impl<M: Model> Drop for Session<M> {
    fn drop(&mut self) {
        // SAFETY: the saved states and the instance are live and freed exactly once here.
        unsafe {
            for s in self.saved.drain(..) {
                let mut p = s.ptr;
                fmi2FreeFMUstate::<M>(self.c, &mut p);
            }
            fmi2FreeInstance::<M>(self.c);
        }
    }
}

/// A deterministic pseudo-random sequence of `len` ops from `seed` (SplitMix64), for long
/// runs outside proptest.
pub fn sequence(seed: u64, len: usize) -> Vec<Op> {
    let mut s = seed;
    (0..len)
        .map(|_| {
            s = s.wrapping_add(0x9e37_79b9_7f4a_7c15);
            let mut z = s;
            z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
            z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
            Op::from_code((z ^ (z >> 31)) as u32)
        })
        .collect()
}

// ---------------------------------------------------------------------------------------
// Long runs (scripts/hostile.sh): sequences in child processes, a soak, threads.

/// What a long run needs to know of an FMU beyond its table.
pub struct Profile {
    /// Inputs set for the soak and the thread test: (name, value).
    pub soak_inputs: &'static [(&'static str, f64)],
    /// The energy balance: sum of coefficient x (output now - output at the start) is zero
    /// up to integration error.
    pub balance: &'static [(&'static str, f64)],
    /// Outputs that must stay in a closed interval: (name, min, max).
    pub bounds: &'static [(&'static str, f64, f64)],
    /// Bad inputs to time: (label, Reals set before initialisation, Integers set, Reals set
    /// after it, step size, steps).
    pub worst: &'static [Worst],
}

/// One bad-input case of [`Profile::worst`].
pub struct Worst {
    /// What the case is.
    pub label: &'static str,
    /// Real variables set in initialization mode.
    pub reals: &'static [(&'static str, f64)],
    /// Integer variables set in initialization mode.
    pub ints: &'static [(&'static str, i32)],
    /// Inputs set after initialisation.
    pub inputs: &'static [(&'static str, f64)],
    /// Communication step [s].
    pub step: f64,
    /// Steps to try.
    pub steps: u32,
}

/// Times every call of each bad case: instantiate, set, exit initialisation, the steps.
pub fn worst<M: Model>(p: &Profile) -> String {
    let mut lines = Vec::new();
    let mut overall = Duration::ZERO;
    for w in p.worst {
        let mut slowest = Duration::ZERO;
        let mut timed = |f: &mut dyn FnMut() -> Fmi2Status| {
            let t0 = Instant::now();
            let s = f();
            slowest = slowest.max(t0.elapsed());
            s
        };
        let s = Session::<M>::new(Fmi2Type::CoSimulation);
        let c = s.c;
        let mut statuses = Vec::new();
        // SAFETY: live instance; one value per value reference.
        unsafe {
            timed(&mut || fmi2EnterInitializationMode::<M>(c));
            for (n, v) in w.reals {
                timed(&mut || fmi2SetReal::<M>(c, &vr_of::<M>(n), 1, v));
            }
            for (n, v) in w.ints {
                timed(&mut || fmi2SetInteger::<M>(c, &vr_of::<M>(n), 1, v));
            }
            statuses.push(timed(&mut || fmi2ExitInitializationMode::<M>(c)));
            for (n, v) in w.inputs {
                timed(&mut || fmi2SetReal::<M>(c, &vr_of::<M>(n), 1, v));
            }
            for k in 0..w.steps {
                let st =
                    timed(&mut || fmi2DoStep::<M>(c, f64::from(k) * w.step, w.step, FMI2_TRUE));
                statuses.push(st);
                if st != Fmi2Status::Ok {
                    break;
                }
            }
        }
        overall = overall.max(slowest);
        lines.push(format!(
            "  {}: statuses {:?}, slowest call {:.1} ms",
            w.label,
            statuses,
            slowest.as_secs_f64() * 1e3
        ));
    }
    format!(
        "bad-input table, worst call {:.1} ms:\n{}",
        overall.as_secs_f64() * 1e3,
        lines.join("\n")
    )
}

fn vr_of<M: Model>(name: &str) -> u32 {
    table::<M>()
        .by_name(name)
        .unwrap_or_else(|| panic!("no variable `{name}`"))
        .vr
}

/// A co-simulation instance initialised with `inputs`, for soak and thread runs.
struct Run<M: Model> {
    s: Session<M>,
    out: Vec<u32>,
}

impl<M: Model> Run<M> {
    fn new(inputs: &[(&str, f64)]) -> Self {
        let s = Session::<M>::new(Fmi2Type::CoSimulation);
        let c = s.c;
        // SAFETY: live instance; one value per value reference.
        unsafe {
            fmi2SetupExperiment::<M>(c, 0, 0.0, 0.0, 0, 0.0);
            fmi2EnterInitializationMode::<M>(c);
            for (n, v) in inputs {
                fmi2SetReal::<M>(c, &vr_of::<M>(n), 1, v);
            }
            assert_eq!(fmi2ExitInitializationMode::<M>(c), Fmi2Status::Ok);
        }
        let out = M::variables()
            .iter()
            .filter(|v| v.base_type() == BaseType::Real)
            .map(|v| v.vr)
            .collect();
        Self { s, out }
    }

    fn step(&self, t: f64, h: f64) -> Fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2DoStep::<M>(self.s.c, t, h, FMI2_TRUE) }
    }

    fn get(&self, vrs: &[u32]) -> Vec<f64> {
        let mut v = vec![0.0; vrs.len()];
        // SAFETY: live instance; arrays of the same length.
        let st = unsafe { fmi2GetReal::<M>(self.s.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        assert_eq!(st, Fmi2Status::Ok);
        v
    }
}

/// `n` communication steps of `h` from t = 0; returns the bits of every Real after each
/// of `samples` evenly spaced steps.
fn trajectory<M: Model>(p: &Profile, n: u64, h: f64, samples: u64) -> Vec<u64> {
    let r = Run::<M>::new(p.soak_inputs);
    let mut bits = Vec::new();
    for k in 0..n {
        assert_eq!(r.step(k as f64 * h, h), Fmi2Status::Ok);
        if (k + 1) % (n / samples).max(1) == 0 {
            bits.extend(r.get(&r.out).iter().map(|x| x.to_bits()));
        }
    }
    bits
}

/// The soak: `seconds` of simulated time at steps of `h`; prints the energy balance and
/// fails on any non-finite output or bound violation.
pub fn soak<M: Model>(p: &Profile, seconds: f64, h: f64) -> Result<String, String> {
    let r = Run::<M>::new(p.soak_inputs);
    let n = (seconds / h).round() as u64;
    let bal: Vec<u32> = p.balance.iter().map(|(n, _)| vr_of::<M>(n)).collect();
    let bnd: Vec<u32> = p.bounds.iter().map(|(n, _, _)| vr_of::<M>(n)).collect();
    let e0 = r.get(&bal);
    let t0 = Instant::now();
    let mut slowest = Duration::ZERO;
    let mut worst_residual = 0.0f64;
    let mut scale = 0.0f64;
    for k in 0..n {
        let c0 = Instant::now();
        let st = r.step(k as f64 * h, h);
        slowest = slowest.max(c0.elapsed());
        if st != Fmi2Status::Ok {
            return Err(format!(
                "step {k} at t = {} s returned {st:?}",
                k as f64 * h
            ));
        }
        if k % 1000 == 999 || k + 1 == n {
            let all = r.get(&r.out);
            if let Some(i) = all.iter().position(|x| !x.is_finite()) {
                return Err(format!(
                    "output vr {} is {} at t = {} s",
                    r.out[i],
                    all[i],
                    (k + 1) as f64 * h
                ));
            }
            for ((name, lo, hi), x) in p.bounds.iter().zip(r.get(&bnd)) {
                if !(x >= *lo && x <= *hi) {
                    return Err(format!(
                        "{name} = {x} outside [{lo}, {hi}] at t = {} s",
                        (k + 1) as f64 * h
                    ));
                }
            }
            let e = r.get(&bal);
            let terms: Vec<f64> = p
                .balance
                .iter()
                .zip(e.iter().zip(&e0))
                .map(|((_, c), (a, b))| c * (a - b))
                .collect();
            worst_residual = worst_residual.max(terms.iter().sum::<f64>().abs());
            scale = scale.max(terms.iter().map(|x| x.abs()).sum());
        }
    }
    let bounds: Vec<String> = p
        .bounds
        .iter()
        .zip(r.get(&bnd))
        .map(|((n, _, _), x)| format!("{n} = {x}"))
        .collect();
    Ok(format!(
        "soak {seconds} s at h = {h} s: {n} steps in {:.1} s wall, slowest step {:.3} ms, all outputs finite; energy balance worst |residual| {worst_residual:.3e} J of {scale:.3e} J (relative {:.2e}); at the end {}",
        t0.elapsed().as_secs_f64(),
        slowest.as_secs_f64() * 1e3,
        worst_residual / scale.max(f64::MIN_POSITIVE),
        bounds.join(", ")
    ))
}

/// 8 threads running the same trajectory must agree bit for bit with a serial run.
pub fn threads<M: Model>(p: &'static Profile, n: u64, h: f64) -> Result<String, String> {
    let serial = trajectory::<M>(p, n, h, 50);
    let handles: Vec<_> = (0..8)
        .map(|_| std::thread::spawn(move || trajectory::<M>(p, n, h, 50)))
        .collect();
    for (i, hd) in handles.into_iter().enumerate() {
        let got = hd.join().map_err(|_| format!("thread {i} panicked"))?;
        if got != serial {
            return Err(format!("thread {i} differs from the serial run"));
        }
    }
    Ok(format!(
        "8 threads x {n} steps of {h} s: bit-identical to serial ({} values compared each)",
        serial.len()
    ))
}

/// Runs sequences `first..first + count` (seed = index, even: co-simulation, odd: model
/// exchange) in this process; prints one summary line.
pub fn child<M: Model>(first: u64, count: u64, len: usize) -> i32 {
    let mut violations = 0;
    let (mut calls, mut slowest, mut slowest_op, mut over) =
        (0usize, Duration::ZERO, String::new(), 0u32);
    for seed in first..first + count {
        let kind = if seed % 2 == 0 {
            Fmi2Type::CoSimulation
        } else {
            Fmi2Type::ModelExchange
        };
        let ops = sequence(seed, len);
        match Session::<M>::new(kind).run(&ops) {
            Ok(r) => {
                calls += r.calls;
                if r.slowest > Duration::from_secs(1) {
                    over += 1;
                }
                if r.slowest > slowest {
                    slowest = r.slowest;
                    slowest_op = format!("seed {seed} {kind:?} {}", r.slowest_op);
                }
            }
            Err(v) => {
                violations += 1;
                println!("VIOLATION seed {seed} {kind:?}: {v:?}");
            }
        }
    }
    println!(
        "BATCH calls {calls} over1s {over} violations {violations} slowest_us {} {slowest_op}",
        slowest.as_micros()
    );
    0
}

/// The parent of [`child`]: `sequences` sequences in batches, each batch a child process
/// (`exe child FIRST COUNT LEN`) with a wall-clock limit; a child killed by a signal, or
/// not done in time, is a crash.
pub fn parent(exe: &std::path::Path, sequences: u64, batch: u64, len: usize) -> String {
    use std::process::{Command, Stdio};
    let (mut calls, mut over, mut violations, mut crashes, mut slowest, mut slowest_op) =
        (0u64, 0u64, 0u64, 0u64, 0u64, String::new());
    let t0 = Instant::now();
    let mut first = 0;
    while first < sequences {
        let count = batch.min(sequences - first);
        let mut ch = Command::new(exe)
            .args([
                "child",
                &first.to_string(),
                &count.to_string(),
                &len.to_string(),
            ])
            .stdout(Stdio::piped())
            .spawn()
            .expect("spawn a child");
        // Per-call limit 1 s: a batch may take at most 1 s per call plus slack.
        let limit = Duration::from_secs(10 + count * len as u64 / 50);
        let started = Instant::now();
        let status = loop {
            if let Some(s) = ch.try_wait().expect("wait") {
                break Some(s);
            }
            if started.elapsed() > limit {
                let _ = ch.kill();
                let _ = ch.wait();
                break None;
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        let mut text = String::new();
        if let Some(mut o) = ch.stdout.take() {
            use std::io::Read;
            let _ = o.read_to_string(&mut text);
        }
        match status {
            Some(s) if s.success() => {}
            other => {
                crashes += 1;
                println!("CRASH batch {first}..{}: {other:?}", first + count);
            }
        }
        for line in text.lines() {
            if line.starts_with("VIOLATION") {
                println!("{line}");
            }
            if let Some(rest) = line.strip_prefix("BATCH ") {
                let f: Vec<&str> = rest.split_whitespace().collect();
                calls += f[1].parse::<u64>().unwrap_or(0);
                over += f[3].parse::<u64>().unwrap_or(0);
                violations += f[5].parse::<u64>().unwrap_or(0);
                let us = f[7].parse::<u64>().unwrap_or(0);
                if us > slowest {
                    slowest = us;
                    slowest_op = f[8..].join(" ");
                }
            }
        }
        first += count;
    }
    format!(
        "{sequences} sequences of {len} calls ({calls} calls) in {:.0} s: {crashes} crashes, {violations} table violations, {over} sequences with a call over 1 s; slowest call {:.1} ms ({slowest_op})",
        t0.elapsed().as_secs_f64(),
        slowest as f64 / 1e3
    )
}

/// The command line of the per-FMU runner binaries:
/// `sequences N [LEN]`, `child FIRST COUNT LEN`, `soak SECONDS H`, `threads N H`, `worst`.
pub fn main_for<M: Model>(p: &'static Profile) -> i32 {
    let args: Vec<String> = std::env::args().collect();
    let num = |i: usize, d: f64| args.get(i).and_then(|s| s.parse::<f64>().ok()).unwrap_or(d);
    let name = M::MODEL_IDENTIFIER;
    match args.get(1).map(String::as_str) {
        Some("child") => child::<M>(
            num(2, 0.0) as u64,
            num(3, 1.0) as u64,
            num(4, 40.0) as usize,
        ),
        Some("sequences") => {
            let exe = std::env::current_exe().expect("own path");
            println!(
                "{name}: {}",
                parent(&exe, num(2, 100_000.0) as u64, 500, num(3, 40.0) as usize)
            );
            0
        }
        Some("soak") => match soak::<M>(p, num(2, 3600.0), num(3, 1e-3)) {
            Ok(s) => {
                println!("{name}: {s}");
                0
            }
            Err(e) => {
                println!("{name}: SOAK FAILED: {e}");
                1
            }
        },
        Some("worst") => {
            println!("{name}: {}", worst::<M>(p));
            0
        }
        Some("threads") => match threads::<M>(p, num(2, 2000.0) as u64, num(3, 1e-3)) {
            Ok(s) => {
                println!("{name}: {s}");
                0
            }
            Err(e) => {
                println!("{name}: THREADS FAILED: {e}");
                1
            }
        },
        _ => {
            eprintln!(
                "usage: sequences N [LEN] | child FIRST COUNT LEN | soak SECONDS H | threads N H | worst"
            );
            2
        }
    }
}
