//! One FMU instance: the FMI 2.0 state machines of model exchange and co-simulation, the
//! step bookkeeping, the integrator calls and the get/set dispatch through the model's
//! variable table. Safe Rust: the C side lives in `exports/`.
//!
//! - [`state_machine`]: phases and the calls allowed in each.
//! - [`logging`]: failures, the logger, log categories.
//! - [`clock`]: the communication clock.
//! - [`core_state`]: [`Core`], what an FMU state captures.
//! - `variables`, `co_simulation`, `model_exchange`: the [`Instance`] methods of each area.

pub mod clock;
mod co_simulation;
pub mod core_state;
pub mod logging;
mod model_exchange;
pub mod state_machine;
mod variables;

pub use clock::*;
pub use core_state::*;
pub use logging::*;
pub use state_machine::*;

use crate::model::Model;
use crate::types::{Fmi2Status, Fmi2Type};
use crate::variables::Table;

/// The variable table of a model.
pub fn table<M: Model>() -> Table<M::Settings, M::Outputs> {
    Table(M::variables())
}

/// One instance of the FMU.
pub struct Instance<M: Model> {
    name: String,
    kind: Fmi2Type,
    standard: Standard,
    logger: Box<dyn Logger>,
    categories: u32,
    core: Core<M>,
    model: Option<M>,
    outputs: Option<M::Outputs>,
    /// The derivative at the end of the last fmi2DoStep, reused as the first stage of the next
    /// when time, states and inputs are bit-for-bit those it was evaluated at.
    fsal: Fsal<M::States>,
    /// Table positions by base type and value reference (fmi2Get/Set without a search).
    index: VrIndex,
}

/// Where each variable of a table sits, by base type (Real, Integer, Boolean) and value
/// reference: `slots[base][vr]` is its position in the table.
struct VrIndex {
    slots: [Vec<Option<u16>>; 3],
    /// A reference above [`VrIndex::MAX_VR`] exists: those are searched for.
    sparse: bool,
    /// Value references of the Real inputs in the order the model receives them.
    inputs: Vec<u32>,
    /// Value references of the continuous states, in state order.
    states: Vec<u32>,
}

impl VrIndex {
    fn new<S: Default, O>(t: &Table<S, O>) -> Self {
        let mut slots: [Vec<Option<u16>>; 3] = Default::default();
        let mut sparse = false;
        for (i, v) in t.0.iter().enumerate() {
            let s = &mut slots[Self::slot(v.base_type())];
            let vr = v.vr as usize;
            if vr > Self::MAX_VR || i > usize::from(u16::MAX) {
                sparse = true;
                continue;
            }
            if s.len() <= vr {
                s.resize(vr + 1, None);
            }
            // The first of a duplicated reference wins, as in `Table::find`.
            if s[vr].is_none() {
                s[vr] = u16::try_from(i).ok();
            }
        }
        let inputs = t.inputs().iter().map(|v| v.vr).collect();
        let states = t
            .state_names()
            .iter()
            .filter_map(|n| t.by_name(n).map(|v| v.vr))
            .collect();
        Self {
            slots,
            sparse,
            inputs,
            states,
        }
    }

    /// Position of the Real input `vr` among the inputs.
    fn input_position(&self, vr: u32) -> Option<usize> {
        self.inputs.iter().position(|&v| v == vr)
    }

    /// Position of the continuous state `vr` among the states.
    fn state_position(&self, vr: u32) -> Option<usize> {
        self.states.iter().position(|&v| v == vr)
    }

    /// Largest value reference kept in the dense index.
    const MAX_VR: usize = 1 << 16;

    fn slot(base: crate::variables::BaseType) -> usize {
        use crate::variables::BaseType;
        match base {
            BaseType::Real => 0,
            BaseType::Integer => 1,
            BaseType::Boolean => 2,
        }
    }

