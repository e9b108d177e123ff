//! One instance driven through the exported C functions and checked against the oracle.
#![allow(non_snake_case)]

use super::*;
use std::ptr::{null, null_mut};
use std::time::{Duration, Instant};

use fmi_export::exports::*;
use fmi_export::exports3::*;
use fmi_export::instance::{table, Instance, Phase, Quiet, Standard};
use fmi_export::model::{Model, States};
use fmi_export::types::*;
use fmi_export::types3::*;
use fmi_export::variables::{Access, BaseType};

/// The call of the session's standard: the FMI 2.0 function with its arguments or the
/// FMI 3.0 one with its own, its status as the FMI 2.0 status of the same value (the oracle
/// follows both). Each op is written once, naming the function of each standard.
macro_rules! either {
    ($session:expr, $f2:ident($($a2:expr),*), $f3:ident($($a3:expr),*)) => {
        match $session.standard {
            Standard::Fmi2 => $f2::<M>($($a2),*),
            Standard::Fmi3 => two($f3::<M>($($a3),*)),
        }
    };
}

/// An FMI 3.0 status as the FMI 2.0 status of the same value.
fn two(s: Fmi3Status) -> Fmi2Status {
    match s {
        Fmi3Status::Ok => Fmi2Status::Ok,
        Fmi3Status::Warning => Fmi2Status::Warning,
        Fmi3Status::Discard => Fmi2Status::Discard,
        Fmi3Status::Error => Fmi2Status::Error,
        Fmi3Status::Fatal => Fmi2Status::Fatal,
    }
}

/// What the oracle knows of the instance beyond the component: where it is in the table
/// and what the standard lets depend on history.
#[derive(Debug, Clone, Copy, PartialEq)]
struct Known {
    state: S,
    time: f64,
    /// A parameter was set to NaN (fmiExitInitializationMode must fail).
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
}

impl Known {
    /// A fresh instance's (after instantiation or fmiReset) with the structural
    /// parameters' start value.
    fn start(structural: u64) -> Self {
        Self {
            state: S::Instantiated,
            time: 0.0,
            bad: false,
            structural: (structural, false),
            stop: None,
            me: MeTimes::default(),
            tame: true,
            tight: false,
        }
    }
}

