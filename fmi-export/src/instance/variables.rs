//! Get and set of variables through the model's variable table.

use super::*;
use crate::model::{Model, States};
use crate::variables::{Access, ArrayOutput, BaseType, Variable};

/// A Boolean value as get and set read and write it: a Rust `bool`, FMI 2.0's `fmi2Boolean`
/// (a C `int`) or FMI 3.0's `fmi3Boolean` (a byte), so that the C functions pass the host's
/// array through without a buffer. Zero is false, anything else true.
pub trait BooleanValue: Copy {
    /// The value of `b`.
    fn from_bool(b: bool) -> Self;
    /// Whether the value is true.
    fn to_bool(self) -> bool;
}

impl BooleanValue for bool {
    fn from_bool(b: bool) -> Self {
        b
    }
    fn to_bool(self) -> bool {
        self
    }
}

impl BooleanValue for std::ffi::c_int {
    fn from_bool(b: bool) -> Self {
        Self::from(b)
    }
    fn to_bool(self) -> bool {
        self != 0
    }
}

impl BooleanValue for u8 {
    fn from_bool(b: bool) -> Self {
        Self::from(b)
    }
    fn to_bool(self) -> bool {
        self != 0
    }
}

/// FMI 3.0: the refusal of a get or set whose `nValues` is not what its references hold.
fn value_count(n_values: usize, n_refs: usize, expected: usize) -> CallResult {
    if n_values == expected {
        return Ok(());
    }
    Err(Failure::error(format!(
        "nValues is {n_values}; the {n_refs} value references hold {expected} values"
    )))
}

impl<M: Model> Instance<M> {
    /// FMI 3.0: calculated values do not exist before initialisation (in Instantiated and
    /// Configuration Mode only start values can be read); `what` names the variable.
    fn refuse_calculated_before_init(&self, what: &str) -> CallResult {
        if !matches!(
            self.core.phase,
            Phase::Instantiated | Phase::ConfigurationMode
        ) {
            return Ok(());
        }
        Err(Failure::error(format!(
            "{what} has no value in state {}; outputs are computed from {}",
            self.core.phase.name_in(self.standard),
            self.api("EnterInitializationMode")
        )))
    }

    /// The value reference of the independent variable `time` (FMI 3.0 only).
    fn time_vr(&self) -> Option<u32> {
        (self.standard == Standard::Fmi3).then_some(M::TIME_VR)
    }

