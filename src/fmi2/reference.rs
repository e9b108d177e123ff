//! The default experiment simulated in-process through the same [`Instance`] code the C
//! functions use: the FMU's reference result.

use super::instance::{Instance, Logger};
use super::types::Fmi2Status;
use super::variables::{format_real, Access, VARIABLES};
use super::xml::DEFAULT_EXPERIMENT;

/// Rows of the reference result are written every this many communication steps.
pub const REFERENCE_EVERY: u64 = 10;

struct Collect(std::cell::RefCell<Vec<String>>);

impl Logger for Collect {
    fn log(&self, _status: Fmi2Status, _category: &str, message: &str) {
        self.0.borrow_mut().push(message.to_owned());
    }
}

/// Simulates the default experiment (all start values, `crankTorque` = its start) with a
/// step of [`DEFAULT_EXPERIMENT`]'s step size and returns a CSV of `time` and every output,
/// one row every [`REFERENCE_EVERY`] steps, Reals in their shortest round-trip form.
pub fn default_experiment_csv() -> Result<String, String> {
    let (t0, t1, h) = DEFAULT_EXPERIMENT;
    let mut inst = Instance::new("reference", Box::new(Collect(Default::default())), false);
    let fail = |f: super::instance::Failure| format!("default experiment failed: {}", f.message);
    inst.setup_experiment(None, t0, Some(t1)).map_err(fail)?;
    inst.enter_initialization_mode().map_err(fail)?;
    inst.exit_initialization_mode().map_err(fail)?;
    let outputs: Vec<_> = VARIABLES
        .iter()
        .filter(|v| matches!(v.access, Access::RealOutput { .. }))
        .collect();
    let vrs: Vec<u32> = outputs.iter().map(|v| v.vr).collect();
    let mut csv = String::from("\"time\"");
    for v in &outputs {
        csv.push_str(&format!(",\"{}\"", v.name));
    }
    csv.push('\n');
    let steps = ((t1 - t0) / h).round() as u64;
    let mut values = vec![0.0; vrs.len()];
    for k in 0..=steps {
        if k > 0 {
            inst.do_step(inst.core().clock.time(), h).map_err(fail)?;
        }
        if k % REFERENCE_EVERY == 0 {
            inst.get_real(&vrs, &mut values).map_err(fail)?;
            csv.push_str(&format_real(inst.core().clock.time()));
            for x in &values {
                csv.push(',');
                csv.push_str(&format_real(*x));
            }
            csv.push('\n');
        }
    }
    Ok(csv)
}
