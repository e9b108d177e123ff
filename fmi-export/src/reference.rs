//! A model's default experiment simulated in-process through the same [`Instance`] code the
//! C functions use: the FMU's reference result.

use crate::instance::{Failure, Instance, Quiet};
use crate::model::Model;
use crate::variables::{format_real, Access};

/// Rows of the reference result are written every this many communication steps.
pub const REFERENCE_EVERY: u64 = 10;

/// Simulates the default experiment in co-simulation (all start values, inputs at their
/// starts) with the step size of [`Model::DEFAULT_EXPERIMENT`] and returns a CSV of `time`
/// and every output, one row every [`REFERENCE_EVERY`] steps, Reals in their shortest
/// round-trip form.
pub fn default_experiment_csv<M: Model>() -> Result<String, String> {
    let (t0, t1, h) = M::DEFAULT_EXPERIMENT;
    let mut inst = Instance::<M>::new("reference", Box::new(Quiet), false);
    let fail = |f: Failure| format!("default experiment failed: {}", f.message);
    inst.setup_experiment(None, t0, Some(t1)).map_err(fail)?;
    inst.enter_initialization_mode().map_err(fail)?;
    inst.exit_initialization_mode().map_err(fail)?;
    let outputs: Vec<_> = M::variables()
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
            inst.do_step(inst.time(), h).map_err(fail)?;
        }
        if k % REFERENCE_EVERY == 0 {
            inst.get_real(&vrs, &mut values).map_err(fail)?;
            csv.push_str(&format_real(inst.time()));
            for x in &values {
                csv.push(',');
                csv.push_str(&format_real(*x));
            }
            csv.push('\n');
        }
    }
    Ok(csv)
}