    fn lookup(
        &self,
        base: BaseType,
        vr: u32,
    ) -> CallResult<&'static Variable<M::Settings, M::Outputs>> {
        let t = table::<M>();
        if let Some(i) = self.index.get(base, vr) {
            return Ok(&t.0[i]);
        }
        let found = if self.index.sparse {
            t.find(base, vr)
        } else {
            None
        };
        found.ok_or_else(|| {
            let other = [BaseType::Real, BaseType::Integer, BaseType::Boolean]
                .into_iter()
                .filter_map(|b| t.find(b, vr))
                .next()
                .map(|v| {
                    format!(
                        " (it is the {} variable `{}`)",
                        v.base_type().name_in(self.standard),
                        v.name
                    )
                })
                .unwrap_or_default();
            Failure::error(format!(
                "value reference {vr} is not a {} variable{other}; valid references are {}",
                base.name_in(self.standard),
                t.vr_ranges(base)
            ))
        })
    }

    /// The model and the states to evaluate: in initialization mode a model built from the
    /// current settings and the initial states, else the built model and the current states.
    pub(super) fn with_model<T>(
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
        let t = self.time();
        let u = &self.core.inputs;
        let out = self.with_model("outputs", |m, x| m.outputs(t, x, u))?;
        self.outputs = Some(out.clone());
        Ok(out)
    }

    /// fmi2GetReal: all value references are checked before any value is written (no
    /// allocation: the references are looked up twice).
    pub fn get_real(&mut self, vrs: &[u32], values: &mut [f64]) -> CallResult {
        let time_vr = self.time_vr();
        let mut needs_outputs = false;
        for &vr in vrs {
            if Some(vr) == time_vr {
                continue;
            }
            let var = self.lookup(BaseType::Real, vr)?;
            needs_outputs |= matches!(
                var.access,
                Access::RealOutput { .. } | Access::RealDerivative { .. }
            );
        }
        if needs_outputs {
            self.refuse_calculated_before_init("a calculated variable")?;
        }
        let outputs = if needs_outputs {
            Some(self.outputs()?)
        } else {
            None
        };
        for (&vr, out) in vrs.iter().zip(values.iter_mut()) {
            if Some(vr) == time_vr {
                *out = self.time();
                continue;
            }
            let var = self.lookup(BaseType::Real, vr)?;
            *out = match (var.access, &outputs) {
                (Access::RealParameter { get, .. }, _) => get(&self.core.settings),
                (Access::RealInput { .. }, _) => {
                    let i = self
                        .index
                        .input_position(vr)
                        .expect("an input of the table");
                    self.core.inputs[i]
                }
                (Access::RealOutput { get, .. } | Access::RealDerivative { get, .. }, Some(o)) => {
                    get(o)
                }
                _ => unreachable!("lookup returned a Real variable; outputs computed if needed"),
            };
        }
        Ok(())
    }

    /// fmi2GetInteger.
    pub fn get_integer(&mut self, vrs: &[u32], values: &mut [i32]) -> CallResult {
        for &vr in vrs {
            self.lookup(BaseType::Integer, vr)?;
        }
        for (&vr, out) in vrs.iter().zip(values.iter_mut()) {
            let var = self.lookup(BaseType::Integer, vr)?;
            if let Access::IntegerParameter { get, .. } = var.access {
                *out = get(&self.core.settings);
            }
        }
        Ok(())
    }

    /// fmi2GetBoolean and fmi3GetBoolean, into the host's array as it is.
    pub fn get_boolean<B: BooleanValue>(&mut self, vrs: &[u32], values: &mut [B]) -> CallResult {
        for &vr in vrs {
            self.lookup(BaseType::Boolean, vr)?;
        }
        for (&vr, out) in vrs.iter().zip(values.iter_mut()) {
            let var = self.lookup(BaseType::Boolean, vr)?;
            if let Access::BooleanParameter { get, .. } = var.access {
                *out = B::from_bool(get(&self.core.settings));
            }
        }
        Ok(())
    }

    /// fmi2GetString / fmi2SetString: there are no String variables.
    pub fn no_strings(&self, vrs: &[u32]) -> CallResult {
        self.no_variables_of(vrs, "String")
    }

    /// The get and set functions of a type the FMU has no variable of (FMI 3.0: Float32,
    /// the integer types but Int32, String, Binary, Clock): no value reference is valid.
    pub fn no_variables_of(&self, vrs: &[u32], type_name: &str) -> CallResult {
        match vrs.first() {
            None => Ok(()),
            Some(vr) => Err(Failure::error(format!(
                "value reference {vr} is not a {type_name} variable; this FMU has no {type_name} variables"
            ))),
        }
    }

    /// FMI 3.0: the array output with this value reference.
    fn array(&self, vr: u32) -> Option<&'static ArrayOutput> {
        if self.standard != Standard::Fmi3 {
            return None;
        }
        M::arrays().iter().find(|a| a.vr == vr)
    }

    /// FMI 3.0: the current length of an array, the value of its dimension (a structural
    /// parameter of the table).
    fn array_len(&self, a: &ArrayOutput) -> usize {
        match table::<M>().by_name(a.dimension).map(|v| v.access) {
            Some(Access::IntegerParameter { get, .. }) => {
                usize::try_from(get(&self.core.settings)).unwrap_or(0)
            }
            _ => 0,
        }
    }

    /// FMI 3.0: checks that `n_values` is the number of values the references of `base`
    /// hold (one per scalar variable, the current length for an array) before anything is
    /// read or written; refuses the structural parameters through Int32 (they are UInt64).
    pub fn check_value_count(&self, base: BaseType, vrs: &[u32], n_values: usize) -> CallResult {
        let mut expected = 0usize;
        for &vr in vrs {
            if base == BaseType::Real && Some(vr) == self.time_vr() {
                expected += 1;
                continue;
            }
            if let Some(a) = self.array(vr).filter(|_| base == BaseType::Real) {
                expected += self.array_len(a);
                continue;
            }
            let v = self.lookup(base, vr)?;
            if v.structural && self.standard == Standard::Fmi3 {
                return Err(Failure::error(format!(
                    "value reference {vr} is not an Int32 variable (it is the UInt64 structural parameter `{}`)",
                    v.name
                )));
            }
            expected += 1;
        }
        value_count(n_values, vrs.len(), expected)
    }

    /// fmi3GetFloat64: the scalars as fmi2GetReal, each array's current elements in turn
    /// (after [`Instance::check_value_count`]).
    pub fn get_float64(&mut self, vrs: &[u32], values: &mut [f64]) -> CallResult {
        let mut arrays = vrs.iter().filter_map(|&vr| self.array(vr));
        let Some(first) = arrays.next() else {
            return self.get_real(vrs, values);
        };
        let several = arrays.next().is_some();
        // The scalars, and the checks of the arrays, in turn.
        let mut at = 0;
        for &vr in vrs {
            match self.array(vr) {
                None => {
                    self.get_real(&[vr], &mut values[at..at + 1])?;
                    at += 1;
                }
                Some(a) => {
                    self.refuse_calculated_before_init(&format!("the array `{}`", a.name))?;
                    at += self.array_len(a);
                }
            }
        }
        // Then the arrays from one model (in Initialization Mode one built for them all), so
        // that what they share is computed once.
        let (t, u) = (self.time(), &self.core.inputs);
        let what = if several { "arrays" } else { first.name };
        self.with_model(what, |m, x| {
            let mut at = 0;
            for &vr in vrs {
                let Some(a) = self.array(vr) else {
                    at += 1;
                    continue;
                };
                let n = self.array_len(a);
                m.array_output(t, x, u, a.index, &mut values[at..at + n])
                    .map_err(|e| {
                        if several {
                            format!("`{}`: {e}", a.name)
                        } else {
                            e
                        }
                    })?;
                at += n;
            }
            Ok(())
        })
    }

    /// fmi3SetFloat64: arrays are outputs and cannot be set.
    pub fn refuse_arrays(&self, vrs: &[u32]) -> CallResult {
        match vrs.iter().find_map(|&vr| self.array(vr)) {
            Some(a) => Err(Failure::error(format!(
                "`{}` (value reference {}) is an output; only inputs and parameters can be set",
                a.name, a.vr
            ))),
            None => Ok(()),
        }
    }

    /// The structural parameter with this value reference (FMI 3.0's UInt64 variables).
    fn structural(&self, vr: u32) -> CallResult<&'static Variable<M::Settings, M::Outputs>> {
        let t = table::<M>();
        t.0.iter()
            .find(|v| v.vr == vr && v.structural)
            .ok_or_else(|| {
                let all: Vec<String> =
                    t.0.iter()
                        .filter(|v| v.structural)
                        .map(|v| format!("{} ({})", v.name, v.vr))
                        .collect();
                Failure::error(if all.is_empty() {
                    format!("value reference {vr} is not a UInt64 variable; this FMU has no UInt64 variables")
                } else {
                    format!(
                        "value reference {vr} is not a UInt64 variable; the UInt64 variables are the structural parameters {}",
                        all.join(", ")
                    )
                })
            })
    }

    /// fmi3GetUInt64: the structural parameters.
    pub fn get_uint64(&self, vrs: &[u32], values: &mut [u64]) -> CallResult {
        for &vr in vrs {
            self.structural(vr)?;
        }
        value_count(values.len(), vrs.len(), vrs.len())?;
        for (&vr, out) in vrs.iter().zip(values.iter_mut()) {
            if let Access::IntegerParameter { get, .. } = self.structural(vr)?.access {
                *out = u64::try_from(get(&self.core.settings)).unwrap_or(0);
            }
        }
        Ok(())
    }

    /// fmi3SetUInt64: a structural parameter, in Configuration Mode only (FMI 3.0 section
    /// 2.3.6); its range is checked with the other parameters at fmi3ExitInitializationMode.
    pub fn set_uint64(&mut self, vrs: &[u32], values: &[u64]) -> CallResult {
        value_count(values.len(), vrs.len(), vrs.len())?;
        let one = vrs.len() == 1;
        let mut next = (!one).then(|| self.core.settings.clone());
        for (&vr, &x) in vrs.iter().zip(values) {
            let v = self.structural(vr)?;
            if self.core.phase != Phase::ConfigurationMode {
                return Err(Failure::error(format!(
                    "structural parameter `{}` (value reference {vr}) can be set in state ConfigurationMode only (fmi3EnterConfigurationMode from Instantiated), not in {}",
                    v.name,
                    self.core.phase.name_in(self.standard)
                )));
            }
            let x = i32::try_from(x).map_err(|_| {
                Failure::error(format!(
                    "structural parameter `{}` must be at most {}, got {x}",
                    v.name,
                    i32::MAX
                ))
            })?;
            if let Access::IntegerParameter { set, .. } = v.access {
                // One value in place (a setter that fails leaves the settings unchanged).
                set(next.as_mut().unwrap_or(&mut self.core.settings), x).map_err(Failure::error)?;
            }
        }
        if let Some(next) = next {
            self.core.settings = next;
        }
        self.outputs = None;
        Ok(())
    }

    /// Whether the table has a structural parameter (fmi3EnterConfigurationMode is for
    /// those only).
    pub fn has_structural_parameters(&self) -> bool {
        M::variables().iter().any(|v| v.structural)
    }

    /// The position of `var` among the continuous states if the set function may set it
    /// now (as the element of fmiSetContinuousStates). FMI 3.0: in Event Mode and
    /// Continuous-Time Mode of model exchange (sections 2.3.5, "continuous-time states with
    /// reinit = false", which these are, and 3.2.1, "and continuous-time states"); elsewhere
    /// a state is a calculated output (initial = calculated: neither Instantiated, 2.3.2, nor
    /// Initialization Mode, 2.3.3, sets it; Step Mode, 4.2.1, sets inputs and tunable
    /// parameters only). FMI 2.0.4: in Continuous-Time Mode (section 3.2.3, condition 5 of
    /// the table, "and for a continuous-time state variable"); Event Mode's condition 4 is
    /// inputs and tunable parameters only.
    fn settable_state(&self, var: &Variable<M::Settings, M::Outputs>) -> Option<usize> {
        let now = match self.standard {
            Standard::Fmi2 => matches!(self.core.phase, Phase::ContinuousTimeMode),
            Standard::Fmi3 => matches!(
                self.core.phase,
                Phase::EventMode | Phase::ContinuousTimeMode
            ),
        };
        if !now || self.kind != crate::types::Fmi2Type::ModelExchange {
            return None;
        }
        self.index.state_position(var.vr)
    }

    fn check_settable(&self, var: &Variable<M::Settings, M::Outputs>) -> CallResult {
        match var.access {
            Access::RealOutput { .. } if self.settable_state(var).is_some() => Ok(()),
            Access::RealOutput { .. } if self.index.state_position(var.vr).is_some() => {
                Err(Failure::error(format!(
                    "`{}` (value reference {}) is a continuous-time state (initial = calculated); {}, not in state {} of {}",
                    var.name,
                    var.vr,
                    match self.standard {
                        Standard::Fmi2 => "fmi2SetReal sets it in ContinuousTimeMode of model exchange only (FMI 2.0.4 section 3.2.3, condition 5 of the table)",
                        Standard::Fmi3 => "fmi3SetFloat64 sets it in EventMode and ContinuousTimeMode of model exchange only (FMI 3.0 sections 2.3.5 and 3.2.1)",
                    },
                    self.core.phase.name_in(self.standard),
                    match self.kind {
                        crate::types::Fmi2Type::CoSimulation => "co-simulation",
                        crate::types::Fmi2Type::ModelExchange => "model exchange",
                    }
                )))
            }
            Access::RealOutput { .. } | Access::RealDerivative { .. } => Err(Failure::error(format!(
                "`{}` (value reference {}) is {}; only inputs and parameters can be set",
                var.name, var.vr,
                if matches!(var.access, Access::RealOutput { .. }) { "an output" } else { "a calculated local" }
            ))),
            _ if self.core.phase == Phase::ConfigurationMode => Err(Failure::error(format!(
                "`{}` (value reference {}) is not a structural parameter; in state ConfigurationMode only structural parameters can be set",
                var.name, var.vr
            ))),
            Access::RealInput { .. } => Ok(()),
            _ if matches!(self.core.phase, Phase::Instantiated | Phase::InitializationMode) => Ok(()),
            _ => Err(Failure::error(format!(
                "parameter `{}` has variability fixed and cannot be set in state {}; set it before {}",
                var.name,
                self.core.phase.name_in(self.standard),
                self.api("ExitInitializationMode")
            ))),
        }
    }

    /// fmi2SetReal: all value references are checked before any value is set (no
    /// allocation: the references are looked up twice).
    pub fn set_real(&mut self, vrs: &[u32], values: &[f64]) -> CallResult {
        for (&vr, &x) in vrs.iter().zip(values) {
            if Some(vr) == self.time_vr() {
                return Err(Failure::error(format!(
                    "`time` (value reference {vr}) is the independent variable; it cannot be set"
                )));
            }
            let var = self.lookup(BaseType::Real, vr)?;
            self.check_settable(var)?;
            if matches!(var.access, Access::RealInput { .. }) && !x.is_finite() {
                return Err(Failure::error(format!(
                    "input `{}` must be finite, got {x}",
                    var.name
                )));
            }
            if let Some(i) = self.settable_state(var).filter(|_| !x.is_finite()) {
                // As fmi3SetContinuousStates refuses it.
                return Err(Failure::error(format!(
                    "state {i} (`{}`) must be finite, got {x}",
                    var.name
                )));
            }
        }
        for (&vr, &x) in vrs.iter().zip(values) {
            let var = self.lookup(BaseType::Real, vr)?;
            match var.access {
                Access::RealParameter { set, .. } => set(&mut self.core.settings, x),
                Access::RealInput { .. } => {
                    let i = self
                        .index
                        .input_position(vr)
                        .expect("an input of the table");
                    self.core.inputs[i] = x;
                }
                // A continuous-time state: the element of fmi3SetContinuousStates.
                Access::RealOutput { .. } => {
                    let i = self.settable_state(var).expect("checked settable");
                    self.core.x.as_mut_slice()[i] = x;
                }
                _ => unreachable!("checked settable"),
            }
        }
        self.outputs = None;
        Ok(())
    }

    /// Sets parameters all or nothing: for each value in turn, `var` looks its variable up
    /// and checks it may be set now, `apply` sets it in the settings. One value changes the
    /// settings in place (a setter that fails leaves them as they were: no copy, no
    /// allocation); several change a copy that replaces the settings when all succeeded.
    fn set_parameters(
        &mut self,
        base: BaseType,
        vrs: &[u32],
        apply: impl Fn(&Variable<M::Settings, M::Outputs>, &mut M::Settings, usize) -> CallResult,
    ) -> CallResult {
        let var = |inst: &Self, k: usize| {
            let v = inst.lookup(base, vrs[k])?;
            inst.check_settable(v)?;
            Ok::<_, Failure>(v)
        };
        match vrs {
            [] => {}
            [_] => {
                let v = var(self, 0)?;
                apply(v, &mut self.core.settings, 0)?;
            }
            _ => {
                let mut next = self.core.settings.clone();
                for k in 0..vrs.len() {
                    apply(var(self, k)?, &mut next, k)?;
                }
                self.core.settings = next;
            }
        }
        self.outputs = None;
        Ok(())
    }

    /// fmi2SetInteger and fmi3SetInt32.
    pub fn set_integer(&mut self, vrs: &[u32], values: &[i32]) -> CallResult {
        let vrs = &vrs[..vrs.len().min(values.len())];
        self.set_parameters(BaseType::Integer, vrs, |var, next, k| match var.access {
            Access::IntegerParameter { set, .. } => set(next, values[k]).map_err(Failure::error),
            _ => Ok(()),
        })
    }

    /// fmi2SetBoolean and fmi3SetBoolean, from the host's array as it is.
    pub fn set_boolean<B: BooleanValue>(&mut self, vrs: &[u32], values: &[B]) -> CallResult {
        let vrs = &vrs[..vrs.len().min(values.len())];
        self.set_parameters(BaseType::Boolean, vrs, |var, next, k| {
            if let Access::BooleanParameter { set, .. } = var.access {
                set(next, values[k].to_bool());
            }
            Ok(())
        })
    }
}
