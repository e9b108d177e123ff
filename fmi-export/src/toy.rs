//! The toy model of the crate's front page and of the layer's own tests (here and in
//! `fmi-check`): x' = -k x + u, y = x, a Real, an Integer and a Boolean parameter, one input.

use crate::model::Model;
use crate::real_param;
use crate::units::PER_S;
use crate::variables::{InitialDeps, Unit};

/// The parameters.
#[derive(Debug, Clone, PartialEq)]
pub struct DecaySettings {
    /// The rate k [1/s].
    pub k: f64,
    /// The start value of x.
    pub x0: f64,
    /// An Integer parameter (unused by the equations).
    pub n: i32,
    /// A Boolean parameter (unused by the equations).
    pub on: bool,
}

impl Default for DecaySettings {
    fn default() -> Self {
        Self {
            k: 2.0,
            x0: 1.0,
            n: 3,
            on: false,
        }
    }
}

/// The outputs: the state and its derivative.
#[derive(Debug, Clone, Copy)]
pub struct DecayOutputs {
    /// x.
    pub x: f64,
    /// x'.
    pub dx: f64,
}

/// The model built from [`DecaySettings`].
pub struct Decay {
    k: f64,
}

type Variable = crate::variables::Variable<DecaySettings, DecayOutputs>;

#[rustfmt::skip]
static VARIABLES: &[Variable] = &[
    real_param!(0, "k", k).unit(&PER_S).doc("rate"),
    real_param!(1, "x0", x0).doc("start"),
    Variable::integer_parameter(2, "n", |s| s.n, |s, v| { s.n = v; Ok(()) }).field("n").doc("an integer"),
    Variable::boolean_parameter(3, "on", |s| s.on, |s, v| s.on = v).field("on").doc("a boolean"),
    Variable::input(10, "u", || 0.5).doc("input"),
    Variable::output(20, "x", |o| o.x).depends(&["x"]).initial_deps(InitialDeps::Only(&["x0"])).doc("state"),
    Variable::derivative(21, "der(x)", "x", |o| o.dx).depends(&["x", "u"]).doc("derivative"),
];

static UNITS: &[Unit] = &[PER_S];

impl Model for Decay {
    type Settings = DecaySettings;
    type States = [f64; 1];
    type Outputs = DecayOutputs;
    const MODEL_IDENTIFIER: &'static str = "Decay";
    const DESCRIPTION: &'static str = "x' = -k x + u";
    const VERSION: &'static str = "0";
    const GENERATION_TOOL: &'static str = "fmi-export tests";
    const DEFAULT_EXPERIMENT: (f64, f64, f64) = (0.0, 1.0, 0.1);

    fn variables() -> &'static [Variable] {
        VARIABLES
    }
    fn units() -> &'static [Unit] {
        UNITS
    }
    fn build(s: &DecaySettings) -> Result<Self, String> {
        if s.k.is_finite() {
            Ok(Decay { k: s.k })
        } else {
            Err(format!("k must be finite, got {}", s.k))
        }
    }
    fn initial_states(s: &DecaySettings) -> [f64; 1] {
        [s.x0]
    }
    fn derivatives(&self, _t: f64, x: &[f64; 1], u: &[f64]) -> Result<[f64; 1], String> {
        Ok([-self.k * x[0] + u[0]])
    }
    fn outputs(&self, t: f64, x: &[f64; 1], u: &[f64]) -> Result<DecayOutputs, String> {
        let [dx] = self.derivatives(t, x, u)?;
        Ok(DecayOutputs { x: x[0], dx })
    }
}
