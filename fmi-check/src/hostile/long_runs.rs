//! Long runs (scripts/hostile.sh): sequences in child processes, a soak, threads.
#![allow(non_snake_case)]

use super::*;
use std::time::{Duration, Instant};

use fmi_export::exports::*;
use fmi_export::instance::{table, Standard};
use fmi_export::model::Model;
use fmi_export::types::*;
use fmi_export::variables::BaseType;

/// What a long run needs to know of an FMU beyond its table.
pub struct Profile {
    /// Inputs set for the soak and the thread test: (name, value).
    pub soak_inputs: &'static [(&'static str, f64)],
    /// The energy balance: sum of coefficient x (output now - output at the start) is zero
    /// up to integration error.
    pub balance: &'static [(&'static str, f64)],
    /// Outputs that must stay in a closed interval: (name, min, max).
    pub bounds: &'static [(&'static str, f64, f64)],
    /// Bad inputs to time: (label, Reals set before initialisation, Integers set, Reals set
    /// after it, step size, steps).
    pub worst: &'static [Worst],
}

/// One bad-input case of [`Profile::worst`].
pub struct Worst {
    /// What the case is.
    pub label: &'static str,
    /// Real variables set in initialization mode.
    pub reals: &'static [(&'static str, f64)],
    /// Integer variables set in initialization mode.
    pub ints: &'static [(&'static str, i32)],
    /// Boolean variables set in initialization mode.
    pub bools: &'static [(&'static str, bool)],
    /// Inputs set after initialisation.
    pub inputs: &'static [(&'static str, f64)],
    /// Communication step [s].
    pub step: f64,
    /// Steps to try.
    pub steps: u32,
}

/// Times every call of each bad case: instantiate, set, exit initialisation, the steps.
pub fn worst<M: Model>(p: &Profile) -> String {
    let mut lines = Vec::new();
    let mut overall = Duration::ZERO;
    for w in p.worst {
        let mut slowest = Duration::ZERO;
        let mut timed = |f: &mut dyn FnMut() -> Fmi2Status| {
            let t0 = Instant::now();
            let s = f();
            slowest = slowest.max(t0.elapsed());
            s
        };
        let s = Session::<M>::new(Fmi2Type::CoSimulation);
        let c = s.c;
        let mut statuses = Vec::new();
        // SAFETY: live instance; one value per value reference.
        unsafe {
            timed(&mut || fmi2EnterInitializationMode::<M>(c));
            for (n, v) in w.reals {
                timed(&mut || fmi2SetReal::<M>(c, &vr_of::<M>(n), 1, v));
            }
            for (n, v) in w.ints {
                timed(&mut || fmi2SetInteger::<M>(c, &vr_of::<M>(n), 1, v));
            }
            for (n, v) in w.bools {
                let b = if *v { FMI2_TRUE } else { FMI2_FALSE };
                timed(&mut || fmi2SetBoolean::<M>(c, &vr_of::<M>(n), 1, &b));
            }
            statuses.push(timed(&mut || fmi2ExitInitializationMode::<M>(c)));
            for (n, v) in w.inputs {
                timed(&mut || fmi2SetReal::<M>(c, &vr_of::<M>(n), 1, v));
            }
            for k in 0..w.steps {
                let st =
                    timed(&mut || fmi2DoStep::<M>(c, f64::from(k) * w.step, w.step, FMI2_TRUE));
                statuses.push(st);
                if st != Fmi2Status::Ok {
                    break;
                }
            }
        }
        overall = overall.max(slowest);
        lines.push(format!(
            "  {}: statuses {:?}, slowest call {:.1} ms",
            w.label,
            statuses,
            slowest.as_secs_f64() * 1e3
        ));
    }
    format!(
        "bad-input table, worst call {:.1} ms:\n{}",
        overall.as_secs_f64() * 1e3,
        lines.join("\n")
    )
}

fn vr_of<M: Model>(name: &str) -> u32 {
    table::<M>()
        .by_name(name)
        .unwrap_or_else(|| panic!("no variable `{name}`"))
        .vr
}

/// A co-simulation instance initialised with `inputs`, for soak and thread runs.
struct Run<M: Model> {
    s: Session<M>,
    out: Vec<u32>,
}

