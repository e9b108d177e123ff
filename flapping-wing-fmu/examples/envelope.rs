//! The doStep over the flight envelope (issue 28): at each point of a grid of flight speed,
//! wing chord and drive, what one 1 ms doStep does and how accurate it is. The instruction
//! counts come from `scripts/bench_envelope.sh`, which runs `envelope run I N` under
//! callgrind (the difference of N = 1200 and N = 200 doSteps, as scripts/bench.sh does);
//! this program prints the rest:
//!
//!   cargo run --release -p flapping-wing-fmu --example envelope -- table
//!   cargo run --release -p flapping-wing-fmu --example envelope -- run I N [TOL]
//!   cargo run --release -p flapping-wing-fmu --example envelope -- values
//!   cargo run --release -p flapping-wing-fmu --example envelope -- errors [TOL]
//!
//! `table`, per point, over doSteps 200 to 1200 of 1 ms from the default start (the located
//! steps' counters, `stepping::COUNTS`): evaluations (all; in the integrator's stages and
//! stall-state queries; locating switches on the dense output), accepted and rejected steps
//! and located stall switches per doStep; and after 1 s the errors of crankAngle, lift and
//! crankWork against the same run at tolerance 1e-12 (at prescribed speed the crank angle
//! and so lift are exact: crankWork, from the revolution table, carries the error).
//! `values` prints the three after 1 s to 17 digits at the default tolerance and at 1e-11,
//! 1e-12 and 1e-13 (to compare two builds against the same tight runs); `errors` the largest
//! and RMS errors of crankAngle and lift over the 1000 doSteps of the first second (at the
//! default tolerance, or at TOL) against the run at 1e-13 (one sample at 1 s is a noisy
//! measure of a switching trajectory).

use flapping_wing_fmu::stepping::{Counts, COUNTS};
use flapping_wing_fmu::VehicleFmu;
use fmi_export::instance::{Instance, Quiet};

/// One operating point: the parameters set in Initialization Mode.
struct Point {
    /// wingChord [m].
    chord: f64,
    /// flightSpeed [m/s].
    speed: f64,
    /// prescribedSpeed with this flappingFrequency [Hz]; `None`: torque-driven at the
    /// default crankTorque.
    prescribed: Option<f64>,
}

const fn torque(chord: f64, speed: f64) -> Point {
    Point {
        chord,
        speed,
        prescribed: None,
    }
}

const fn prescribed(chord: f64, speed: f64, hz: f64) -> Point {
    Point {
        chord,
        speed,
        prescribed: Some(hz),
    }
}

/// The grid: the defaults first (chord 0.16356 m, 5 m/s: the paper's cruise), flight speed
/// from near hover to beyond cruise, the chords a designer sweeps, and the prescribed drive at
/// three flapping frequencies.
const GRID: [Point; 16] = [
    torque(0.16356, 5.0),
    torque(0.16356, 0.1),
    torque(0.16356, 0.5),
    torque(0.16356, 2.0),
    torque(0.16356, 8.0),
    torque(0.12, 5.0),
    torque(0.10, 3.0),
    torque(0.07, 3.0),
    torque(0.05, 4.0),
    torque(0.05, 8.0),
    prescribed(0.16356, 5.0, 3.5),
    prescribed(0.16356, 0.5, 3.5),
    prescribed(0.16356, 5.0, 2.0),
    prescribed(0.16356, 5.0, 6.0),
    prescribed(0.07, 3.0, 3.5),
    prescribed(0.05, 8.0, 6.0),
];

const VR_FREQUENCY: u32 = 0;
const VR_CHORD: u32 = 12;
const VR_SPEED: u32 = 13;
const VR_PRESCRIBED: u32 = 200;
const VR_CRANK_ANGLE: u32 = 50;
const VR_LIFT: u32 = 59;
const VR_CRANK_WORK: u32 = 74;

/// An initialised instance at `p` with the host tolerance `tolerance`.
fn instance(p: &Point, tolerance: Option<f64>) -> Result<Instance<VehicleFmu>, String> {
    let mut i = Instance::<VehicleFmu>::new("envelope", Box::new(Quiet), false);
    let e = |e: fmi_export::instance::Failure| e.message;
    i.setup_experiment(tolerance, 0.0, None).map_err(e)?;
    i.enter_initialization_mode().map_err(e)?;
    i.set_real(&[VR_CHORD, VR_SPEED], &[p.chord, p.speed])
        .map_err(e)?;
    if let Some(hz) = p.prescribed {
        i.set_boolean(&[VR_PRESCRIBED], &[true]).map_err(e)?;
        i.set_real(&[VR_FREQUENCY], &[hz]).map_err(e)?;
    }
    i.exit_initialization_mode().map_err(e)?;
    Ok(i)
}

/// `n` doSteps of 1 ms from `k0` ms.
fn steps(i: &mut Instance<VehicleFmu>, k0: usize, n: usize) -> Result<(), String> {
    for k in k0..k0 + n {
        i.do_step(k as f64 * 1e-3, 1e-3).map_err(|e| e.message)?;
    }
    Ok(())
}

/// crankAngle [rad], lift [N] and crankWork [J] after 1 s.
fn after_one_second(p: &Point, tolerance: Option<f64>) -> Result<[f64; 3], String> {
    let mut i = instance(p, tolerance)?;
    steps(&mut i, 0, 1000)?;
    let mut out = [0.0; 3];
    i.get_real(&[VR_CRANK_ANGLE, VR_LIFT, VR_CRANK_WORK], &mut out)
        .map_err(|e| e.message)?;
    Ok(out)
}

