//! The fixed-step loop, call for call as cosim/fmpy_master.py `run`: instantiate every
//! component in SSD order; for each, fmi2SetupExperiment(start, stop) and enter initialisation
//! (FMI 3.0: fmi3EnterInitializationMode(start, stop)) and one fmi2SetReal (fmi3SetFloat64) of
//! its start values; exit initialisation for each; then at every
//! communication point t_k = t0 + k h (k = 0..n, n = round((stop - t0) / h)): the transfer
//! (Jacobi: every connected output read, then every input set; Gauss-Seidel: connection by
//! connection, sorted by the order of their start components), the reads (one fmi2GetReal per
//! component, then the Boolean ones), and for k < n a doStep of every component over [t_k, t_k + h].
//! The reads are the caller's: the metrics' variables (the fmpy master reads every output; a
//! getReal does not change an FMU's state, and the tests compare both ways of reading).

use std::time::Instant;

use crate::fmi::{Instance, Library};
use crate::job::{Job, RunRequest, Scheme, StartValue, Var};

/// The columns read at every communication point: `values[j][k]` is `reads[j]` at t_k.
pub struct Recorded {
    pub times: Vec<f64>,
    pub reals: Vec<Var>,
    pub values: Vec<Vec<f64>>,
    pub booleans: Vec<Var>,
    /// fmi2Boolean values (0 false).
    pub flags: Vec<Vec<i32>>,
    /// [s] the stepping loop's wall time.
    pub loop_s: f64,
    /// [s] the wall time of each component's doSteps (the FMUs' own cost), in component order.
    pub do_step_s: Vec<f64>,
}

impl Recorded {
    /// The column of a Real variable (it is read whenever it is a probe or traced).
    pub fn real(&self, v: Var) -> &[f64] {
        let j = self
            .reals
            .iter()
            .position(|x| *x == v)
            .expect("every probe is read");
        &self.values[j]
    }
}

/// The start values of a run: the package's, each overridden in place by the run's value of
/// the same "component.name", the others appended in the run's order (a Python dict update).
pub fn start_values(job: &Job, run: &RunRequest) -> Vec<StartValue> {
    let mut out = job.start_values.clone();
    for p in &run.parameters {
        match out
            .iter_mut()
            .find(|s| s.component == p.component && s.name == p.name)
        {
            Some(s) => s.value = p.value,
            None => out.push(p.clone()),
        }
    }
    out
}

/// The number of communication steps: round half to even, as Python's round.
pub fn steps(job: &Job) -> usize {
    ((job.stop_time - job.start_time) / job.step).round_ties_even() as usize
}

/// Runs one co-simulation, reading `reals` and `booleans` at every communication point.
/// The error is fmpy's wording of the failed call, with the FMUs' log when they logged.
pub fn run(
    job: &Job,
    libraries: &[&Library],
    run: &RunRequest,
    reals: &[Var],
    booleans: &[Var],
) -> Result<Recorded, String> {
    let mut instances = Vec::with_capacity(job.components.len());
    for (c, lib) in job.components.iter().zip(libraries) {
        instances.push(Instance::new(
            lib,
            &c.name,
            &c.guid,
            &c.resources,
            &c.log_categories,
        )?);
    }
    match stepped(job, &mut instances, run, reals, booleans) {
        Ok(rec) => {
            for i in instances {
                i.close()?;
            }
            Ok(rec)
        }
        Err(e) => {
            let logs: Vec<String> = instances
                .iter()
                .filter_map(|i| i.log_text().map(|t| format!("{}: {t}", i.name)))
                .collect();
            drop(instances); // freed without fmi2Terminate, as the fmpy master does
            Err(if logs.is_empty() {
                e
            } else {
                format!("{e} (FMU log: {})", logs.join("; "))
            })
        }
    }
}

/// The variables of `vars` per component, as (value references, indices into `vars`).
fn by_component(n: usize, vars: &[Var]) -> Vec<(Vec<u32>, Vec<usize>)> {
    let mut out = vec![(Vec::new(), Vec::new()); n];
    for (j, v) in vars.iter().enumerate() {
        out[v.component].0.push(v.vr);
        out[v.component].1.push(j);
    }
    out
}

