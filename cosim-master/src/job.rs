//! The batch protocol, JSON lines on stdin and stdout: the first input line is a [`Job`] (the
//! system and the experiment), every further line a [`RunRequest`]; each run answers one
//! [`RunResult`] line, in input order, flushed as soon as the run ends.
//!
//! The system is the SSP package as cosim/ssp.py reads it (components in SSD order, the
//! connections in file order, the parameter sets' start values in file order), with every
//! variable already resolved to its value reference from the FMU's modelDescription.xml, so the
//! master runs on exactly the doubles that the fmpy master reads from the same files.
//!
//! The input's doubles are their IEEE 754 bit patterns (u64): serde_json's default parsing of
//! decimal numbers is not always correctly rounded (1 ulp off for some), and a run must start
//! from the very doubles the fmpy master starts from. The output's doubles are decimal
//! (serde_json writes the shortest round-trip form, which Python reads back exactly).

use serde::{Deserialize, Deserializer, Serialize};

/// A double given as its bit pattern (`struct.unpack("<Q", struct.pack("<d", x))` in Python).
fn bits<'de, D: Deserializer<'de>>(d: D) -> Result<f64, D::Error> {
    u64::deserialize(d).map(f64::from_bits)
}

/// An optional double given as its bit pattern (absent or null: none).
fn opt_bits<'de, D: Deserializer<'de>>(d: D) -> Result<Option<f64>, D::Error> {
    Option::<u64>::deserialize(d).map(|b| b.map(f64::from_bits))
}

/// One FMU of the system.
#[derive(Debug, Clone, Deserialize)]
pub struct ComponentSpec {
    /// The component's name in the SSD (also the instance name).
    pub name: String,
    /// The shared library: `<extracted FMU>/binaries/<platform>/<modelIdentifier>.so`.
    pub library: String,
    /// The modelDescription's guid (FMI 3.0: its instantiationToken).
    pub guid: String,
    /// The `file://` URI of the extracted FMU's resources directory (fmpy's); FMI 3.0: its
    /// path, ending with a slash.
    pub resources: String,
    /// The FMU's standard, "2.0" (the default) or "3.0": a system may mix them.
    #[serde(default)]
    pub fmi_version: crate::fmi::Version,
    /// FMI 3.0: the log categories to turn on (empty: all of them).
    #[serde(default)]
    pub log_categories: Vec<String>,
}

/// A Real variable of a component.
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize, Serialize)]
pub struct Var {
    /// Index into [`Job::components`].
    pub component: usize,
    /// Value reference.
    pub vr: u32,
}

/// A start value "component.name" = value.
#[derive(Debug, Clone, Deserialize)]
pub struct StartValue {
    pub component: usize,
    pub name: String,
    pub vr: u32,
    #[serde(deserialize_with = "bits")]
    pub value: f64,
}

/// The coupling scheme at each communication point (see cosim/fmpy_master.py).
#[derive(Debug, Clone, Copy, PartialEq, Eq, Deserialize)]
#[serde(rename_all = "kebab-case")]
pub enum Scheme {
    /// Every connected output read, then every input set, then every component steps.
    Jacobi,
    /// The connections transferred one by one in the order of their start components.
    GaussSeidel,
}

/// The variables the metrics need (cosim/campaign.py `metrics`), by role.
#[derive(Debug, Clone, Deserialize)]
pub struct Probes {
    pub crank_angle: Var,
    pub crank_speed: Var,
    pub lift: Var,
    pub thrust: Var,
    pub kinetic_energy: Var,
    pub potential_energy: Var,
    pub aero_work: Var,
    pub crank_work: Var,
    /// The drive's, when the system has one: battery energy, state of charge, the losses.
    pub motor: Option<MotorProbes>,
    /// The output that turns non-zero at the drive's cutoff, if any.
    pub cutoff: Option<Cutoff>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct MotorProbes {
    pub battery_energy: Var,
    pub state_of_charge: Var,
    /// common.LOSSES, in that order (summed left to right).
    pub losses: Vec<Var>,
}

#[derive(Debug, Clone, Deserialize)]
pub struct Cutoff {
    pub var: Var,
    /// Read with fmi2GetBoolean or fmi3GetBoolean (else as a Real, fmi2GetReal or fmi3GetFloat64).
    pub boolean: bool,
}

/// The system and the experiment, the first input line.
#[derive(Debug, Clone, Deserialize)]
pub struct Job {
    pub components: Vec<ComponentSpec>,
    /// (output, input) pairs in the SSD's file order.
    pub connections: Vec<(Var, Var)>,
    /// The package's start values, in cosim.ssp's order.
    pub start_values: Vec<StartValue>,
    /// [s]
    #[serde(deserialize_with = "bits")]
    pub start_time: f64,
    /// [s]
    #[serde(deserialize_with = "bits")]
    pub stop_time: f64,
    /// [s] the communication step.
    #[serde(deserialize_with = "bits")]
    pub step: f64,
    /// The relative tolerance passed to every FMU (fmi2SetupExperiment,
    /// fmi3EnterInitializationMode); absent: none defined, the FMUs use their own.
    #[serde(default, deserialize_with = "opt_bits")]
    pub tolerance: Option<f64>,
    pub scheme: Scheme,
    /// [s] the final window for the settled values.
    #[serde(deserialize_with = "bits")]
    pub window: f64,
    pub probes: Probes,
    /// Real variables recorded at every communication point when a run asks for its trace
    /// (cosim/fmpy_master.py `default_record`), in that order.
    #[serde(default)]
    pub trace: Vec<Var>,
}

/// One run: its id and the start values it overrides.
#[derive(Debug, Clone, Deserialize)]
pub struct RunRequest {
    pub run_id: i64,
    #[serde(default)]
    pub parameters: Vec<StartValue>,
    /// Also return the trace columns (every communication point).
    #[serde(default)]
    pub trace: bool,
}

/// A metric's value: a number, or null where undefined; non-finite numbers as the strings
/// "NaN", "Infinity", "-Infinity" (JSON has no such numbers).
#[derive(Debug, Clone, PartialEq, Serialize)]
#[serde(untagged)]
pub enum Value {
    Number(f64),
    Text(&'static str),
    Null,
}

impl From<Option<f64>> for Value {
    fn from(x: Option<f64>) -> Self {
        match x {
            None => Value::Null,
            Some(v) if v.is_nan() => Value::Text("NaN"),
            Some(v) if v == f64::INFINITY => Value::Text("Infinity"),
            Some(v) if v == f64::NEG_INFINITY => Value::Text("-Infinity"),
            Some(v) => Value::Number(v),
        }
    }
}

/// One output line.
#[derive(Debug, Serialize)]
pub struct RunResult {
    pub run_id: i64,
    /// "ok" or "failed" (the campaign tells "unsettled" from the metrics).
    pub status: &'static str,
    /// Why the run failed, with the FMUs' log.
    pub error: Option<String>,
    /// cosim/campaign.py METRICS, by name (empty when failed).
    pub metrics: Vec<(&'static str, Value)>,
    /// [s] the run's wall time in the master (instantiation to free).
    pub wall_s: f64,
    /// [s] the wall time of the stepping loop alone.
    pub loop_s: f64,
    /// [s] the wall time of each component's doSteps within it (the FMUs' own cost).
    pub do_step_s: Vec<f64>,
    /// Communication steps taken.
    pub steps: usize,
    /// The trace columns, in [`Job::trace`] order, when asked for (non-finite values as
    /// strings, as in `metrics`).
    #[serde(skip_serializing_if = "Option::is_none")]
    pub trace: Option<Vec<Vec<Value>>>,
}
