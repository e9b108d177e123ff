"""FlappingWing vs DcMotorDrive through fmpy's simulate_fmu (issue 8): 10 s at 1 ms,
tolerance unset, co-simulation, inputs at their start values. Runs PAIRS interleaved pairs
and prints the median of the per-pair time ratios (a shared, noisy machine moves both
members of a pair alike).

    .venv/bin/python scripts/bench_fmpy.py [pairs]   (FMU_DIR=... for other builds)
"""
import os
import statistics
import sys
import time
from pathlib import Path

from fmpy import extract, simulate_fmu

ROOT = Path(__file__).resolve().parent.parent
FMU_DIR = Path(os.environ.get("FMU_DIR", ROOT / "target" / "fmu"))
FMUS = {name: str(FMU_DIR / f"{name}.fmu") for name in ("FlappingWing", "DcMotorDrive")}


def run(unzipped, fmu):
    t = time.perf_counter()
    simulate_fmu(unzipped, fmi_type="CoSimulation", stop_time=10.0, output_interval=1e-3)
    return time.perf_counter() - t


def main():
    pairs = int(sys.argv[1]) if len(sys.argv) > 1 else 5
    dirs = {name: extract(fmu) for name, fmu in FMUS.items()}
    ratios, times = [], {name: [] for name in FMUS}
    for _ in range(pairs):
        t = {name: run(dirs[name], FMUS[name]) for name in FMUS}
        for name in FMUS:
            times[name].append(t[name])
        ratios.append(t["FlappingWing"] / t["DcMotorDrive"])
    for name in FMUS:
        print(f"{name}: median {1e6 * statistics.median(times[name]) / 10000:.1f} us per step")
    print(f"FlappingWing / DcMotorDrive: median ratio {statistics.median(ratios):.2f} over {pairs} interleaved pairs")


if __name__ == "__main__":
    main()