impl<M: Model> Run<M> {
    fn new(inputs: &[(&str, f64)]) -> Self {
        let s = Session::<M>::new(Fmi2Type::CoSimulation);
        let c = s.c;
        // SAFETY: live instance; one value per value reference.
        unsafe {
            fmi2SetupExperiment::<M>(c, 0, 0.0, 0.0, 0, 0.0);
            fmi2EnterInitializationMode::<M>(c);
            for (n, v) in inputs {
                fmi2SetReal::<M>(c, &vr_of::<M>(n), 1, v);
            }
            assert_eq!(fmi2ExitInitializationMode::<M>(c), Fmi2Status::Ok);
        }
        let out = M::variables()
            .iter()
            .filter(|v| v.base_type() == BaseType::Real)
            .map(|v| v.vr)
            .collect();
        Self { s, out }
    }

    fn step(&self, t: f64, h: f64) -> Fmi2Status {
        // SAFETY: live instance.
        unsafe { fmi2DoStep::<M>(self.s.c, t, h, FMI2_TRUE) }
    }

    fn get(&self, vrs: &[u32]) -> Vec<f64> {
        let mut v = vec![0.0; vrs.len()];
        // SAFETY: live instance; arrays of the same length.
        let st = unsafe { fmi2GetReal::<M>(self.s.c, vrs.as_ptr(), vrs.len(), v.as_mut_ptr()) };
        assert_eq!(st, Fmi2Status::Ok);
        v
    }
}

/// `n` communication steps of `h` from t = 0; returns the bits of every Real after each
/// of `samples` evenly spaced steps.
fn trajectory<M: Model>(p: &Profile, n: u64, h: f64, samples: u64) -> Vec<u64> {
    let r = Run::<M>::new(p.soak_inputs);
    let mut bits = Vec::new();
    for k in 0..n {
        assert_eq!(r.step(k as f64 * h, h), Fmi2Status::Ok);
        if (k + 1) % (n / samples).max(1) == 0 {
            bits.extend(r.get(&r.out).iter().map(|x| x.to_bits()));
        }
    }
    bits
}

/// The soak: `seconds` of simulated time at steps of `h`; prints the energy balance and
/// fails on any non-finite output or bound violation.
pub fn soak<M: Model>(p: &Profile, seconds: f64, h: f64) -> Result<String, String> {
    let r = Run::<M>::new(p.soak_inputs);
    let n = (seconds / h).round() as u64;
    let bal: Vec<u32> = p.balance.iter().map(|(n, _)| vr_of::<M>(n)).collect();
    let bnd: Vec<u32> = p.bounds.iter().map(|(n, _, _)| vr_of::<M>(n)).collect();
    let e0 = r.get(&bal);
    let t0 = Instant::now();
    let mut slowest = Duration::ZERO;
    let mut worst_residual = 0.0f64;
    let mut scale = 0.0f64;
    for k in 0..n {
        let c0 = Instant::now();
        let st = r.step(k as f64 * h, h);
        slowest = slowest.max(c0.elapsed());
        if st != Fmi2Status::Ok {
            return Err(format!(
                "step {k} at t = {} s returned {st:?}",
                k as f64 * h
            ));
        }
        if k % 1000 == 999 || k + 1 == n {
            let all = r.get(&r.out);
            if let Some(i) = all.iter().position(|x| !x.is_finite()) {
                return Err(format!(
                    "output vr {} is {} at t = {} s",
                    r.out[i],
                    all[i],
                    (k + 1) as f64 * h
                ));
            }
            for ((name, lo, hi), x) in p.bounds.iter().zip(r.get(&bnd)) {
                if !(x >= *lo && x <= *hi) {
                    return Err(format!(
                        "{name} = {x} outside [{lo}, {hi}] at t = {} s",
                        (k + 1) as f64 * h
                    ));
                }
            }
            let e = r.get(&bal);
            let terms: Vec<f64> = p
                .balance
                .iter()
                .zip(e.iter().zip(&e0))
                .map(|((_, c), (a, b))| c * (a - b))
                .collect();
            worst_residual = worst_residual.max(terms.iter().sum::<f64>().abs());
            scale = scale.max(terms.iter().map(|x| x.abs()).sum());
        }
    }
    let bounds: Vec<String> = p
        .bounds
        .iter()
        .zip(r.get(&bnd))
        .map(|((n, _, _), x)| format!("{n} = {x}"))
        .collect();
    Ok(format!(
        "soak {seconds} s at h = {h} s: {n} steps in {:.1} s wall, slowest step {:.3} ms, all outputs finite; energy balance worst |residual| {worst_residual:.3e} J of {scale:.3e} J (relative {:.2e}); at the end {}",
        t0.elapsed().as_secs_f64(),
        slowest.as_secs_f64() * 1e3,
        worst_residual / scale.max(f64::MIN_POSITIVE),
        bounds.join(", ")
    ))
}

