"""The system's speed, measured in one invocation (docs/performance.md, "System speed"):

1. per-step cost of each master and host on one coupled run of the SSP package (1.5 s of
   1 ms steps, Jacobi, from rest): the fmpy master, the compiled master (cosim-master),
   libcosim and ecos (when installed); the median of --repeat runs, wall and CPU; and the
   same for both masters at one point of the flight envelope far from cruise (FAR_POINT);
2. `flapping-campaign --serial` as a command, for each master: the marginal cost of one run
   and the fixed cost (start to first task, Parquet, report), from two campaign sizes
   (wall = fixed + runs x marginal), and the fixed cost of a campaign of 2-step runs;
3. a local Dask cluster of 1 and of 2 workers on the compiled master: runs per second once
   each worker has run a first task (imports, the package), and their ratio.

    python -m cosim.bench_campaign [--repeat 3] [--stop-time 1.5] [--dask-runs 144] [--out out/bench_campaign]

The load average is printed before and after: on a shared machine compare the ratios of one
invocation rather than absolute times, and say how idle the machine was.
"""

from __future__ import annotations

import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import time
from pathlib import Path

from . import campaign, common, fmpy_master, native, ssp

SPEC = """[system]
ssp = "target/ssp/FlappingVehicle.ssp"
[experiment]
stop_time = {stop!r}
step = 1e-3
scheme = "jacobi"
window = {window!r}
[parameters]
"motor.throttle" = {{ linspace = [0.75, 0.9, {n1}] }}
"vehicle.twistRate" = {{ linspace = [0.6, 1.2, {n2}] }}
"""


def spec_text(stop: float, n1: int, n2: int) -> str:
    return SPEC.format(stop=stop, window=min(1.0, stop), n1=n1, n2=n2)


def load() -> str:
    return "load average " + " ".join(f"{x:.2f}" for x in os.getloadavg())


def children_cpu() -> float:
    r = resource.getrusage(resource.RUSAGE_CHILDREN)
    return r.ru_utime + r.ru_stime


# One point of the flight envelope far from cruise (docs/performance.md, "Over the flight
# envelope": the vehicle's most expensive doStep, chord 0.05 m at 4 m/s, costs 4.2x the
# defaults' torque-driven), so that the system's speed is not measured at its cheapest point.
FAR_POINT = {"vehicle.wingChord": 0.05, "vehicle.flightSpeed": 4.0}


def per_step(stop: float, repeat: int, extra: dict | None = None, hosts: bool = True) -> dict:
    """Per-step wall [us] of each master's loop and per-run wall and CPU [ms], medians, at
    throttle 0.85 and the parameters `extra`; `hosts`: libcosim and ecos too (they run the
    package as it is, so only without `extra`)."""
    system = ssp.read(ssp.SSP)
    n = int(round(stop / system.step))
    params = {"motor.throttle": 0.85, **(extra or {})}
    out = {}

    loops, walls, cpus = [], [], []
    fmpy_master.run(system, "jacobi", 0.01, system.step, params)  # warm caches
    for _ in range(repeat):
        c0, t0 = time.process_time(), time.perf_counter()
        _, info = fmpy_master.run(system, "jacobi", stop, system.step, params)
        walls.append(time.perf_counter() - t0)
        cpus.append(time.process_time() - c0)
        loops.append(info["wall_time_loop_s"])
    out["fmpy master"] = {"loop_us_per_step": 1e6 * statistics.median(loops) / n,
                          "run_ms": 1e3 * statistics.median(walls), "run_cpu_ms": 1e3 * statistics.median(cpus)}

    job = native.job(system, stop, system.step, "jacobi", min(1.0, stop), "motor.driveCutOff")
    reqs = native.runs(system, job, [(i, params) for i in range(repeat + 1)])
    c0, t0 = children_cpu(), time.perf_counter()
    res = native.run_chunk(job, reqs)
    chunk_wall, chunk_cpu = time.perf_counter() - t0, children_cpu() - c0
    assert all(r["status"] == "ok" for r in res), [r["error"] for r in res]
    res = res[1:]  # the first run of a process also loads the libraries
    out["FMUs' doSteps"] = {"loop_us_per_step": 1e6 * statistics.median(sum(r["do_step_s"]) for r in res) / n,
                            "components_us_per_step": [1e6 * statistics.median(r["do_step_s"][c] for r in res) / n
                                                       for c in range(len(res[0]["do_step_s"]))],
                            "run_ms": 1e3 * statistics.median(sum(r["do_step_s"]) for r in res)}
    out["cosim-master"] = {"loop_us_per_step": 1e6 * statistics.median(r["loop_s"] for r in res) / n,
                           "run_ms": 1e3 * statistics.median(r["wall_s"] for r in res),
                           "run_cpu_ms": 1e3 * chunk_cpu / (repeat + 1),
                           "chunk_process_ms": 1e3 * (chunk_wall - sum(r["wall_s"] for r in res) - res[0]["wall_s"])}

    for name, module in (("libcosim", "libcosim_run"), ("ecos", "ecos_run")) if hosts else ():
        try:
            mod = __import__(f"cosim.{module}", fromlist=["run"])
            mod.run(ssp.SSP, 0.01)
        except Exception as e:  # noqa: BLE001 - a host not installed is reported, not fatal
            out[name] = {"error": f"{type(e).__name__}: {e}"}
            continue
        loops, walls = [], []
        for _ in range(repeat):
            t0 = time.perf_counter()
            _, info = mod.run(ssp.SSP, stop)
            walls.append(time.perf_counter() - t0)
            loops.append(info["wall_time_loop_s"])
        out[name] = {"loop_us_per_step": 1e6 * statistics.median(loops) / n, "run_ms": 1e3 * statistics.median(walls)}
    return out