    /// The table position of the variable of `base` with reference `vr`, or `None` when
    /// there is none (or the table must be searched, see [`VrIndex::sparse`]).
    fn get(&self, base: crate::variables::BaseType, vr: u32) -> Option<usize> {
        let s = &self.slots[Self::slot(base)];
        usize::try_from(vr)
            .ok()
            .and_then(|vr| s.get(vr).copied().flatten())
            .map(usize::from)
    }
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
        Self::with_standard(name, kind, Standard::Fmi2, logger, logging_on)
    }

    /// A new instance of `kind` for `standard` in state Instantiated. FMI 2.0: with
    /// `logging_on` every category is logged, without it every category but logEvents.
    /// FMI 3.0: without `logging_on` nothing is logged (the standard forbids calling the
    /// logger then, section 2.3.1), with it every category.
    pub fn with_standard(
        name: &str,
        kind: Fmi2Type,
        standard: Standard,
        logger: Box<dyn Logger>,
        logging_on: bool,
    ) -> Self {
        let events = category_bit("logEvents").unwrap_or(0);
        let categories = match (logging_on, standard) {
            (true, _) => ALL_CATEGORIES,
            (false, Standard::Fmi2) => ALL_CATEGORIES & !events,
            (false, Standard::Fmi3) => 0,
        };
        Self {
            name: name.to_owned(),
            kind,
            standard,
            logger,
            categories,
            core: Core::default(),
            model: None,
            outputs: None,
            fsal: Fsal::empty(),
            index: VrIndex::new(&table::<M>()),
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

    /// The standard the instance was created through.
    pub fn standard(&self) -> Standard {
        self.standard
    }

    /// The name of a function of this instance's standard, `fmi2DoStep` or `fmi3DoStep`.
    pub fn api(&self, function: &str) -> String {
        format!("{}{function}", self.standard.prefix())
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

    /// The state after a call returned `status`: fmi2Error moves to Error (FMI 2.0.4
    /// section 2.1.3), fmi3Error to Terminated (FMI 3.0 section 2.3.1), a fatal status to
    /// Fatal; other statuses leave the state as the call set it.
    pub fn after_status(&mut self, status: Fmi2Status) {
        match status {
            Fmi2Status::Fatal => self.core.phase = Phase::Fatal,
            Fmi2Status::Error if self.core.phase != Phase::Fatal => {
                self.core.phase = match self.standard {
                    Standard::Fmi2 => Phase::Error,
                    Standard::Fmi3 => Phase::Terminated,
                };
                self.outputs = None;
            }
            _ => {}
        }
    }

    /// Checks that `call` is allowed for this instance's interface and in the current state.
    /// Inlined (the call is a constant at each export, so the masks fold); the refusals are
    /// built out of line.
    #[inline]
    pub fn check(&self, call: Call) -> CallResult {
        let wrong_interface = matches!(
            (call.interface(), self.kind),
            (Interface::ModelExchange, Fmi2Type::CoSimulation)
                | (Interface::CoSimulation, Fmi2Type::ModelExchange)
        );
        if self.core.phase == Phase::Fatal
            || wrong_interface
            || call == Call::CancelStep
            || call.mask_in(self.standard) & (self.core.phase as u32) == 0
        {
            return Err(self.refusal(call));
        }
        Ok(())
    }

    /// Why [`Instance::check`] refuses `call`.
    #[cold]
    #[inline(never)]
    fn refusal(&self, call: Call) -> Failure {
        if self.core.phase == Phase::Fatal {
            return Failure { status: Fmi2Status::Fatal, message: format!("the instance is in state Fatal after an earlier fatal error; only {} is allowed", self.api("FreeInstance")) };
        }
        match (call.interface(), self.kind) {
            (Interface::ModelExchange, Fmi2Type::CoSimulation) => {
                return Failure::error(format!(
                "a model-exchange function; this instance was instantiated for co-simulation ({})",
                match self.standard {
                    Standard::Fmi2 => "fmi2CoSimulation",
                    Standard::Fmi3 => "fmi3InstantiateCoSimulation; FMI 3.0 sections 2.3 and 3.2: not allowed in Co-Simulation",
                }
            ))
            }
            (Interface::CoSimulation, Fmi2Type::ModelExchange) => {
                return Failure::error(format!(
                "a co-simulation function; this instance was instantiated for model exchange ({})",
                match self.standard {
                    Standard::Fmi2 => "fmi2ModelExchange",
                    Standard::Fmi3 => "fmi3InstantiateModelExchange; FMI 3.0 section 4.2: not allowed in Model Exchange",
                }
            ))
            }
            _ => {}
        }
        if call == Call::CancelStep {
            return Failure::error(
                "no step is ever in progress: fmi2DoStep is synchronous and never returns fmi2Pending",
            );
        }
        let rule = match self.standard {
            Standard::Fmi2 => String::new(),
            Standard::Fmi3 => format!(
                " (FMI 3.0 section {} lists the calls allowed in {})",
                self.core.phase.section3(),
                self.core.phase.name_in(self.standard)
            ),
        };
        Failure::error(format!(
            "not allowed in state {}; allowed in: {}{rule}",
            self.core.phase.name_in(self.standard),
            call.allowed_states_in(self.kind, self.standard)
        ))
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
        self.core.stop_time = stop;
        self.core.last_integrator_step = None;
        self.core.previous_integrator_step = None;
        self.core.last_event = None;
        Ok(())
    }

    /// fmi3EnterConfigurationMode: only structural parameters may be set until
    /// fmi3ExitConfigurationMode.
    pub fn enter_configuration_mode(&mut self) -> CallResult {
        if !self.has_structural_parameters() {
            return Err(Failure::error(
                "this FMU has no structural parameters: there is nothing to configure (FMI 3.0 section 2.3.6)",
            ));
        }
        self.core.phase = Phase::ConfigurationMode;
        self.outputs = None;
        Ok(())
    }

    /// fmi3ExitConfigurationMode: back to Instantiated.
    pub fn exit_configuration_mode(&mut self) -> CallResult {
        self.core.phase = Phase::Instantiated;
        self.outputs = None;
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

    /// fmi2SetFMUstate / fmi2DeSerializeFMUstate then fmi2SetFMUstate: restores a saved core.
    pub fn restore(&mut self, core: &Core<M>) -> CallResult {
        core.validate_content_for(self.standard)
            .map_err(|e| Failure::error(format!("the FMU state is invalid: {e}")))?;
        if !phases_of(self.kind, self.standard).contains(&core.phase) {
            return Err(Failure::error(format!(
                "the FMU state is in state {}, which a {} instance cannot be in",
                core.phase.name_in(self.standard),
                match self.kind {
                    Fmi2Type::CoSimulation => "co-simulation",
                    Fmi2Type::ModelExchange => "model-exchange",
                }
            )));
        }
        // The model of the same parameters, bit for bit, is kept with what it cached (a
        // table built on demand, say): `Model::build` is a function of the settings.
        let kept =
            self.model.is_some() && same_parameters::<M>(&self.core.settings, &core.settings);
        let model = match core.phase {
            Phase::Instantiated | Phase::InitializationMode | Phase::ConfigurationMode => None,
            _ if kept => self.model.take(),
            // A state saved where an error leads may hold settings that never built.
            p if core_state::may_hold_unbuilt_settings(p, self.standard) => {
                M::build(&core.settings).ok()
            }
            _ => Some(M::build(&core.settings).map_err(Failure::error)?),
        };
        self.core = core.clone();
        self.model = model;
        self.fsal.at = None;
        self.outputs = None;
        Ok(())
    }
}

/// Whether `a` and `b` are equal and set every parameter of the variable table to the same
/// value bit for bit (0.0 and -0.0 differ).
fn same_parameters<M: Model>(a: &M::Settings, b: &M::Settings) -> bool {
    use crate::variables::Access;
    a == b
        && M::variables().iter().all(|v| match v.access {
            Access::RealParameter { get, .. } => get(a).to_bits() == get(b).to_bits(),
            Access::IntegerParameter { get, .. } => get(a) == get(b),
            Access::BooleanParameter { get, .. } => get(a) == get(b),
            _ => true,
        })
}
