//! What a model provides to the FMI layer: the [`Model`] trait (hooks only, no FMI) and the
//! [`States`] vector of its continuous states.

use crate::variables::{ArrayOutput, Bounds, Table, Unit, Variable};
use ode_solver::{Options, SolverError};

/// The continuous-state vector of a model: `[f64; N]`.
pub trait States: Copy + PartialEq + std::fmt::Debug + Send + 'static {
    /// The number of continuous states.
    const LEN: usize;
    /// All zeros.
    fn zeros() -> Self;
    /// The components.
    fn as_slice(&self) -> &[f64];
    /// The components, writable.
    fn as_mut_slice(&mut self) -> &mut [f64];
    /// Integrates dx/dt = f(t, x) from (t0, x0) to t_end with the adaptive Dormand-Prince
    /// integrator of [`ode_solver`]; returns the state at `t_end` and the proposed next step.
    fn integrate<E: std::fmt::Display>(
        f: impl FnMut(f64, &Self) -> Result<Self, E>,
        t0: f64,
        x0: Self,
        t_end: f64,
        h_start: f64,
        opts: &Options,
    ) -> Result<(Self, f64), SolverError>;
    /// [`States::integrate`] with the first stage f(t0, x0) given if known; returns also
    /// f(t_end, x) (`None` if nothing was integrated), see [`ode_solver::integrate_from`].
    fn integrate_from<E: std::fmt::Display>(
        f: impl FnMut(f64, &Self) -> Result<Self, E>,
        t0: f64,
        x0: Self,
        f0: Option<Self>,
        t_end: f64,
        h_start: f64,
        opts: &Options,
    ) -> Result<(Self, f64, Option<Self>), SolverError>;
}

impl<const N: usize> States for [f64; N] {
    const LEN: usize = N;

    fn zeros() -> Self {
        [0.0; N]
    }

    fn as_slice(&self) -> &[f64] {
        self
    }

    fn as_mut_slice(&mut self) -> &mut [f64] {
        self
    }

    fn integrate<E: std::fmt::Display>(
        f: impl FnMut(f64, &Self) -> Result<Self, E>,
        t0: f64,
        x0: Self,
        t_end: f64,
        h_start: f64,
        opts: &Options,
    ) -> Result<(Self, f64), SolverError> {
        ode_solver::integrate(f, t0, x0, t_end, h_start, opts).map(|o| (o.y, o.h_next))
    }

    fn integrate_from<E: std::fmt::Display>(
        f: impl FnMut(f64, &Self) -> Result<Self, E>,
        t0: f64,
        x0: Self,
        f0: Option<Self>,
        t_end: f64,
        h_start: f64,
        opts: &Options,
    ) -> Result<(Self, f64, Option<Self>), SolverError> {
        ode_solver::integrate_from(f, t0, x0, f0, t_end, h_start, opts)
            .map(|o| (o.y, o.h_next, o.f_end))
    }
}