fn stepped(
    job: &Job,
    inst: &mut [Instance],
    run: &RunRequest,
    reals: &[Var],
    booleans: &[Var],
) -> Result<Recorded, String> {
    let (t0, h) = (job.start_time, job.step);
    let starts = start_values(job, run);
    for (c, i) in inst.iter_mut().enumerate() {
        i.enter_initialization_mode(t0, job.stop_time, job.tolerance)?;
        let mine: Vec<&StartValue> = starts.iter().filter(|s| s.component == c).collect();
        if !mine.is_empty() {
            let vr: Vec<u32> = mine.iter().map(|s| s.vr).collect();
            let v: Vec<f64> = mine.iter().map(|s| s.value).collect();
            i.set_real(&vr, &v)?;
        }
    }
    for i in inst.iter_mut() {
        i.exit_initialization_mode()?;
    }

    let mut transfer = job.connections.clone();
    if job.scheme == Scheme::GaussSeidel {
        transfer.sort_by_key(|(out, _)| out.component); // stable, as Python's sort
    }
    let n = steps(job);
    let real_groups = by_component(inst.len(), reals);
    let bool_groups = by_component(inst.len(), booleans);
    let mut values = vec![Vec::with_capacity(n + 1); reals.len()];
    let mut flags = vec![Vec::with_capacity(n + 1); booleans.len()];
    let mut times = Vec::with_capacity(n + 1);
    let mut exchanged = vec![0.0; transfer.len()];
    let mut rbuf = vec![0.0; reals.len()];
    let mut bbuf = vec![0; booleans.len()];
    let mut do_step_s = vec![0.0; inst.len()];
    let clock = Instant::now();
    for k in 0..=n {
        let t = t0 + k as f64 * h;
        times.push(t);
        match job.scheme {
            Scheme::Jacobi => {
                for ((out, _), x) in transfer.iter().zip(exchanged.iter_mut()) {
                    inst[out.component].get_real(&[out.vr], std::slice::from_mut(x))?;
                }
                for ((_, inp), x) in transfer.iter().zip(&exchanged) {
                    inst[inp.component].set_real(&[inp.vr], &[*x])?;
                }
            }
            Scheme::GaussSeidel => {
                for (out, inp) in &transfer {
                    let mut x = [0.0];
                    inst[out.component].get_real(&[out.vr], &mut x)?;
                    inst[inp.component].set_real(&[inp.vr], &x)?;
                }
            }
        }
        for (c, (vr, idx)) in real_groups.iter().enumerate() {
            if !vr.is_empty() {
                let buf = &mut rbuf[..vr.len()];
                inst[c].get_real(vr, buf)?;
                for (x, &j) in buf.iter().zip(idx) {
                    values[j].push(*x);
                }
            }
        }
        for (c, (vr, idx)) in bool_groups.iter().enumerate() {
            if !vr.is_empty() {
                let buf = &mut bbuf[..vr.len()];
                inst[c].get_boolean(vr, buf)?;
                for (x, &j) in buf.iter().zip(idx) {
                    flags[j].push(*x);
                }
            }
        }
        if k < n {
            for (i, spent) in inst.iter_mut().zip(do_step_s.iter_mut()) {
                let c = Instant::now();
                i.do_step(t, h)?;
                *spent += c.elapsed().as_secs_f64();
            }
        }
    }
    Ok(Recorded {
        times,
        reals: reals.to_vec(),
        values,
        booleans: booleans.to_vec(),
        flags,
        loop_s: clock.elapsed().as_secs_f64(),
        do_step_s,
    })
}

#[cfg(test)]
mod tests {
    use super::*;

    /// A job of two components with two start values, doubles as bit patterns.
    fn job(start: f64, stop: f64, step: f64) -> Job {
        serde_json::from_value(job_text(start, stop, step)).expect("a valid job")
    }

