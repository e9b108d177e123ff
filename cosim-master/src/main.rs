//! `cosim-master`: runs a chunk of a campaign's co-simulations, JSON lines in, JSON lines out
//! (see [`job`]): `cosim-master < chunk.jsonl`. cosim/native.py writes the lines and starts one
//! such process per chunk of runs, so that an FMU that crashes costs only its own process.
//!
//! Exit status: 0 when every run was answered (a failed run is an answer), 2 when the input is
//! not the protocol (the message on stderr).

mod fmi;
mod job;
mod master;
mod metrics;

use std::io::{BufRead, BufWriter, Write};
use std::process::ExitCode;
use std::time::Instant;

use fmi::Library;
use job::{Job, RunRequest, RunResult, Value, Var};

/// The Real and Boolean variables a run reads at every communication point: the trace (when
/// asked for) then the probes not in it, per component; the Boolean cutoff.
fn reads(job: &Job, trace: bool) -> (Vec<Var>, Vec<Var>) {
    let p = &job.probes;
    let mut reals: Vec<Var> = if trace { job.trace.clone() } else { Vec::new() };
    let mut probes = vec![
        p.crank_angle,
        p.crank_speed,
        p.lift,
        p.thrust,
        p.kinetic_energy,
        p.potential_energy,
        p.aero_work,
        p.crank_work,
    ];
    if let Some(m) = &p.motor {
        probes.extend([m.battery_energy, m.state_of_charge]);
        probes.extend(&m.losses);
    }
    let mut booleans = Vec::new();
    match &p.cutoff {
        Some(c) if c.boolean => booleans.push(c.var),
        Some(c) => probes.push(c.var),
        None => {}
    }
    for v in probes {
        if !reals.contains(&v) {
            reals.push(v);
        }
    }
    // Grouped per component in component order, each group in its own order (the fmpy
    // master's record: one dict entry per component).
    reals.sort_by_key(|v| v.component);
    (reals, booleans)
}

fn answer(job: &Job, libs: &Result<Vec<Library>, String>, run: &RunRequest) -> RunResult {
    let clock = Instant::now();
    let mut res = RunResult {
        run_id: run.run_id,
        status: "failed",
        error: None,
        metrics: Vec::new(),
        wall_s: 0.0,
        loop_s: 0.0,
        do_step_s: Vec::new(),
        steps: 0,
        trace: None,
    };
    let outcome = libs.as_ref().map_err(Clone::clone).and_then(|libs| {
        let libs: Vec<&Library> = libs.iter().collect();
        let (reals, booleans) = reads(job, run.trace);
        master::run(job, &libs, run, &reals, &booleans)
    });
    match outcome {
        Ok(rec) => {
            let m = metrics::metrics(&rec, &job.probes, job.window);
            res.status = "ok";
            res.metrics = metrics::NAMES
                .iter()
                .zip(m)
                .map(|(n, v)| (*n, Value::from(v)))
                .collect();
            res.loop_s = rec.loop_s;
            res.do_step_s = rec.do_step_s.clone();
            res.steps = rec.times.len() - 1;
            if run.trace {
                res.trace = Some(
                    job.trace
                        .iter()
                        .map(|&v| rec.real(v).iter().map(|&x| Value::from(Some(x))).collect())
                        .collect(),
                );
            }
        }
        Err(e) => res.error = Some(e),
    }
    res.wall_s = clock.elapsed().as_secs_f64();
    res
}

fn serve() -> Result<(), String> {
    let stdin = std::io::stdin().lock();
    let mut out = BufWriter::new(std::io::stdout().lock());
    let mut lines = stdin.lines();
    let header = match lines.next() {
        Some(l) => l.map_err(|e| format!("reading the job: {e}"))?,
        None => return Err("no job on stdin (the first line is the job, JSON)".into()),
    };
    let job: Job = serde_json::from_str(&header).map_err(|e| format!("the job line: {e}"))?;
    if let Some(v) = job
        .connections
        .iter()
        .flat_map(|(a, b)| [a, b])
        .find(|v| v.component >= job.components.len())
    {
        return Err(format!(
            "the job line: a connection names component {} of {}",
            v.component,
            job.components.len()
        ));
    }
    if !(job.step > 0.0 && job.stop_time > job.start_time) {
        return Err(format!(
            "the job line: step {} and stop time {} (start {})",
            job.step, job.stop_time, job.start_time
        ));
    }
    if let Some(tol) = job.tolerance.filter(|t| !(t.is_finite() && *t > 0.0)) {
        return Err(format!(
            "the job line: tolerance {tol} (a finite positive relative tolerance, or none)"
        ));
    }
    // Opened once for the chunk; a library that cannot be opened fails every run with why.
    let libs: Result<Vec<Library>, String> = job
        .components
        .iter()
        .map(|c| Library::open(&c.library, c.fmi_version))
        .collect();
    for line in lines {
        let line = line.map_err(|e| format!("reading a run: {e}"))?;
        if line.trim().is_empty() {
            continue;
        }
        let run: RunRequest =
            serde_json::from_str(&line).map_err(|e| format!("a run line: {e}: {line}"))?;
        let res = answer(&job, &libs, &run);
        serde_json::to_writer(&mut out, &res).map_err(|e| format!("writing a result: {e}"))?;
        out.write_all(b"\n")
            .and_then(|_| out.flush())
            .map_err(|e| format!("writing a result: {e}"))?;
    }
    Ok(())
}

fn main() -> ExitCode {
    match serve() {
        Ok(()) => ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("cosim-master: {e}");
            ExitCode::from(2)
        }
    }
}