def command(spec: Path, out: Path, *args: str) -> tuple[float, float]:
    """Wall and CPU time [s] of one `flapping-campaign` command (its master processes
    included), from start to exit."""
    exe = Path(sys.executable).parent / "flapping-campaign"
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "cosim.campaign"]
    if out.exists():
        shutil.rmtree(out)
    c0, t0 = children_cpu(), time.perf_counter()
    subprocess.run(cmd + [str(spec), "--out", str(out), "--no-progress", *args], check=True, stdout=subprocess.DEVNULL)
    return time.perf_counter() - t0, children_cpu() - c0


def serial(work: Path, stop: float, repeat: int) -> dict:
    """Marginal and fixed cost of `flapping-campaign --serial` per master, medians of `repeat`."""
    sizes = {"fmpy": ((2, 2), (4, 4)), "native": ((2, 2), (6, 6))}
    out = {}
    for master, ((a1, a2), (b1, b2)) in sizes.items():
        small, large, tiny = work / f"{master}_small.toml", work / f"{master}_large.toml", work / f"{master}_tiny.toml"
        small.write_text(spec_text(stop, a1, a2))
        large.write_text(spec_text(stop, b1, b2))
        tiny.write_text(spec_text(0.002, b1, b2))
        ts, tl, tt, cs, cl = [], [], [], [], []
        for _ in range(repeat):
            for times, cpus, spec in ((ts, cs, small), (tl, cl, large), (tt, None, tiny)):
                wall, cpu = command(spec, work / "o", "--serial", "--master", master)
                times.append(wall)
                if cpus is not None:
                    cpus.append(cpu)
        ns, nl = a1 * a2, b1 * b2
        s, lg = statistics.median(ts), statistics.median(tl)
        marginal = (lg - s) / (nl - ns)
        marginal_cpu = (statistics.median(cl) - statistics.median(cs)) / (nl - ns)
        out[master] = {"runs": [ns, nl], "wall_s": [s, lg], "marginal_ms": 1e3 * marginal, "fixed_s": s - ns * marginal,
                       "marginal_cpu_ms": 1e3 * marginal_cpu, "fixed_2_step_runs_s": statistics.median(tt),
                       "walls_s": {"small": ts, "large": tl, "tiny": tt}, "cpus_s": {"small": cs, "large": cl}}
    out["marginal_native_over_fmpy"] = out["native"]["marginal_ms"] / out["fmpy"]["marginal_ms"]
    out["marginal_cpu_native_over_fmpy"] = out["native"]["marginal_cpu_ms"] / out["fmpy"]["marginal_cpu_ms"]
    return out