/// 8 threads running the same trajectory must agree bit for bit with a serial run.
pub fn threads<M: Model>(p: &'static Profile, n: u64, h: f64) -> Result<String, String> {
    let serial = trajectory::<M>(p, n, h, 50);
    let handles: Vec<_> = (0..8)
        .map(|_| std::thread::spawn(move || trajectory::<M>(p, n, h, 50)))
        .collect();
    for (i, hd) in handles.into_iter().enumerate() {
        let got = hd.join().map_err(|_| format!("thread {i} panicked"))?;
        if got != serial {
            return Err(format!("thread {i} differs from the serial run"));
        }
    }
    Ok(format!(
        "8 threads x {n} steps of {h} s: bit-identical to serial ({} values compared each)",
        serial.len()
    ))
}

/// Runs sequences `first..first + count` (seed = index, even: co-simulation, odd: model
/// exchange; of every four, two of any calls and two guided, mostly of calls the table
/// allows, [`Session::run_guided`]) of `standard` in this process; prints the tally of
/// [`EVENTS`] and one summary line.
pub fn child<M: Model>(first: u64, count: u64, len: usize, standard: Standard) -> i32 {
    let mut violations = 0;
    let (mut calls, mut slowest, mut slowest_op, mut over) =
        (0usize, Duration::ZERO, String::new(), 0u32);
    let mut events = [0u64; EVENTS.len()];
    for seed in first..first + count {
        let kind = if seed % 2 == 0 {
            Fmi2Type::CoSimulation
        } else {
            Fmi2Type::ModelExchange
        };
        let mut session = Session::<M>::with_standard(kind, standard);
        let result = if (seed / 2) % 2 == 0 {
            session.run(&sequence(seed, len))
        } else {
            session.run_guided(seed, len).1
        };
        match result {
            Ok(r) => {
                calls += r.calls;
                events.iter_mut().zip(r.events).for_each(|(a, b)| *a += b);
                if r.slowest > Duration::from_secs(1) {
                    over += 1;
                }
                if r.slowest > slowest {
                    slowest = r.slowest;
                    slowest_op = format!("seed {seed} {kind:?} {}", r.slowest_op);
                }
            }
            Err(v) => {
                violations += 1;
                println!("VIOLATION seed {seed} {kind:?}: {v:?}");
            }
        }
    }
    let counts: Vec<String> = events.iter().map(u64::to_string).collect();
    println!("EVENTS {}", counts.join(" "));
    println!(
        "BATCH calls {calls} over1s {over} violations {violations} slowest_us {} {slowest_op}",
        slowest.as_micros()
    );
    0
}