    /// [`job`]'s JSON line.
    fn job_text(start: f64, stop: f64, step: f64) -> serde_json::Value {
        let v = |c: usize, vr: u32| serde_json::json!({"component": c, "vr": vr});
        let comp =
            |n: &str| serde_json::json!({"name": n, "library": "", "guid": "", "resources": ""});
        let text = serde_json::json!({
            "components": [comp("vehicle"), comp("motor")],
            "connections": [[v(1, 30), v(0, 40)], [v(0, 51), v(1, 20)]],
            "start_values": [
                {"component": 0, "name": "driveInertia", "vr": 11, "value": 1.0732499999999999e-4f64.to_bits()},
                {"component": 1, "name": "throttle", "vr": 21, "value": 0.843f64.to_bits()},
            ],
            "start_time": start.to_bits(), "stop_time": stop.to_bits(), "step": step.to_bits(),
            "scheme": "gauss-seidel", "window": 0.5f64.to_bits(),
            "probes": {"crank_angle": v(0, 0), "crank_speed": v(0, 1), "lift": v(0, 2), "thrust": v(0, 3),
                       "kinetic_energy": v(0, 4), "potential_energy": v(0, 5), "aero_work": v(0, 6),
                       "crank_work": v(0, 7), "motor": null, "cutoff": null},
        });
        text
    }

    #[test]
    fn doubles_cross_as_bit_patterns() {
        let j = job(0.0, 0.7, 1e-3);
        assert_eq!(
            j.start_values[0].value.to_bits(),
            1.0732499999999999e-4f64.to_bits()
        );
        assert_eq!((j.step, j.scheme), (1e-3, Scheme::GaussSeidel));
    }

    #[test]
    fn a_component_is_fmi2_unless_it_says_fmi3() {
        use crate::fmi::Version;
        let j = job(0.0, 0.7, 1e-3);
        assert_eq!(j.components[0].fmi_version, Version::Fmi2);
        assert!(j.components[0].log_categories.is_empty());
        let c: crate::job::ComponentSpec = serde_json::from_value(serde_json::json!({
            "name": "vehicle", "library": "", "guid": "", "resources": "/r/",
            "fmi_version": "3.0", "log_categories": ["logStatusError"]}))
        .expect("a valid component");
        assert_eq!(
            (c.fmi_version, c.log_categories),
            (Version::Fmi3, vec!["logStatusError".to_string()])
        );
        let bad = serde_json::from_value::<crate::job::ComponentSpec>(serde_json::json!({
            "name": "v", "library": "", "guid": "", "resources": "", "fmi_version": "1.0"}));
        assert!(bad.is_err());
    }

    #[test]
    fn run_values_override_in_place_and_new_ones_follow() {
        let j = job(0.0, 0.7, 1e-3);
        let run: RunRequest =
            serde_json::from_value(serde_json::json!({"run_id": 3, "parameters": [
                {"component": 1, "name": "twist", "vr": 9, "value": 2.0f64.to_bits()},
                {"component": 1, "name": "throttle", "vr": 21, "value": 0.9f64.to_bits()},
            ]}))
            .expect("a valid run");
        let s = start_values(&j, &run);
        let got: Vec<(&str, f64)> = s.iter().map(|x| (x.name.as_str(), x.value)).collect();
        assert_eq!(
            got,
            [
                ("driveInertia", 1.0732499999999999e-4),
                ("throttle", 0.9),
                ("twist", 2.0)
            ]
        );
    }

    #[test]
    fn the_tolerance_is_optional_and_crosses_as_a_bit_pattern() {
        assert_eq!(job(0.0, 0.7, 1e-3).tolerance, None);
        let with = |tolerance: serde_json::Value| {
            let mut text = job_text(0.0, 0.7, 1e-3);
            text["tolerance"] = tolerance;
            serde_json::from_value::<Job>(text).map(|j| j.tolerance.map(f64::to_bits))
        };
        assert_eq!(
            with(serde_json::json!(1e-4f64.to_bits())).unwrap(),
            Some(1e-4f64.to_bits())
        );
        assert_eq!(with(serde_json::Value::Null).unwrap(), None);
        assert!(
            with(serde_json::json!(1e-4)).is_err(),
            "a decimal is not a bit pattern"
        );
    }

    #[test]
    fn steps_round_half_to_even_as_python() {
        assert_eq!(steps(&job(0.0, 0.7, 1e-3)), 700); // 699.9999999999999
        assert_eq!(steps(&job(0.0, 2.5, 1.0)), 2);
        assert_eq!(steps(&job(0.0, 3.5, 1.0)), 4);
    }
}
