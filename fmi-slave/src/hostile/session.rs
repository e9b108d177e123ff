//! One instance driven through the exported C functions and checked against the oracle.
#![allow(non_snake_case)]

mod fmi3;

use super::*;
use std::ptr::{null, null_mut};
use std::time::{Duration, Instant};

use crate::exports::*;
use crate::instance::{table, Instance, Phase, Quiet, Standard};
use crate::model::{Model, States};
use crate::types::*;
use crate::variables::{Access, BaseType};

/// A saved FMU state with what the oracle knew when it was taken.
#[derive(Clone, Copy)]
struct Saved {
    ptr: Fmi2FmuState,
    state: S,
    time: f64,
    bad: bool,
    /// The structural parameters (FMI 3.0): their value and whether it is no size.
    structural: (u64, bool),
    stop: Option<f64>,
    me: MeTimes,
    tame: bool,
    tight: bool,
}

/// Model exchange: the time set and the times that bound a later fmi3SetTime (FMI 3.0
/// section 3.2.1).
#[derive(Debug, Clone, Copy, Default, PartialEq)]
struct MeTimes {
    /// The time of the last fmiSetTime (or the start time).
    time: f64,
    /// The time at the last fmiCompletedIntegratorStep.
    last_step: Option<f64>,
    /// The time at the fmiCompletedIntegratorStep before it.
    previous_step: Option<f64>,
    /// The time at the last fmiEnterEventMode.
    event: Option<f64>,
}

impl MeTimes {
    /// The earliest time fmi3SetTime may set: startTime (0 in every sequence), the
    /// second-last fmi3CompletedIntegratorStep, the last fmi3EnterEventMode.
    fn floor(&self) -> f64 {
        [self.previous_step, self.event]
            .into_iter()
            .flatten()
            .fold(0.0, f64::max)
    }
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
    /// How often each of [`EVENTS`] happened.
    pub events: [u64; EVENTS.len()],
}

/// One instance driven by a sequence, with the oracle's view of it.
pub struct Session<M: Model> {
    pub(super) c: Fmi2Component,
    kind: Fmi2Type,
    standard: Standard,
    state: S,
    time: f64,
    bad: bool,
    /// FMI 3.0: the structural parameters' current value and whether it is invalid (0).
    structural: (u64, bool),
    /// The stop time of the experiment, if defined.
    stop: Option<f64>,
    /// Model exchange: the times of fmiSetTime, fmiCompletedIntegratorStep, fmiEnterEventMode.
    me: MeTimes,
    /// No input beyond 1 in magnitude was accepted since the start or the last fmiReset (in
    /// the run that led to the FMU's state): a 1 ms step must then succeed.
    tame: bool,
    /// FMI 3.0: initialised at the tolerance 1e-17 ([`Op::EnterInitTight`]): a 1 ms step
    /// may be discarded.
    tight: bool,
    /// How often each of [`EVENTS`] happened.
    events: [u64; EVENTS.len()],
    saved: Vec<Saved>,
    _m: std::marker::PhantomData<M>,
}

impl<M: Model> Session<M> {
    /// A fresh instance of `kind` (created as fmi2Instantiate does, with a silent logger).
    pub fn new(kind: Fmi2Type) -> Self {
        Self::with_standard(kind, Standard::Fmi2)
    }