/// A model the FMI layer can export. The model only fills in hooks: its settings, its
/// variable table, its continuous states, their derivatives and its outputs, as pure
/// functions of (time, states, inputs). The FMI layer owns the state machine, the clock, the
/// integrator (co-simulation) and everything C.
///
/// The continuous states are the `state` variables of the table's
/// [`Access::RealDerivative`](crate::variables::Access::RealDerivative) entries, in table order.
pub trait Model: Sized + 'static {
    /// Everything a host sets before fmi2ExitInitializationMode (the parameters).
    type Settings: Clone + PartialEq + std::fmt::Debug + Default + Send + 'static;
    /// The continuous states.
    type States: States;
    /// Everything the outputs are read from (by the table's getters).
    type Outputs: Clone;

    /// The model identifier: the name of the shared library and of the .fmu.
    const MODEL_IDENTIFIER: &'static str;
    /// One-line description for modelDescription.xml.
    const DESCRIPTION: &'static str;
    /// Version of the model (modelDescription.xml `version`).
    const VERSION: &'static str;
    /// `generationTool` of modelDescription.xml.
    const GENERATION_TOOL: &'static str;
    /// License (modelDescription.xml `license`).
    const LICENSE: &'static str = "MIT OR Apache-2.0";
    /// The default experiment: start, stop and step size [s].
    const DEFAULT_EXPERIMENT: (f64, f64, f64);
    /// The value reference of FMI 3.0's independent variable `time` [s] (FMI 3.0 requires
    /// one; FMI 2.0 declares none). It must not be a reference of the table.
    const TIME_VR: u32 = 1000;

    /// THE variable table.
    fn variables() -> &'static [Variable<Self::Settings, Self::Outputs>];

    /// The units the table uses.
    fn units() -> &'static [Unit];

    /// The published range of a variable (modelDescription.xml `min` and `max`, both
    /// standards): the smallest and largest value [`Model::build`] accepts, taken from the
    /// validators' own range table so that the description and the refusal cannot disagree.
    /// None by default.
    fn bounds(_v: &Variable<Self::Settings, Self::Outputs>) -> Bounds {
        Bounds::NONE
    }

    /// The text hashed into the GUID: by default the model identifier and the canonical text
    /// of the table.
    fn guid_text() -> String {
        Table(Self::variables()).canonical_text(&format!("{} FMI 2.0", Self::MODEL_IDENTIFIER))
    }

    /// The FMI 3.0 array outputs (none by default).
    fn arrays() -> &'static [ArrayOutput] {
        &[]
    }

    /// Fills array `index` of [`Model::arrays`] at time `t`, states `x` and inputs `u`;
    /// `out` has the array's current length.
    fn array_output(
        &self,
        _t: f64,
        _x: &Self::States,
        _u: &[f64],
        index: usize,
        _out: &mut [f64],
    ) -> Result<(), String> {
        Err(format!("the model has no array {index}"))
    }

    /// The text hashed into the FMI 3.0 instantiation token: by default the model identifier,
    /// the canonical text of the table under an FMI 3.0 header, its structural parameters
    /// and its arrays.
    fn token_text() -> String {
        let mut t =
            Table(Self::variables()).canonical_text(&format!("{} FMI 3.0", Self::MODEL_IDENTIFIER));
        for v in Self::variables().iter().filter(|v| v.structural) {
            t.push_str(&format!("structural|{}\n", v.name));
        }
        for a in Self::arrays() {
            t.push_str(&format!(
                "array|{}|{}|{}|{}|{}\n",
                a.vr,
                a.name,
                a.unit.unwrap_or("-"),
                a.dimension,
                a.depends.join(",")
            ));
        }
        t
    }

    /// Validates the settings and builds the model (at fmi2ExitInitializationMode, and to
    /// compute outputs in initialization mode). The error is logged as is. fmi2SetFMUstate
    /// keeps the instance's model where the state's parameters are its own bit for bit, so
    /// what a model caches (in interior mutability) must never change its results.
    fn build(settings: &Self::Settings) -> Result<Self, String>;

    /// The continuous states at the start time, from the settings.
    fn initial_states(settings: &Self::Settings) -> Self::States;

    /// Nominal values of the continuous states (fmi2GetNominalsOfContinuousStates).
    fn nominals(_settings: &Self::Settings) -> Self::States {
        let mut x = Self::States::zeros();
        x.as_mut_slice().iter_mut().for_each(|v| *v = 1.0);
        x
    }

    /// dx/dt at time `t` [s], states `x` and inputs `u` (in table order).
    fn derivatives(&self, t: f64, x: &Self::States, u: &[f64]) -> Result<Self::States, String>;

    /// Every output (and derivative variable) at time `t`, states `x` and inputs `u`.
    fn outputs(&self, t: f64, x: &Self::States, u: &[f64]) -> Result<Self::Outputs, String>;

    /// Most right-hand-side evaluations ([`Model::derivatives`]) one fmi2DoStep may make: the
    /// work budget that keeps every call bounded in time whatever the step size, inputs or
    /// stiffness. Deterministic (a count, not a clock); size it from the worst-case cost of
    /// one evaluation so that a call stays well under a second. A step that would need more
    /// returns fmi2Discard at the last accepted internal step.
    fn rhs_budget(&self) -> u64 {
        DEFAULT_RHS_BUDGET
    }

    /// The co-simulation step of a model that integrates itself (for example holding a
    /// discrete state within each step and locating its switches): from (t, x) to `t_end`
    /// with the inputs `u` held, `f0` = f(t, x) if the layer knows it, `h_start` the
    /// proposed first step, the tolerances and step limit of `opts` and at most `budget`
    /// evaluations. Returns the state at `t_end`, the proposed next step and
    /// f(t_end, x_end) if known, which must be what [`Model::derivatives`] gives there bit
    /// for bit (the next step starts from it). `None` (the default): the layer integrates
    /// [`Model::derivatives`] with [`ode_solver::integrate_from`]. Inputs with derivatives
    /// set by fmi2SetRealInputDerivatives always take the layer's integrator.
    #[allow(clippy::too_many_arguments)] // the arguments of `ode_solver::integrate_from` and a budget
    fn step(
        &self,
        _t: f64,
        _x: &Self::States,
        _f0: Option<Self::States>,
        _t_end: f64,
        _u: &[f64],
        _h_start: f64,
        _opts: &ode_solver::Options,
        _budget: u64,
    ) -> Option<Result<StepResult<Self::States>, ode_solver::SolverError>> {
        None
    }

    /// A short description of the initial state for the log at fmi2ExitInitializationMode.
    fn describe(&self, x: &Self::States) -> String {
        format!("states {:?}", x.as_slice())
    }
}

/// What a [`Model::step`] returns: the state at the end, the proposed next step size [s] and
/// f(t_end, x_end) if known.
pub type StepResult<S> = (S, f64, Option<S>);

/// The default of [`Model::rhs_budget`]: 600 000 evaluations (100 000 Dormand-Prince steps).
pub const DEFAULT_RHS_BUDGET: u64 = 600_000;

/// The GUID of a model, `{xxxxxxxx-xxxx-xxxx-xxxx-xxxxxxxxxxxx}`.
pub fn guid<M: Model>() -> String {
    crate::variables::guid_of(&M::guid_text())
}

/// The FMI 3.0 instantiation token of a model, in the same form as the GUID.
pub fn token<M: Model>() -> String {
    crate::variables::guid_of(&M::token_text())
}
