//! A toy model for the layer's own tests: x' = -k x + u, y = x, one parameter, one input.

use crate::model::Model;
use crate::variables::{Access, InitialDeps, Unit, Variable};

#[derive(Debug, Clone, PartialEq)]
pub struct DecaySettings {
    pub k: f64,
    pub x0: f64,
    pub n: i32,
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

#[derive(Debug, Clone, Copy)]
pub struct DecayOutputs {
    pub x: f64,
    pub dx: f64,
}

pub struct Decay {
    k: f64,
}

static VARIABLES: &[Variable<DecaySettings, DecayOutputs>] = &[
    Variable {
        vr: 0,
        name: "k",
        description: "rate",
        unit: Some("1/s"),
        display_unit: None,
        access: Access::RealParameter {
            get: |s| s.k,
            set: |s, v| s.k = v,
        },
    },
    Variable {
        vr: 1,
        name: "x0",
        description: "start",
        unit: None,
        display_unit: None,
        access: Access::RealParameter {
            get: |s| s.x0,
            set: |s, v| s.x0 = v,
        },
    },
    Variable {
        vr: 2,
        name: "n",
        description: "an integer",
        unit: None,
        display_unit: None,
        access: Access::IntegerParameter {
            get: |s| s.n,
            set: |s, v| {
                s.n = v;
                Ok(())
            },
        },
    },
    Variable {
        vr: 3,
        name: "on",
        description: "a boolean",
        unit: None,
        display_unit: None,
        access: Access::BooleanParameter {
            get: |s| s.on,
            set: |s, v| s.on = v,
        },
    },
    Variable {
        vr: 10,
        name: "u",
        description: "input",
        unit: None,
        display_unit: None,
        access: Access::RealInput { start: || 0.5 },
    },
    Variable {
        vr: 20,
        name: "x",
        description: "state",
        unit: None,
        display_unit: None,
        access: Access::RealOutput {
            get: |o| o.x,
            depends: &["x"],
            initial: InitialDeps::Only(&["x0"]),
        },
    },
    Variable {
        vr: 21,
        name: "der(x)",
        description: "derivative",
        unit: None,
        display_unit: None,
        access: Access::RealDerivative {
            state: "x",
            get: |o| o.dx,
            depends: &["x", "u"],
        },
    },
];

static UNITS: &[Unit] = &[Unit {
    name: "1/s",
    kg: 0,
    m: 0,
    s: -1,
    a: 0,
    rad: 0,
    factor: 1.0,
    display: &[],
}];

impl Model for Decay {
    type Settings = DecaySettings;
    type States = [f64; 1];
    type Outputs = DecayOutputs;
    const MODEL_IDENTIFIER: &'static str = "Decay";
    const DESCRIPTION: &'static str = "x' = -k x + u";
    const VERSION: &'static str = "0";
    const GENERATION_TOOL: &'static str = "fmi2-slave tests";
    const DEFAULT_EXPERIMENT: (f64, f64, f64) = (0.0, 1.0, 0.1);

    fn variables() -> &'static [Variable<DecaySettings, DecayOutputs>] {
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