    /// A fresh instance of `kind` for `standard` (created as the standard's instantiate
    /// function does, with a silent logger), driven through that standard's functions.
    pub fn with_standard(kind: Fmi2Type, standard: Standard) -> Self {
        let inst = Instance::<M>::with_standard("hostile", kind, standard, Box::new(Quiet), true);
        Self {
            c: Box::into_raw(Box::new(inst)) as Fmi2Component,
            kind,
            standard,
            state: S::Instantiated,
            time: 0.0,
            bad: false,
            structural: (Self::structural_start(), false),
            stop: None,
            me: MeTimes::default(),
            tame: true,
            tight: false,
            events: [0; EVENTS.len()],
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

    /// A state saved now, at `ptr`, with what the oracle knows now.
    fn saved_now(&self, ptr: Fmi2FmuState) -> Saved {
        Saved {
            ptr,
            state: self.state,
            time: self.time,
            bad: self.bad,
            structural: self.structural,
            stop: self.stop,
            me: self.me,
            tame: self.tame,
            tight: self.tight,
        }
    }

    /// The value references of the continuous states, in state order.
    fn state_vrs() -> Vec<u32> {
        let t = table::<M>();
        t.state_names()
            .iter()
            .filter_map(|n| t.by_name(n).map(|v| v.vr))
            .collect()
    }

    /// Whether the table has a structural parameter.
    fn has_structural() -> bool {
        M::variables().iter().any(|v| v.structural)
    }

    /// The start value of the table's structural parameters (0 if there are none).
    fn structural_start() -> u64 {
        M::variables()
            .iter()
            .find(|v| v.structural)
            .and_then(|v| v.start_text())
            .and_then(|t| t.parse().ok())
            .unwrap_or(0)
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
        if self.standard == Standard::Fmi3 {
            let ok_now = allowed3(self.kind, self.state, op);
            let status = self.call3(op)?;
            self.follow(op, ok_now, status)?;
            return Ok(status);
        }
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
                Op::SetupStop(stop) => fmi2SetupExperiment::<M>(c, 0, 0.0, 0.0, 1, stop),
                Op::EnterInit => fmi2EnterInitializationMode::<M>(c),
                Op::ExitInit => fmi2ExitInitializationMode::<M>(c),
                Op::DoStep(h) => fmi2DoStep::<M>(c, self.time, h, FMI2_TRUE),
                Op::Retry => fmi2DoStep::<M>(c, self.time, RETRY_STEP, FMI2_TRUE),
                Op::SetStates(x) => {
                    let vrs = Self::state_vrs();
                    let v = vec![x; vrs.len()];
                    fmi2SetReal::<M>(c, vrs.as_ptr(), vrs.len(), v.as_ptr())
                }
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
                        self.saved.push(self.saved_now(p));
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
                    let from = self.saved[i % n_saved];
                    let ptr = from.ptr;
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
                        self.saved.push(Saved { ptr: p, ..from });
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
                Op::EnterConfiguration
                | Op::ExitConfiguration
                | Op::WrongValueCount
                | Op::SetStructural(_)
                | Op::GetArrays
                | Op::EnterInitStop(_)
                | Op::EnterInitTight
                | Op::GetNumberOf => return Err(format!("{op:?} is an FMI 3.0 op")),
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

    /// Whether `op`, allowed in the state, has arguments the standard refuses (it must fail).
    fn refused_by_value(&self, op: Op) -> bool {
        match op {
            Op::DoStep(h) => !(h > 0.0 && h.is_finite()) || past_stop(self.time, h, self.stop),
            Op::Retry => past_stop(self.time, RETRY_STEP, self.stop),
            Op::SetInputs(x) | Op::MoveStates(x) | Op::SetStates(x) => !x.is_finite(),
            // FMI 3.0 section 3.2.1: not before startTime, the second-last
            // fmi3CompletedIntegratorStep and the last fmi3EnterEventMode.
            Op::SetTime(x) => {
                !x.is_finite() || (self.standard == Standard::Fmi3 && x < self.me.floor())
            }
            Op::NullArgument | Op::UnknownReference | Op::DamagedBlob(_) | Op::WrongValueCount => {
                true
            }
            // FMI 3.0 section 2.3.6: not in an FMU without structural parameters.
            Op::EnterConfiguration => !Self::has_structural(),
            Op::GetStatus(k) => !(0..=3).contains(&k),
            _ => false,
        }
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
        let fmi3 = self.standard == Standard::Fmi3;
        let error_state = match self.standard {
            Standard::Fmi2 => S::Error,
            Standard::Fmi3 => S::Terminated,
        };
        if !ok_now {
            if status != F::Error {
                return Err(format!(
                    "not allowed in {:?} but returned {status:?}",
                    self.state
                ));
            }
            let getter = matches!(
                op,
                Op::GetReals
                    | Op::GetOthers
                    | Op::GetArrays
                    | Op::NullArgument
                    | Op::UnknownReference
                    | Op::WrongValueCount
            );
            let event = match op {
                Op::SetTime(_) if self.state == S::Event => Some(6),
                Op::GetNumberOf if self.kind == Fmi2Type::CoSimulation => Some(8),
                _ if getter && self.state == S::Configuration => Some(9),
                _ => None,
            };
            if let Some(e) = event.filter(|_| fmi3) {
                self.events[e] += 1;
            }
            self.state = error_state;
            return Ok(());
        }
        let must = |cond: bool, what: &str| {
            if cond {
                Ok(())
            } else {
                Err(format!("returned {status:?} in {:?}: {what}", self.state))
            }
        };
        let illegal = self.refused_by_value(op);
        match status {
            F::Fatal => return Err("fmi2Fatal: a panic was caught".into()),
            F::Pending | F::Warning => return Err(format!("unexpected {status:?}")),
            F::Error => {
                // FMI 3.0: calculated values have none before initialisation.
                let data_dependent = illegal
                    || match op {
                        Op::GetReals | Op::GetArrays if self.state == S::Instantiated && fmi3 => {
                            true
                        }
                        Op::ExitInit => self.bad || self.structural.1,
                        Op::SetState(_) | Op::FreeState(_) | Op::SerializeRoundTrip(_) => {
                            self.saved.is_empty()
                        }
                        // Outputs may not be computable in Error (e.g. after refused
                        // settings) or after a model-exchange host moved the states far.
                        Op::GetReals | Op::GetDerivatives | Op::GetArrays => {
                            matches!(
                                self.state,
                                S::Error | S::Init | S::Terminated | S::StepFailed
                            ) || self.bad
                                || self.structural.1
                                || self.kind == Fmi2Type::ModelExchange
                        }
                        _ => false,
                    };
                must(
                    data_dependent,
                    "an allowed call with valid arguments failed",
                )?;
                match op {
                    Op::DoStep(h) if h > 0.0 && h.is_finite() && illegal => self.events[0] += 1,
                    Op::Retry if illegal => self.events[0] += 1,
                    Op::SetTime(x) if x.is_finite() && illegal => self.events[5] += 1,
                    _ => {}
                }
                self.state = error_state;
                return Ok(());
            }
            F::Discard => {
                match op {
                    Op::DoStep(_) | Op::Retry => {
                        must(!illegal, "a step the standard refuses was discarded")?;
                        // FMI 3.0 (2.2.3): the FMU is in the same state as before the call.
                        if fmi3 {
                            must(
                                op != Op::Retry || !self.tame || self.tight,
                                "a 1 ms retry from a tame state after a discarded step was discarded",
                            )?;
                            if op != Op::Retry {
                                self.events[2] += 1;
                            }
                        } else {
                            self.state = S::StepFailed;
                        }
                    }
                    Op::GetStatus(k) => must(k != 0, "fmi2DoStepStatus is answered")?,
                    _ => must(false, "only fmi2DoStep and status queries discard")?,
                }
                return Ok(());
            }
            F::Ok => {}
        }
        must(
            !illegal,
            "a call with arguments the standard refuses succeeded (a bad step size, a step past stopTime, a non-finite value, fmi3SetTime backwards, a NULL, unknown or damaged argument, Configuration Mode without structural parameters)",
        )?;
        match op {
            Op::DoStep(_) | Op::Retry if self.stop.is_some() => self.events[1] += 1,
            _ => {}
        }
        match op {
            Op::Retry => self.events[3] += 1,
            Op::SetStates(_) => self.events[4] += 1,
            Op::GetNumberOf => self.events[7] += 1,
            _ => {}
        }
        match op {
            Op::DoStep(h) => self.time += h,
            Op::Retry => self.time += RETRY_STEP,
            Op::SetInputs(x) => self.tame &= x.abs() <= 1.0,
            Op::SetTime(x) => self.me.time = x,
            Op::GetStatus(k) => must(k == 0 || k == 2 || k == 3, "only kinds 0, 2, 3 answer")?,
            Op::ExitInit => {
                must(
                    !self.bad && !self.structural.1,
                    "fmiExitInitializationMode accepted a NaN parameter or a zero array size",
                )?;
                self.state = match self.kind {
                    Fmi2Type::CoSimulation => S::StepComplete,
                    Fmi2Type::ModelExchange => S::Event,
                };
            }
            Op::EnterInit | Op::EnterInitStop(_) | Op::EnterInitTight => {
                self.state = S::Init;
                if fmi3 {
                    // fmi3EnterInitializationMode sets the start time (0), the stop time and
                    // the tolerance.
                    self.time = 0.0;
                    self.me = MeTimes::default();
                    self.stop = match op {
                        Op::EnterInitStop(stop) => Some(stop),
                        _ => None,
                    };
                    self.tight = op == Op::EnterInitTight;
                }
            }
            Op::EnterConfiguration => self.state = S::Configuration,
            Op::ExitConfiguration => self.state = S::Instantiated,
            Op::Terminate => self.state = S::Terminated,
            Op::Reset => {
                self.state = S::Instantiated;
                self.time = 0.0;
                self.bad = false;
                self.structural = (Self::structural_start(), false);
                self.stop = None;
                self.me = MeTimes::default();
                self.tame = true;
                self.tight = false;
            }
            Op::SetupExperiment | Op::SetupStop(_) => {
                self.time = 0.0;
                self.me = MeTimes::default();
                self.stop = match op {
                    Op::SetupStop(stop) => Some(stop),
                    _ => None,
                };
            }
            Op::BadParameter => self.bad = true,
            Op::SetStructural(n) => self.structural = (n, n == 0),
            Op::SetParameter => self.bad = false,
            Op::EnterEventMode => {
                self.state = S::Event;
                self.me.event = Some(self.me.time);
            }
            Op::CompletedIntegratorStep => {
                self.me.previous_step = self.me.last_step;
                self.me.last_step = Some(self.me.time);
            }
            Op::EnterContinuousTimeMode => self.state = S::Continuous,
            Op::SetState(i) => {
                let s = &self.saved[i % self.saved.len()];
                (
                    self.state,
                    self.time,
                    self.bad,
                    self.structural,
                    self.stop,
                    self.me,
                    self.tame,
                    self.tight,
                ) = (
                    s.state,
                    s.time,
                    s.bad,
                    s.structural,
                    s.stop,
                    s.me,
                    s.tame,
                    s.tight,
                );
            }
            _ => {}
        }
        Ok(())
    }

    /// Runs a sequence; the first call the table disagrees with is a violation.
    pub fn run(&mut self, ops: &[Op]) -> Result<Report, Violation> {
        let mut report = Report::default();
        for (index, &op) in ops.iter().enumerate() {
            self.make(index, op, &mut report)?;
        }
        report.events = self.events;
        Ok(report)
    }

    /// A sequence of `len` ops drawn as it runs, from `seed`: each call, 13 times in 16, is one
    /// the table allows in the state the oracle is in, with arguments it accepts and that do
    /// not doom fmiExitInitializationMode (the first of up to 64 drawn codes); twice in 16 one
    /// it allows with any arguments, once in 16 any op; so that the sequence spends its calls
    /// in the states after initialisation rather than in Terminated. Returns the ops made
    /// with the result.
    pub fn run_guided(&mut self, seed: u64, len: usize) -> (Vec<Op>, Result<Report, Violation>) {
        let mut rng = seed;
        let mut ops = Vec::with_capacity(len);
        let mut report = Report::default();
        for index in 0..len {
            // 0: any op; 1 and 2: one the table allows in the state, arguments as drawn;
            // else one it allows with its arguments.
            let kind = splitmix(&mut rng) % 16;
            let mut op = Op::from_code(splitmix(&mut rng) as u32);
            for _ in 0..64 {
                if kind == 0 || self.allows(op, kind <= 2) {
                    break;
                }
                op = Op::from_code(splitmix(&mut rng) as u32);
            }
            ops.push(op);
            if let Err(v) = self.make(index, op, &mut report) {
                return (ops, Err(v));
            }
        }
        report.events = self.events;
        (ops, Ok(report))
    }

    /// Whether the table allows `op` (of an FMI 2.0 sequence) in the oracle's state, and
    /// unless `any_arguments`, with its arguments and leaving a later
    /// fmiExitInitializationMode possible.
    fn allows(&self, op: Op, any_arguments: bool) -> bool {
        let op = match self.standard {
            Standard::Fmi2 => op,
            Standard::Fmi3 => op.in_fmi3(),
        };
        let table = match self.standard {
            Standard::Fmi2 => allowed(self.kind, self.state, op),
            Standard::Fmi3 => allowed3(self.kind, self.state, op),
        };
        table
            && (any_arguments
                || !self.refused_by_value(op)
                    && !matches!(op, Op::BadParameter | Op::SetStructural(0)))
    }

    /// Makes the call of `op` (an op of an FMI 2.0 sequence, in the standard's terms) and
    /// checks it, with the retry after a discarded FMI 3.0 step.
    fn make(&mut self, index: usize, op: Op, report: &mut Report) -> Result<(), Violation> {
        let mut op = match self.standard {
            Standard::Fmi2 => op,
            Standard::Fmi3 => op.in_fmi3(),
        };
        loop {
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
            let status = r.map_err(violation)?;
            let actual = S::of(self.phase());
            if actual != self.state {
                return Err(violation(format!(
                    "the instance is in {actual:?}, the table says {:?}",
                    self.state
                )));
            }
            // FMI 3.0 (2.2.3): after a discarded step the importer may call fmi3DoStep again
            // with other arguments; every discarded step is retried with 1 ms.
            let discarded_step = matches!(op, Op::DoStep(_)) && status == Fmi2Status::Discard;
            if self.standard == Standard::Fmi3 && discarded_step {
                op = Op::Retry;
                continue;
            }
            return Ok(());
        }
    }
}

impl<M: Model> Drop for Session<M> {
    fn drop(&mut self) {
        // SAFETY: the saved states and the instance are live and freed exactly once here (the
        // FMI 2.0 functions free the FMI 3.0 instances' states alike: the same core).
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
        .map(|_| Op::from_code(splitmix(&mut s) as u32))
        .collect()
}

/// The next number of the SplitMix64 generator with state `s`.
fn splitmix(s: &mut u64) -> u64 {
    *s = s.wrapping_add(0x9e37_79b9_7f4a_7c15);
    let mut z = *s;
    z = (z ^ (z >> 30)).wrapping_mul(0xbf58_476d_1ce4_e5b9);
    z = (z ^ (z >> 27)).wrapping_mul(0x94d0_49bb_1331_11eb);
    z ^ (z >> 31)
}