/// The parent of [`child`]: `sequences` sequences in batches, each batch a child process
/// (`exe child FIRST COUNT LEN` or `exe child3 ...` for FMI 3.0) with a wall-clock limit; a
/// child killed by a signal, or not done in time, is a crash.
pub fn parent(
    exe: &std::path::Path,
    sequences: u64,
    batch: u64,
    len: usize,
    standard: Standard,
) -> String {
    use std::process::{Command, Stdio};
    let (mut calls, mut over, mut violations, mut crashes, mut slowest, mut slowest_op) =
        (0u64, 0u64, 0u64, 0u64, 0u64, String::new());
    let mut events = [0u64; EVENTS.len()];
    let t0 = Instant::now();
    let mut first = 0;
    while first < sequences {
        let count = batch.min(sequences - first);
        let mut ch = Command::new(exe)
            .args([
                match standard {
                    Standard::Fmi2 => "child",
                    Standard::Fmi3 => "child3",
                },
                &first.to_string(),
                &count.to_string(),
                &len.to_string(),
            ])
            .stdout(Stdio::piped())
            .spawn()
            .expect("spawn a child");
        // Per-call limit 1 s: a batch may take at most 1 s per call plus slack.
        let limit = Duration::from_secs(10 + count * len as u64 / 50);
        let started = Instant::now();
        let status = loop {
            if let Some(s) = ch.try_wait().expect("wait") {
                break Some(s);
            }
            if started.elapsed() > limit {
                let _ = ch.kill();
                let _ = ch.wait();
                break None;
            }
            std::thread::sleep(Duration::from_millis(20));
        };
        let mut text = String::new();
        if let Some(mut o) = ch.stdout.take() {
            use std::io::Read;
            let _ = o.read_to_string(&mut text);
        }
        match status {
            Some(s) if s.success() => {}
            other => {
                crashes += 1;
                println!("CRASH batch {first}..{}: {other:?}", first + count);
            }
        }
        for line in text.lines() {
            if line.starts_with("VIOLATION") {
                println!("{line}");
            }
            if let Some(rest) = line.strip_prefix("EVENTS ") {
                for (e, n) in events.iter_mut().zip(rest.split_whitespace()) {
                    *e += n.parse::<u64>().unwrap_or(0);
                }
            }
            if let Some(rest) = line.strip_prefix("BATCH ") {
                let f: Vec<&str> = rest.split_whitespace().collect();
                calls += f[1].parse::<u64>().unwrap_or(0);
                over += f[3].parse::<u64>().unwrap_or(0);
                violations += f[5].parse::<u64>().unwrap_or(0);
                let us = f[7].parse::<u64>().unwrap_or(0);
                if us > slowest {
                    slowest = us;
                    slowest_op = f[8..].join(" ");
                }
            }
        }
        first += count;
    }
    // The FMI 3.0 calls' counters are not reported for an FMI 2.0 run (they stay 0 there).
    let seen: Vec<String> = EVENTS
        .iter()
        .zip(events)
        .filter(|(e, _)| standard == Standard::Fmi3 || !e.starts_with("fmi3"))
        .map(|(e, n)| format!("{e} {n}"))
        .collect();
    format!(
        "{} {sequences} sequences of {len} calls ({calls} calls) in {:.0} s: {crashes} crashes, {violations} table violations, {over} sequences with a call over 1 s; slowest call {:.1} ms ({slowest_op}); exercised: {}",
        match standard {
            Standard::Fmi2 => "FMI 2.0:",
            Standard::Fmi3 => "FMI 3.0:",
        },
        t0.elapsed().as_secs_f64(),
        slowest as f64 / 1e3,
        seen.join(", ")
    )
}

/// The command line of the per-FMU runner binaries:
/// `sequences N [LEN]`, `sequences3 N [LEN]` (FMI 3.0), `child FIRST COUNT LEN`,
/// `child3 FIRST COUNT LEN`, `soak SECONDS H`, `threads N H`, `worst`.
pub fn main_for<M: Model>(p: &'static Profile) -> i32 {
    let args: Vec<String> = std::env::args().collect();
    let num = |i: usize, d: f64| args.get(i).and_then(|s| s.parse::<f64>().ok()).unwrap_or(d);
    let name = M::MODEL_IDENTIFIER;
    match args.get(1).map(String::as_str) {
        Some(c @ ("child" | "child3")) => child::<M>(
            num(2, 0.0) as u64,
            num(3, 1.0) as u64,
            num(4, 40.0) as usize,
            if c == "child3" {
                Standard::Fmi3
            } else {
                Standard::Fmi2
            },
        ),
        Some(c @ ("sequences" | "sequences3")) => {
            let exe = std::env::current_exe().expect("own path");
            let standard = if c == "sequences3" {
                Standard::Fmi3
            } else {
                Standard::Fmi2
            };
            println!(
                "{name}: {}",
                parent(
                    &exe,
                    num(2, 100_000.0) as u64,
                    500,
                    num(3, 40.0) as usize,
                    standard
                )
            );
            0
        }
        Some("soak") => match soak::<M>(p, num(2, 3600.0), num(3, 1e-3)) {
            Ok(s) => {
                println!("{name}: {s}");
                0
            }
            Err(e) => {
                println!("{name}: SOAK FAILED: {e}");
                1
            }
        },
        Some("worst") => {
            println!("{name}: {}", worst::<M>(p));
            0
        }
        Some("threads") => match threads::<M>(p, num(2, 2000.0) as u64, num(3, 1e-3)) {
            Ok(s) => {
                println!("{name}: {s}");
                0
            }
            Err(e) => {
                println!("{name}: THREADS FAILED: {e}");
                1
            }
        },
        _ => {
            eprintln!(
                "usage: sequences N [LEN] | sequences3 N [LEN] | child FIRST COUNT LEN | child3 FIRST COUNT LEN | soak SECONDS H | threads N H | worst"
            );
            2
        }
    }
}
