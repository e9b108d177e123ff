//! The calls of an FMI 3.0 session: each op through the exported FMI 3.0 functions, its
//! status returned as the FMI 2.0 status of the same value (the oracle follows both).

use std::ptr::{null, null_mut};

use super::{Saved, Session};
use crate::exports3::*;
use crate::hostile::{Op, RETRY_STEP};
use crate::instance::table;
use crate::model::{Model, States};
use crate::types::Fmi2Status;
use crate::types3::*;
use crate::variables::BaseType;

fn two(s: Fmi3Status) -> Fmi2Status {
    match s {
        Fmi3Status::Ok => Fmi2Status::Ok,
        Fmi3Status::Warning => Fmi2Status::Warning,
        Fmi3Status::Discard => Fmi2Status::Discard,
        Fmi3Status::Error => Fmi2Status::Error,
        Fmi3Status::Fatal => Fmi2Status::Fatal,
    }
}

impl<M: Model> Session<M> {
    /// Makes one call of an FMI 3.0 session.
    pub(super) fn call3(&mut self, op: Op) -> Result<Fmi2Status, String> {
        let c = self.c;
        let nx = M::States::LEN;
        let t = table::<M>();
        let inputs: Vec<u32> = t.inputs().iter().map(|v| v.vr).collect();
        let of = |base: BaseType| -> Vec<u32> {
            t.0.iter()
                .filter(|v| v.base_type() == base)
                .map(|v| v.vr)
                .collect()
        };
        let n_saved = self.saved.len();
        // SAFETY: `c` is live; every array passed has the length passed; saved states are
        // live (freed ones are removed from `saved`).
        let status = unsafe {
            match op {
                Op::EnterInit => fmi3EnterInitializationMode::<M>(c, 0, 0.0, 0.0, 0, 0.0),
                Op::EnterInitStop(stop) => {
                    fmi3EnterInitializationMode::<M>(c, 0, 0.0, 0.0, FMI3_TRUE, stop)
                }
                Op::EnterInitTight => {
                    fmi3EnterInitializationMode::<M>(c, FMI3_TRUE, 1e-17, 0.0, 0, 0.0)
                }
                Op::ExitInit => fmi3ExitInitializationMode::<M>(c),
                Op::EnterConfiguration => fmi3EnterConfigurationMode::<M>(c),
                Op::ExitConfiguration => fmi3ExitConfigurationMode::<M>(c),
                Op::DoStep(h) => {
                    let (mut a, mut b, mut e, mut last) = (0, 0, 0, 0.0);
                    fmi3DoStep::<M>(
                        c, self.time, h, FMI3_TRUE, &mut a, &mut b, &mut e, &mut last,
                    )
                }
                Op::Retry => {
                    let (mut a, mut b, mut e, mut last) = (0, 0, 0, 0.0);
                    fmi3DoStep::<M>(
                        c, self.time, RETRY_STEP, FMI3_TRUE, &mut a, &mut b, &mut e, &mut last,
                    )
                }
                Op::SetStates(x) => {
                    let vrs = Self::state_vrs();
                    let v = vec![x; vrs.len()];
                    fmi3SetFloat64::<M>(c, vrs.as_ptr(), vrs.len(), v.as_ptr(), v.len())
                }
                Op::GetNumberOf => {
                    let (mut n, mut m) = (usize::MAX, usize::MAX);
                    let s = fmi3GetNumberOfContinuousStates::<M>(c, &mut n);
                    if s != Fmi3Status::Ok {
                        s
                    } else if n != nx {
                        return Err(format!("{n} continuous states; the FMU has {nx}"));
                    } else {
                        let s = fmi3GetNumberOfEventIndicators::<M>(c, &mut m);
                        if s == Fmi3Status::Ok && m != 0 {
                            return Err(format!("{m} event indicators; the FMU has none"));
                        }
                        s
                    }
                }
                Op::Terminate => fmi3Terminate::<M>(c),
                Op::Reset => fmi3Reset::<M>(c),
                Op::GetReals => {
                    let vrs = of(BaseType::Real);
                    let mut v = vec![0.0; vrs.len()];
                    fmi3GetFloat64::<M>(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), v.len())
                }
                Op::GetOthers => {
                    // Int32, UInt64 (the structural parameters) and Boolean.
                    let structural: Vec<u32> =
                        t.0.iter().filter(|v| v.structural).map(|v| v.vr).collect();
                    let ints: Vec<u32> = of(BaseType::Integer)
                        .into_iter()
                        .filter(|vr| !structural.contains(vr))
                        .collect();
                    let bools = of(BaseType::Boolean);
                    let mut i = vec![0; ints.len()];
                    let mut n = vec![0u64; structural.len()];
                    let mut b = vec![0u8; bools.len()];
                    let s1 =
                        fmi3GetInt32::<M>(c, ints.as_ptr(), ints.len(), i.as_mut_ptr(), i.len());
                    let s2 = fmi3GetUInt64::<M>(
                        c,
                        structural.as_ptr(),
                        structural.len(),
                        n.as_mut_ptr(),
                        n.len(),
                    );
                    if s1 != Fmi3Status::Ok {
                        s1
                    } else if s2 != Fmi3Status::Ok {
                        s2
                    } else {
                        fmi3GetBoolean::<M>(c, bools.as_ptr(), bools.len(), b.as_mut_ptr(), b.len())
                    }
                }
                Op::SetInputs(x) => {
                    let v = vec![x; inputs.len()];
                    fmi3SetFloat64::<M>(c, inputs.as_ptr(), inputs.len(), v.as_ptr(), v.len())
                }
                Op::SetParameter | Op::BadParameter => match Self::first_real_parameter() {
                    Some((vr, start)) => {
                        let x = if op == Op::BadParameter {
                            f64::NAN
                        } else {
                            start
                        };
                        fmi3SetFloat64::<M>(c, &vr, 1, &x, 1)
                    }
                    None => return Ok(Fmi2Status::Ok),
                },
                Op::NullArgument => {
                    let vrs = of(BaseType::Real);
                    fmi3GetFloat64::<M>(c, vrs.as_ptr(), 1, null_mut(), 1)
                }
                Op::UnknownReference => {
                    let mut v = 0.0;
                    fmi3GetFloat64::<M>(c, &u32::MAX, 1, &mut v, 1)
                }
                Op::WrongValueCount => {
                    let vrs = of(BaseType::Real);
                    let mut v = [0.0; 2];
                    fmi3GetFloat64::<M>(c, vrs.as_ptr(), 1, v.as_mut_ptr(), 2)
                }
                Op::GetState => {
                    let mut p: Fmi3FmuState = null_mut();
                    let s = fmi3GetFMUState::<M>(c, &mut p);
                    if s == Fmi3Status::Ok {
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
                    match op {
                        Op::SetState(_) => fmi3SetFMUState::<M>(c, null_mut()),
                        Op::FreeState(_) => fmi3FreeFMUState::<M>(c, null_mut()),
                        _ => fmi3DeserializeFMUState::<M>(c, null(), 0, null_mut()),
                    }
                }
                Op::SetState(i) => fmi3SetFMUState::<M>(c, self.saved[i % n_saved].ptr),
                Op::FreeState(i) => {
                    let mut p = self.saved[i % n_saved].ptr;
                    let s = fmi3FreeFMUState::<M>(c, &mut p);
                    if s == Fmi3Status::Ok {
                        self.saved.remove(i % n_saved);
                    }
                    s
                }
                Op::SerializeRoundTrip(i) | Op::DamagedBlob(i) => {
                    let from = self.saved[i % n_saved];
                    let ptr = from.ptr;
                    let mut size = 0usize;
                    let s = fmi3SerializedFMUStateSize::<M>(c, ptr, &mut size);
                    if s != Fmi3Status::Ok {
                        return Ok(two(s));
                    }
                    let mut bytes = vec![0u8; size];
                    let s = fmi3SerializeFMUState::<M>(c, ptr, bytes.as_mut_ptr(), size);
                    if s != Fmi3Status::Ok {
                        return Ok(two(s));
                    }
                    if op == Op::DamagedBlob(i) {
                        let k = i % size.max(1);
                        bytes[k] = bytes[k].wrapping_add(1);
                    }
                    let mut p: Fmi3FmuState = null_mut();
                    let s = fmi3DeserializeFMUState::<M>(c, bytes.as_ptr(), size, &mut p);
                    if s == Fmi3Status::Ok {
                        self.saved.push(Saved { ptr: p, ..from });
                    }
                    s
                }
                Op::SetDebugLogging => fmi3SetDebugLogging::<M>(c, FMI3_TRUE, 0, null()),
                Op::EnterEventMode => fmi3EnterEventMode::<M>(c),
                Op::NewDiscreteStates => {
                    let (mut a, mut b, mut d, mut e, mut f, mut g) = (0, 0, 0, 0, 0, 0.0);
                    fmi3UpdateDiscreteStates::<M>(c, &mut a, &mut b, &mut d, &mut e, &mut f, &mut g)
                }
                Op::EnterContinuousTimeMode => fmi3EnterContinuousTimeMode::<M>(c),
                Op::CompletedIntegratorStep => {
                    let (mut a, mut b) = (0, 0);
                    fmi3CompletedIntegratorStep::<M>(c, FMI3_TRUE, &mut a, &mut b)
                }
                Op::SetTime(t) => fmi3SetTime::<M>(c, t),
                Op::MoveStates(dx) => {
                    let mut x = vec![0.0; nx];
                    let s = fmi3GetContinuousStates::<M>(c, x.as_mut_ptr(), nx);
                    if s != Fmi3Status::Ok {
                        s
                    } else {
                        x.iter_mut().for_each(|v| *v += dx);
                        fmi3SetContinuousStates::<M>(c, x.as_ptr(), nx)
                    }
                }
                Op::GetDerivatives => {
                    let mut dx = vec![0.0; nx];
                    let s = fmi3GetContinuousStateDerivatives::<M>(c, dx.as_mut_ptr(), nx);
                    if s != Fmi3Status::Ok {
                        s
                    } else {
                        let s = fmi3GetEventIndicators::<M>(c, null_mut(), 0);
                        if s != Fmi3Status::Ok {
                            s
                        } else {
                            fmi3GetNominalsOfContinuousStates::<M>(c, dx.as_mut_ptr(), nx)
                        }
                    }
                }
                Op::SetStructural(n) => {
                    let vrs: Vec<u32> = t.0.iter().filter(|v| v.structural).map(|v| v.vr).collect();
                    let values = vec![n; vrs.len()];
                    if vrs.is_empty() {
                        // No structural parameter: a UInt64 reference that is none.
                        fmi3SetUInt64::<M>(c, &u32::MAX, 1, &n, 1)
                    } else {
                        fmi3SetUInt64::<M>(
                            c,
                            vrs.as_ptr(),
                            vrs.len(),
                            values.as_ptr(),
                            values.len(),
                        )
                    }
                }
                Op::GetArrays => {
                    let vrs: Vec<u32> = M::arrays().iter().map(|a| a.vr).collect();
                    let n = usize::try_from(self.structural.0).unwrap_or(0) * vrs.len();
                    let mut v = vec![0.0; n];
                    fmi3GetFloat64::<M>(c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr(), n)
                }
                Op::SetupExperiment | Op::SetupStop(_) | Op::GetStatus(_) | Op::CancelStep => {
                    return Err(format!("{op:?} is an FMI 2.0 op"))
                }
            }
        };
        Ok(two(status))
    }
}