def dask(work: Path, stop: float, runs: int) -> dict:
    """Runs per second of a campaign on a local cluster of 1 and of 2 workers, after the
    cluster's start and after each worker ran a first task (its imports, the package)."""
    from dask.distributed import LocalCluster

    n1 = max(1, int(round(runs ** 0.5)))
    spec, warm = work / "dask.toml", work / "dask_warm.toml"
    spec.write_text(spec_text(stop, n1, max(1, runs // n1)))
    warm.write_text(spec_text(0.002, 2, 2))
    out = {}
    for workers in (1, 2):
        t0 = time.perf_counter()
        cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True, dashboard_address=None,
                               silence_logs=40)
        try:
            start = time.perf_counter() - t0
            for name, path, chunk in (("warm", warm, 1), ("timed", spec, None)):
                d = work / f"dask_{workers}_{name}"
                if d.exists():
                    shutil.rmtree(d)
                s = campaign.run_campaign(path, d, scheduler=cluster.scheduler_address, progress=False, chunk=chunk)
            tasks = s["wall_s"] - s["cluster_start_s"]
        finally:
            cluster.close()
        out[f"{workers}_worker"] = {"runs": s["computed"], "cluster_start_s": start, "tasks_wall_s": tasks,
                                    "runs_per_s": s["computed"] / tasks}
    out["speedup_2_over_1"] = out["2_worker"]["runs_per_s"] / out["1_worker"]["runs_per_s"]
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeat", type=int, default=3)
    ap.add_argument("--stop-time", type=float, default=1.5, help="simulated time per run [s] (default 1.5)")
    ap.add_argument("--dask-runs", type=int, default=144)
    ap.add_argument("--out", type=Path, default=common.ROOT / "out" / "bench_campaign")
    a = ap.parse_args(argv)
    native.binary()
    a.out.mkdir(parents=True, exist_ok=True)
    results = {"cpus": os.cpu_count(), "stop_time_s": a.stop_time, "load_before": load()}
    print(f"{os.cpu_count()} CPUs, {results['load_before']}", flush=True)

    results["per_step"] = steps = per_step(a.stop_time, a.repeat)
    print(f"\none coupled run of {a.stop_time} s (1 ms steps, Jacobi), median of {a.repeat}:")
    print(f"{'':14s} {'loop [us/step]':>14s} {'run [ms]':>9s} {'run CPU [ms]':>13s}")
    for name, r in steps.items():
        if "error" in r:
            print(f"{name:14s} not run: {r['error']}")
        else:
            cpu = f"{r['run_cpu_ms']:13.1f}" if "run_cpu_ms" in r else f"{'-':>13s}"
            print(f"{name:14s} {r['loop_us_per_step']:14.1f} {r['run_ms']:9.1f} {cpu}")
    f, c = steps["fmpy master"], steps["cosim-master"]
    print(f"cosim-master / fmpy master per run: wall {c['run_ms'] / f['run_ms']:.3f} (1/{f['run_ms'] / c['run_ms']:.1f}), "
          f"CPU {c['run_cpu_ms'] / f['run_cpu_ms']:.3f} (1/{f['run_cpu_ms'] / c['run_cpu_ms']:.1f})", flush=True)

    results["far_point"] = {"parameters": FAR_POINT}
    results["far_point"]["per_step"] = far = per_step(a.stop_time, a.repeat, FAR_POINT, hosts=False)
    print(f"\nthe same run far from cruise ({', '.join(f'{k} = {v}' for k, v in FAR_POINT.items())}), median of {a.repeat}:")
    print(f"{'':14s} {'loop [us/step]':>14s} {'run [ms]':>9s} {'x cruise':>9s}")
    for name, r in far.items():
        ratio = r["loop_us_per_step"] / steps[name]["loop_us_per_step"]
        print(f"{name:14s} {r['loop_us_per_step']:14.1f} {r['run_ms']:9.1f} {ratio:9.2f}")
    results["far_point"]["loop_over_cruise"] = {k: far[k]["loop_us_per_step"] / steps[k]["loop_us_per_step"] for k in far}
    print(flush=True)

    results["serial"] = ser = serial(a.out, a.stop_time, a.repeat)
    print(f"\nflapping-campaign --serial (the command, start to exit), median of {a.repeat}:")
    print(f"{'master':8s} {'runs':>7s} {'wall [s]':>13s} {'marginal [ms/run]':>18s} {'CPU [ms/run]':>13s} {'fixed [s]':>10s} "
          f"{'fixed, 2-step runs [s]':>23s}")
    for m in ("fmpy", "native"):
        r = ser[m]
        print(f"{m:8s} {r['runs'][0]:>3d},{r['runs'][1]:<3d} {r['wall_s'][0]:6.2f},{r['wall_s'][1]:<6.2f} "
              f"{r['marginal_ms']:18.1f} {r['marginal_cpu_ms']:13.1f} {r['fixed_s']:10.2f} {r['fixed_2_step_runs_s']:23.2f}")
    print(f"marginal native / fmpy: wall {ser['marginal_native_over_fmpy']:.3f} (1/{1 / ser['marginal_native_over_fmpy']:.1f}), "
          f"CPU {ser['marginal_cpu_native_over_fmpy']:.3f} (1/{1 / ser['marginal_cpu_native_over_fmpy']:.1f})", flush=True)

    if a.dask_runs > 0:
        results["dask"] = dk = dask(a.out, a.stop_time, a.dask_runs)
        print(f"\nlocal Dask cluster, compiled master, {dk['1_worker']['runs']} runs, after each worker's first task:")
        for k in ("1_worker", "2_worker"):
            r = dk[k]
            print(f"{k:9s} start {r['cluster_start_s']:5.2f} s, tasks {r['tasks_wall_s']:6.2f} s, {r['runs_per_s']:7.2f} runs/s")
        print(f"2 workers / 1 worker: {dk['speedup_2_over_1']:.2f}x")
    results["load_after"] = load()
    print(f"\n{results['load_after']}")
    (a.out / "bench.json").write_text(json.dumps(results, indent=2) + "\n")
    print(f"wrote {a.out / 'bench.json'}")


if __name__ == "__main__":
    main()