/// A saved FMU state with what the oracle knew when it was taken.
#[derive(Clone, Copy)]
struct Saved {
    ptr: Fmi2FmuState,
    known: Known,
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
    /// What the oracle knows of the instance.
    known: Known,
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
            known: Known::start(Self::structural_start()),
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
        self.known.state = S::Fatal;
    }

    /// A state saved now, at `ptr`, with what the oracle knows now.
    fn saved_now(&self, ptr: Fmi2FmuState) -> Saved {
        Saved {
            ptr,
            known: self.known,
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

    fn first_real_parameter() -> Option<(u32, f64)> {
        M::variables().iter().find_map(|v| match v.access {
            Access::RealParameter { get, .. } => Some((v.vr, get(&M::Settings::default()))),
            _ => None,
        })
    }

    /// fmi2GetReal / fmi3GetFloat64 (`n` values).
    unsafe fn get_reals(&self, vr: *const u32, nvr: usize, v: *mut f64, n: usize) -> Fmi2Status {
        let c = self.c;
        // SAFETY: the caller's: `c` is live, the arrays hold what is passed.
        unsafe {
            either!(
                self,
                fmi2GetReal(c, vr, nvr, v),
                fmi3GetFloat64(c, vr, nvr, v, n)
            )
        }
    }

    /// fmi2SetReal / fmi3SetFloat64 of `values`.
    unsafe fn set_reals(&self, vrs: &[u32], values: &[f64]) -> Fmi2Status {
        let (c, n, v) = (self.c, vrs.len(), values.as_ptr());
        // SAFETY: the caller's: `c` is live; `values` holds one value per reference.
        unsafe {
            either!(
                self,
                fmi2SetReal(c, vrs.as_ptr(), n, v),
                fmi3SetFloat64(c, vrs.as_ptr(), n, v, values.len())
            )
        }
    }

    /// Makes one call, through the functions of the session's standard; returns its status
    /// (an FMI 3.0 status as the FMI 2.0 status of the same value) and whether the oracle
    /// accepts it.
    fn call(&mut self, op: Op) -> Result<Fmi2Status, String> {
        let fmi3 = self.standard == Standard::Fmi3;
        let ok_now = self.table_allows(op);
        let c = self.c;
        let nx = M::States::LEN;
        let t = table::<M>();
        let of = |base: BaseType| -> Vec<u32> {
            t.0.iter()
                .filter(|v| v.base_type() == base)
                .map(|v| v.vr)
                .collect()
        };
        let structural: Vec<u32> = t.0.iter().filter(|v| v.structural).map(|v| v.vr).collect();
        let inputs: Vec<u32> = t.inputs().iter().map(|v| v.vr).collect();
        let n_saved = self.saved.len();
        // SAFETY: `c` is live; every array passed has the length passed; saved states are
        // live (freed ones are removed from `saved`).
        let status = unsafe {
            match op {
                // The ops of one standard.
                Op::SetupExperiment | Op::SetupStop(_) | Op::GetStatus(_) | Op::CancelStep
                    if fmi3 =>
                {
                    return Err(format!("{op:?} is an FMI 2.0 op"))
                }
                Op::EnterConfiguration
                | Op::ExitConfiguration
                | Op::WrongValueCount
                | Op::SetStructural(_)
                | Op::GetArrays
                | Op::EnterInitStop(_)
                | Op::EnterInitTight
                | Op::GetNumberOf
                    if !fmi3 =>
                {
                    return Err(format!("{op:?} is an FMI 3.0 op"))
                }
                Op::SetupExperiment => fmi2SetupExperiment::<M>(c, 0, 0.0, 0.0, 0, 0.0),
                Op::SetupStop(stop) => fmi2SetupExperiment::<M>(c, 0, 0.0, 0.0, 1, stop),
                Op::GetStatus(kind) => match kind {
                    2 => fmi2GetRealStatus::<M>(c, kind, &mut 0.0),
                    3 => fmi2GetBooleanStatus::<M>(c, kind, &mut 0),
                    _ => fmi2GetStatus::<M>(c, kind, &mut Fmi2Status::Ok),
                },
                Op::CancelStep => fmi2CancelStep::<M>(c),
                Op::EnterInitStop(stop) => two(fmi3EnterInitializationMode::<M>(
                    c, 0, 0.0, 0.0, FMI3_TRUE, stop,
                )),
                Op::EnterInitTight => two(fmi3EnterInitializationMode::<M>(
                    c, FMI3_TRUE, 1e-17, 0.0, 0, 0.0,
                )),
                Op::EnterConfiguration => two(fmi3EnterConfigurationMode::<M>(c)),
                Op::ExitConfiguration => two(fmi3ExitConfigurationMode::<M>(c)),
                Op::GetNumberOf => {
                    let (mut n, mut m) = (usize::MAX, usize::MAX);
                    let s = fmi3GetNumberOfContinuousStates::<M>(c, &mut n);
                    if s != Fmi3Status::Ok {
                        two(s)
                    } else if n != nx {
                        return Err(format!("{n} continuous states; the FMU has {nx}"));
                    } else {
                        let s = fmi3GetNumberOfEventIndicators::<M>(c, &mut m);
                        if s == Fmi3Status::Ok && m != 0 {
                            return Err(format!("{m} event indicators; the FMU has none"));
                        }
                        two(s)
                    }
                }
                Op::WrongValueCount => {
                    let vrs = of(BaseType::Real);
                    self.get_reals(vrs.as_ptr(), 1, [0.0; 2].as_mut_ptr(), 2)
                }
                Op::SetStructural(n) => {
                    let values = vec![n; structural.len()];
                    if structural.is_empty() {
                        // No structural parameter: a UInt64 reference that is none.
                        two(fmi3SetUInt64::<M>(c, &u32::MAX, 1, &n, 1))
                    } else {
                        let (vrs, k) = (structural.as_ptr(), structural.len());
                        two(fmi3SetUInt64::<M>(c, vrs, k, values.as_ptr(), values.len()))
                    }
                }
                Op::GetArrays => {
                    let vrs: Vec<u32> = M::arrays().iter().map(|a| a.vr).collect();
                    let n = usize::try_from(self.known.structural.0).unwrap_or(0) * vrs.len();
                    let mut v = vec![0.0; n];
                    self.get_reals(vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), n)
                }
                // The ops of both.
                Op::EnterInit => either!(
                    self,
                    fmi2EnterInitializationMode(c),
                    fmi3EnterInitializationMode(c, 0, 0.0, 0.0, 0, 0.0)
                ),
                Op::ExitInit => {
                    either!(
                        self,
                        fmi2ExitInitializationMode(c),
                        fmi3ExitInitializationMode(c)
                    )
                }
                Op::DoStep(_) | Op::Retry => {
                    let h = match op {
                        Op::DoStep(h) => h,
                        _ => RETRY_STEP,
                    };
                    let (t, m) = (self.known.time, &mut 0.0);
                    either!(
                        self,
                        fmi2DoStep(c, t, h, FMI2_TRUE),
                        fmi3DoStep(c, t, h, FMI3_TRUE, &mut 0, &mut 0, &mut 0, m)
                    )
                }
                Op::SetStates(x) => {
                    let vrs = Self::state_vrs();
                    self.set_reals(&vrs, &vec![x; vrs.len()])
                }
                Op::Terminate => either!(self, fmi2Terminate(c), fmi3Terminate(c)),
                Op::Reset => either!(self, fmi2Reset(c), fmi3Reset(c)),
                Op::GetReals => {
                    let vrs = of(BaseType::Real);
                    let mut v = vec![0.0; vrs.len()];
                    self.get_reals(vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), v.len())
                }
                Op::GetOthers => {
                    // Integer (FMI 3.0: Int32, and UInt64 for the structural parameters) and
                    // Boolean.
                    let ints: Vec<u32> = of(BaseType::Integer)
                        .into_iter()
                        .filter(|vr| !fmi3 || !structural.contains(vr))
                        .collect();
                    let bools = of(BaseType::Boolean);
                    let (vi, ni, mut i) = (ints.as_ptr(), ints.len(), vec![0; ints.len()]);
                    let (vb, nb) = (bools.as_ptr(), bools.len());
                    let s1 = either!(
                        self,
                        fmi2GetInteger(c, vi, ni, i.as_mut_ptr()),
                        fmi3GetInt32(c, vi, ni, i.as_mut_ptr(), ni)
                    );
                    let s2 = if fmi3 {
                        let mut n = vec![0u64; structural.len()];
                        let (vs, ns) = (structural.as_ptr(), structural.len());
                        two(fmi3GetUInt64::<M>(c, vs, ns, n.as_mut_ptr(), ns))
                    } else {
                        Fmi2Status::Ok
                    };
                    if s1 != Fmi2Status::Ok {
                        s1
                    } else if s2 != Fmi2Status::Ok {
                        s2
                    } else {
                        either!(
                            self,
                            fmi2GetBoolean(c, vb, nb, vec![0; nb].as_mut_ptr()),
                            fmi3GetBoolean(c, vb, nb, vec![0; nb].as_mut_ptr(), nb)
                        )
                    }
                }
                Op::SetInputs(x) => self.set_reals(&inputs, &vec![x; inputs.len()]),
                Op::SetParameter | Op::BadParameter => match Self::first_real_parameter() {
                    Some((vr, start)) => {
                        let x = if op == Op::BadParameter {
                            f64::NAN
                        } else {
                            start
                        };
                        self.set_reals(&[vr], &[x])
                    }
                    // No call made: nothing for the oracle to follow.
                    None => return Ok(Fmi2Status::Ok),
                },
                Op::NullArgument => {
                    let vrs = of(BaseType::Real);
                    self.get_reals(vrs.as_ptr(), 1, null_mut(), 1)
                }
                Op::UnknownReference => self.get_reals(&u32::MAX, 1, &mut 0.0, 1),
                Op::GetState => {
                    let mut p: Fmi2FmuState = null_mut();
                    let s = either!(self, fmi2GetFMUstate(c, &mut p), fmi3GetFMUState(c, &mut p));
                    if s == Fmi2Status::Ok {
                        self.saved.push(self.saved_now(p));
                    }
                    s
                }
                Op::SetState(_)
                | Op::FreeState(_)
                | Op::SerializeRoundTrip(_)
                | Op::DamagedBlob(_)
                    if n_saved == 0 =>
                {
                    // No saved state: a NULL one, which must be refused.
                    match op {
                        Op::SetState(_) => {
                            either!(
                                self,
                                fmi2SetFMUstate(c, null_mut()),
                                fmi3SetFMUState(c, null_mut())
                            )
                        }
                        Op::FreeState(_) => either!(
                            self,
                            fmi2FreeFMUstate(c, null_mut()),
                            fmi3FreeFMUState(c, null_mut())
                        ),
                        _ => either!(
                            self,
                            fmi2DeSerializeFMUstate(c, null(), 0, null_mut()),
                            fmi3DeserializeFMUState(c, null(), 0, null_mut())
                        ),
                    }
                }
                Op::SetState(i) => {
                    let p = self.saved[i % n_saved].ptr;
                    either!(self, fmi2SetFMUstate(c, p), fmi3SetFMUState(c, p))
                }
                Op::FreeState(i) => {
                    let mut p = self.saved[i % n_saved].ptr;
                    let s = either!(
                        self,
                        fmi2FreeFMUstate(c, &mut p),
                        fmi3FreeFMUState(c, &mut p)
                    );
                    if s == Fmi2Status::Ok {
                        self.saved.remove(i % n_saved);
                    }
                    s
                }
                Op::SerializeRoundTrip(i) | Op::DamagedBlob(i) => {
                    let from = self.saved[i % n_saved];
                    let ptr = from.ptr;
                    let mut size = 0usize;
                    let s = either!(
                        self,
                        fmi2SerializedFMUstateSize(c, ptr, &mut size),
                        fmi3SerializedFMUStateSize(c, ptr, &mut size)
                    );
                    if s != Fmi2Status::Ok {
                        return self.followed(op, ok_now, s);
                    }
                    let mut bytes = vec![0u8; size];
                    let b = bytes.as_mut_ptr();
                    let s = either!(
                        self,
                        fmi2SerializeFMUstate(c, ptr, b.cast(), size),
                        fmi3SerializeFMUState(c, ptr, b, size)
                    );
                    if s != Fmi2Status::Ok {
                        return self.followed(op, ok_now, s);
                    }
                    if op == Op::DamagedBlob(i) {
                        let k = i % size.max(1);
                        bytes[k] = bytes[k].wrapping_add(1);
                    }
                    let mut p: Fmi2FmuState = null_mut();
                    let b = bytes.as_ptr();
                    let s = either!(
                        self,
                        fmi2DeSerializeFMUstate(c, b.cast(), size, &mut p),
                        fmi3DeserializeFMUState(c, b, size, &mut p)
                    );
                    if s == Fmi2Status::Ok {
                        self.saved.push(Saved { ptr: p, ..from });
                    }
                    s
                }
                Op::SetDebugLogging => either!(
                    self,
                    fmi2SetDebugLogging(c, FMI2_TRUE, 0, null()),
                    fmi3SetDebugLogging(c, FMI3_TRUE, 0, null())
                ),
                Op::EnterEventMode => either!(self, fmi2EnterEventMode(c), fmi3EnterEventMode(c)),
                Op::NewDiscreteStates => {
                    let mut info = Fmi2EventInfo {
                        new_discrete_states_needed: 0,
                        terminate_simulation: 0,
                        nominals_of_continuous_states_changed: 0,
                        values_of_continuous_states_changed: 0,
                        next_event_time_defined: 0,
                        next_event_time: 0.0,
                    };
                    let (a, b, d, e, f) = (&mut 0, &mut 0, &mut 0, &mut 0, &mut 0);
                    either!(
                        self,
                        fmi2NewDiscreteStates(c, &mut info),
                        fmi3UpdateDiscreteStates(c, a, b, d, e, f, &mut 0.0)
                    )
                }
                Op::EnterContinuousTimeMode => either!(
                    self,
                    fmi2EnterContinuousTimeMode(c),
                    fmi3EnterContinuousTimeMode(c)
                ),
                Op::CompletedIntegratorStep => either!(
                    self,
                    fmi2CompletedIntegratorStep(c, FMI2_TRUE, &mut 0, &mut 0),
                    fmi3CompletedIntegratorStep(c, FMI3_TRUE, &mut 0, &mut 0)
                ),
                Op::SetTime(t) => either!(self, fmi2SetTime(c, t), fmi3SetTime(c, t)),
                Op::MoveStates(dx) => {
                    let mut x = vec![0.0; nx];
                    let p = x.as_mut_ptr();
                    let s = either!(
                        self,
                        fmi2GetContinuousStates(c, p, nx),
                        fmi3GetContinuousStates(c, p, nx)
                    );
                    if s != Fmi2Status::Ok {
                        s
                    } else {
                        x.iter_mut().for_each(|v| *v += dx);
                        let p = x.as_ptr();
                        either!(
                            self,
                            fmi2SetContinuousStates(c, p, nx),
                            fmi3SetContinuousStates(c, p, nx)
                        )
                    }
                }
                Op::GetDerivatives => {
                    let mut dx = vec![0.0; nx];
                    let p = dx.as_mut_ptr();
                    let s = either!(
                        self,
                        fmi2GetDerivatives(c, p, nx),
                        fmi3GetContinuousStateDerivatives(c, p, nx)
                    );
                    let s = if s != Fmi2Status::Ok {
                        s
                    } else {
                        either!(
                            self,
                            fmi2GetEventIndicators(c, null_mut(), 0),
                            fmi3GetEventIndicators(c, null_mut(), 0)
                        )
                    };
                    if s != Fmi2Status::Ok {
                        s
                    } else {
                        either!(
                            self,
                            fmi2GetNominalsOfContinuousStates(c, p, nx),
                            fmi3GetNominalsOfContinuousStates(c, p, nx)
                        )
                    }
                }
            }
        };
        self.followed(op, ok_now, status)
    }

    /// [`Session::follow`], then the status.
    fn followed(&mut self, op: Op, ok_now: bool, status: Fmi2Status) -> Result<Fmi2Status, String> {
        self.follow(op, ok_now, status)?;
        Ok(status)
    }

    /// Whether `op`, allowed in the state, has arguments the standard refuses (it must fail).
    fn refused_by_value(&self, op: Op) -> bool {
        match op {
            Op::DoStep(h) => {
                !(h > 0.0 && h.is_finite()) || past_stop(self.known.time, h, self.known.stop)
            }
            Op::Retry => past_stop(self.known.time, RETRY_STEP, self.known.stop),
            Op::SetInputs(x) | Op::MoveStates(x) | Op::SetStates(x) => !x.is_finite(),
            // FMI 3.0 section 3.2.1: not before startTime, the second-last
            // fmi3CompletedIntegratorStep and the last fmi3EnterEventMode.
            Op::SetTime(x) => {
                !x.is_finite() || (self.standard == Standard::Fmi3 && x < self.known.me.floor())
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
        if self.known.state == S::Fatal {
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
                    self.known.state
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
                Op::SetTime(_) if self.known.state == S::Event => Some(6),
                Op::GetNumberOf if self.kind == Fmi2Type::CoSimulation => Some(8),
                _ if getter && self.known.state == S::Configuration => Some(9),
                _ => None,
            };
            if let Some(e) = event.filter(|_| fmi3) {
                self.events[e] += 1;
            }
            self.known.state = error_state;
            return Ok(());
        }
        let must = |cond: bool, what: &str| {
            if cond {
                Ok(())
            } else {
                Err(format!(
                    "returned {status:?} in {:?}: {what}",
                    self.known.state
                ))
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
                        Op::GetReals | Op::GetArrays
                            if self.known.state == S::Instantiated && fmi3 =>
                        {
                            true
                        }
                        Op::ExitInit => self.known.bad || self.known.structural.1,
                        Op::SetState(_) | Op::FreeState(_) | Op::SerializeRoundTrip(_) => {
                            self.saved.is_empty()
                        }
                        // Outputs may not be computable in Error (e.g. after refused
                        // settings) or after a model-exchange host moved the states far.
                        Op::GetReals | Op::GetDerivatives | Op::GetArrays => {
                            matches!(
                                self.known.state,
                                S::Error | S::Init | S::Terminated | S::StepFailed
                            ) || self.known.bad
                                || self.known.structural.1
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
                self.known.state = error_state;
                return Ok(());
            }
            F::Discard => {
                match op {
                    Op::DoStep(_) | Op::Retry => {
                        must(!illegal, "a step the standard refuses was discarded")?;
                        // FMI 3.0 (2.2.3): the FMU is in the same state as before the call.
                        if fmi3 {
                            must(
                                op != Op::Retry || !self.known.tame || self.known.tight,
                                "a 1 ms retry from a tame state after a discarded step was discarded",
                            )?;
                            if op != Op::Retry {
                                self.events[2] += 1;
                            }
                        } else {
                            self.known.state = S::StepFailed;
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
            Op::DoStep(_) | Op::Retry if self.known.stop.is_some() => self.events[1] += 1,
            _ => {}
        }
        match op {
            Op::Retry => self.events[3] += 1,
            Op::SetStates(_) => self.events[4] += 1,
            Op::GetNumberOf => self.events[7] += 1,
            _ => {}
        }
        match op {
            Op::DoStep(h) => self.known.time += h,
            Op::Retry => self.known.time += RETRY_STEP,
            Op::SetInputs(x) => self.known.tame &= x.abs() <= 1.0,
            Op::SetTime(x) => self.known.me.time = x,
            Op::GetStatus(k) => must(k == 0 || k == 2 || k == 3, "only kinds 0, 2, 3 answer")?,
            Op::ExitInit => {
                must(
                    !self.known.bad && !self.known.structural.1,
                    "fmiExitInitializationMode accepted a NaN parameter or a zero array size",
                )?;
                self.known.state = match self.kind {
                    Fmi2Type::CoSimulation => S::StepComplete,
                    Fmi2Type::ModelExchange => S::Event,
                };
            }
            Op::EnterInit | Op::EnterInitStop(_) | Op::EnterInitTight => {
                self.known.state = S::Init;
                if fmi3 {
                    // fmi3EnterInitializationMode sets the start time (0), the stop time and
                    // the tolerance.
                    self.known.time = 0.0;
                    self.known.me = MeTimes::default();
                    self.known.stop = match op {
                        Op::EnterInitStop(stop) => Some(stop),
                        _ => None,
                    };
                    self.known.tight = op == Op::EnterInitTight;
                }
            }
            Op::EnterConfiguration => self.known.state = S::Configuration,
            Op::ExitConfiguration => self.known.state = S::Instantiated,
            Op::Terminate => self.known.state = S::Terminated,
            Op::Reset => self.known = Known::start(Self::structural_start()),
            Op::SetupExperiment | Op::SetupStop(_) => {
                self.known.time = 0.0;
                self.known.me = MeTimes::default();
                self.known.stop = match op {
                    Op::SetupStop(stop) => Some(stop),
                    _ => None,
                };
            }
            Op::BadParameter => self.known.bad = true,
            Op::SetStructural(n) => self.known.structural = (n, n == 0),
            Op::SetParameter => self.known.bad = false,
            Op::EnterEventMode => {
                self.known.state = S::Event;
                self.known.me.event = Some(self.known.me.time);
            }
            Op::CompletedIntegratorStep => {
                self.known.me.previous_step = self.known.me.last_step;
                self.known.me.last_step = Some(self.known.me.time);
            }
            Op::EnterContinuousTimeMode => self.known.state = S::Continuous,
            Op::SetState(i) => self.known = self.saved[i % self.saved.len()].known,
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

    /// `op` of an FMI 2.0 sequence in this session's standard ([`Op::in_fmi3`]).
    fn in_standard(&self, op: Op) -> Op {
        match self.standard {
            Standard::Fmi2 => op,
            Standard::Fmi3 => op.in_fmi3(),
        }
    }

    /// Whether this standard's table ([`allowed`], [`allowed3`]) allows `op` in the
    /// oracle's state.
    fn table_allows(&self, op: Op) -> bool {
        match self.standard {
            Standard::Fmi2 => allowed(self.kind, self.known.state, op),
            Standard::Fmi3 => allowed3(self.kind, self.known.state, op),
        }
    }

    /// Whether the table allows `op` (of an FMI 2.0 sequence) in the oracle's state, and
    /// unless `any_arguments`, with its arguments and leaving a later
    /// fmiExitInitializationMode possible.
    fn allows(&self, op: Op, any_arguments: bool) -> bool {
        let op = self.in_standard(op);
        self.table_allows(op)
            && (any_arguments
                || !self.refused_by_value(op)
                    && !matches!(op, Op::BadParameter | Op::SetStructural(0)))
    }

    /// Makes the call of `op` (an op of an FMI 2.0 sequence, in the standard's terms) and
    /// checks it, with the retry after a discarded FMI 3.0 step.
    fn make(&mut self, index: usize, op: Op, report: &mut Report) -> Result<(), Violation> {
        let mut op = self.in_standard(op);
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
            if actual != self.known.state {
                return Err(violation(format!(
                    "the instance is in {actual:?}, the table says {:?}",
                    self.known.state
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
