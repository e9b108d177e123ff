"""Throughput of flapping-campaign: runs per second of a campaign with 1 and 2 local Dask
workers, and the overhead per task against a bare loop of the same co-simulations through the
fmpy master in one process (no Dask, no metrics, no files). The campaign times run from the
start of the cluster to the last result (Parquet and report excluded); the overhead per task
excludes the cluster's start, which is printed on its own:

    python -m cosim.bench_campaign [SPEC.toml] [--stop-time 1.0] [--out out/bench_campaign]

The machine is shared: compare the ratios printed, measured in the same invocation, rather than
the absolute times. With 2 workers the speed-up is bounded by the cores free at the time.
"""

from __future__ import annotations

import argparse
import json
import os
import re
import shutil
import time
from pathlib import Path

from . import campaign, common, fmpy_master

EXAMPLE = Path(__file__).resolve().parent / "examples" / "campaign.toml"


def with_stop_time(text: str, stop: float) -> str:
    text = re.sub(r"(?m)^stop_time\s*=.*$", f"stop_time = {stop!r}", text)
    return re.sub(r"(?m)^window\s*=.*$", f"window = {min(1.0, stop)!r}", text)


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("spec", type=Path, nargs="?", default=EXAMPLE)
    ap.add_argument("--stop-time", type=float, default=1.0, help="simulated time per run [s] (default 1.0)")
    ap.add_argument("--out", type=Path, default=common.ROOT / "out" / "bench_campaign")
    a = ap.parse_args(argv)
    if a.out.exists():
        shutil.rmtree(a.out)
    a.out.mkdir(parents=True)
    spec_file = a.out / "spec.toml"
    spec_file.write_text(with_stop_time(a.spec.read_text(), a.stop_time))
    spec = campaign.parse_spec(spec_file.read_text())
    design = spec.design()

    # Bare fmpy loop: the same runs, one process, nothing but the master.
    fmpy_master.run(spec.system_path, spec.scheme, spec.step * 10, spec.step, design[0])  # warm caches
    t0 = time.perf_counter()
    for params in design:
        try:
            fmpy_master.run(spec.system_path, spec.scheme, spec.stop_time, spec.step, params)
        except Exception:  # noqa: BLE001 - a failing run costs what it costs
            pass
    bare = time.perf_counter() - t0

    results = {"runs": len(design), "stop_time_s": spec.stop_time, "cpus": os.cpu_count(),
               "bare_fmpy_loop": {"wall_s": bare, "runs_per_s": len(design) / bare}}
    for label, kw in (("serial", {"serial": True}), ("dask_1_worker", {"workers": 1}), ("dask_2_workers", {"workers": 2})):
        out = a.out / label
        t0 = time.perf_counter()
        s = campaign.run_campaign(spec_file, out, progress=False, **kw)
        total = time.perf_counter() - t0
        wall = s["wall_s"]  # the tasks, from the cluster's start to the last result (no report)
        tasks = wall - s["cluster_start_s"]
        results[label] = {"wall_s": wall, "cluster_start_s": s["cluster_start_s"], "tasks_wall_s": tasks,
                          "wall_with_parquet_and_report_s": total, "runs_per_s": len(design) / wall,
                          "runs_per_s_after_start": len(design) / tasks,
                          "overhead_per_task_s": (tasks - bare) / len(design), "mean_task_wall_s": s["mean_task_wall_s"]}
    b = results["bare_fmpy_loop"]["runs_per_s"]
    for label in ("serial", "dask_1_worker", "dask_2_workers"):
        results[label]["throughput_vs_bare"] = results[label]["runs_per_s"] / b
    (a.out / "bench.json").write_text(json.dumps(results, indent=2) + "\n")
    print(f"{len(design)} runs of {spec.stop_time} s each, {os.cpu_count()} CPUs")
    print(f"{'':16s} {'wall [s]':>9s} {'start [s]':>9s} {'runs/s':>8s} {'vs bare':>8s} {'runs/s after start':>19s} {'overhead/task [s]':>18s}")
    print(f"{'bare fmpy loop':16s} {bare:9.2f} {0.0:9.2f} {b:8.3f} {1.0:8.2f} {b:19.3f} {'-':>18s}")
    for label in ("serial", "dask_1_worker", "dask_2_workers"):
        r = results[label]
        print(f"{label:16s} {r['wall_s']:9.2f} {r['cluster_start_s']:9.2f} {r['runs_per_s']:8.3f} {r['throughput_vs_bare']:8.2f} "
              f"{r['runs_per_s_after_start']:19.3f} {r['overhead_per_task_s']:18.3f}")
    print(f"wrote {a.out / 'bench.json'}")


if __name__ == "__main__":
    main()