fn describe(p: &Point) -> String {
    match p.prescribed {
        None => format!("{} | {} | torque", p.chord, p.speed),
        Some(hz) => format!("{} | {} | prescribed {hz} Hz", p.chord, p.speed),
    }
}

fn table() -> Result<(), String> {
    println!(
        "| # | wingChord [m] | flightSpeed [m/s] | drive | evaluations | in stages | locating | \
         accepted | rejected | switches | crankAngle error [rad] | lift error [N] | \
         crankWork error [J] |"
    );
    println!("|---|---|---|---|---|---|---|---|---|---|---|---|---|");
    for (n, p) in GRID.iter().enumerate() {
        let mut i = instance(p, None)?;
        steps(&mut i, 0, 200)?;
        COUNTS.set(Counts::ZERO);
        steps(&mut i, 200, 1000)?;
        let c = COUNTS.get();
        // At prescribed speed the counters are the revolution table's (steps and
        // evaluations that extended it).
        let per = |x: u64| x as f64 / c.do_steps.max(1) as f64;
        let got = after_one_second(p, None)?;
        let tight = after_one_second(p, Some(1e-12))?;
        println!(
            "| {n} | {} | {:.2} | {:.2} | {:.2} | {:.3} | {:.3} | {:.3} | {:.1e} | {:.1e} | {:.1e} |",
            describe(p),
            per(c.evaluations),
            per(c.evaluations - c.locating),
            per(c.locating),
            per(c.accepted),
            per(c.rejected),
            per(c.switches),
            (got[0] - tight[0]).abs(),
            (got[1] - tight[1]).abs(),
            (got[2] - tight[2]).abs(),
        );
    }
    Ok(())
}

/// Per point, crankAngle, lift and crankWork after 1 s to 17 digits at the default tolerance
/// and at 1e-11, 1e-12 and 1e-13: to compare two builds' errors against the same tight runs.
fn values() -> Result<(), String> {
    for (n, p) in GRID.iter().enumerate() {
        for tol in [None, Some(1e-11), Some(1e-12), Some(1e-13)] {
            let [a, l, w] = after_one_second(p, tol)?;
            let tol = tol.map_or("default".to_string(), |t| format!("{t:e}"));
            println!("{n} {tol} {a:.17e} {l:.17e} {w:.17e}");
        }
    }
    Ok(())
}

/// Per point, the largest error of crankAngle [rad] and of lift [N] at the 1000 doSteps of
/// the first second at the host tolerance `tolerance` (None: the default) against the same
/// run at tolerance 1e-13, and the RMS of each.
fn errors(tolerance: Option<f64>) -> Result<(), String> {
    println!("| # | max crankAngle error [rad] | RMS crankAngle error [rad] | max lift error [N] | RMS lift error [N] |");
    println!("|---|---|---|---|---|");
    for (n, p) in GRID
        .iter()
        .enumerate()
        .filter(|(_, p)| p.prescribed.is_none())
    {
        let (mut a, mut b) = (instance(p, tolerance)?, instance(p, Some(1e-13))?);
        let (mut max, mut sum) = ([0.0f64; 2], [0.0f64; 2]);
        for k in 0..1000 {
            let mut v = [[0.0; 2]; 2];
            for (i, out) in [&mut a, &mut b].into_iter().zip(v.iter_mut()) {
                i.do_step(k as f64 * 1e-3, 1e-3).map_err(|e| e.message)?;
                i.get_real(&[VR_CRANK_ANGLE, VR_LIFT], out)
                    .map_err(|e| e.message)?;
            }
            for j in 0..2 {
                let e = (v[0][j] - v[1][j]).abs();
                max[j] = max[j].max(e);
                sum[j] += e * e;
            }
        }
        let rms = sum.map(|s| libm::sqrt(s / 1000.0));
        println!(
            "| {n} | {:.1e} | {:.1e} | {:.1e} | {:.1e} |",
            max[0], rms[0], max[1], rms[1]
        );
    }
    Ok(())
}

fn main() -> std::process::ExitCode {
    let args: Vec<String> = std::env::args().skip(1).collect();
    let result = match args.iter().map(String::as_str).collect::<Vec<_>>()[..] {
        ["table"] => table(),
        ["values"] => values(),
        ["errors"] => errors(None),
        ["errors", tol] => tol
            .parse::<f64>()
            .map_err(|_| "TOL: a tolerance".to_string())
            .and_then(|t| errors(Some(t))),
        ["points"] => {
            println!("{}", GRID.len());
            Ok(())
        }
        ["run", i, n] | ["run", i, n, _] => (|| {
            let p = i
                .parse::<usize>()
                .ok()
                .and_then(|i| GRID.get(i))
                .ok_or("no such point")?;
            let n: usize = n.parse().map_err(|_| "N: a number of doSteps")?;
            let tolerance = match args.get(3) {
                Some(t) => Some(t.parse::<f64>().map_err(|_| "TOL: a tolerance")?),
                None => None,
            };
            let mut inst = instance(p, tolerance)?;
            steps(&mut inst, 0, n)
        })(),
        _ => Err("usage: envelope table | values | errors [TOL] | points | run I N [TOL]".into()),
    };
    match result {
        Ok(()) => std::process::ExitCode::SUCCESS,
        Err(e) => {
            eprintln!("envelope: {e}");
            std::process::ExitCode::FAILURE
        }
    }
}
