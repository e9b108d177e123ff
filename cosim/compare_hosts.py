"""The SSP package in the fmpy master (Jacobi and Gauss-Seidel), libcosim and ecos, compared on
the final crank angle, crank speed, settled flapping frequency and battery energy, and sample by
sample against the fmpy Jacobi master (the hosts' scheme):

    python -m cosim.compare_hosts [--t-end 5] [--out out/cosim/hosts.json]

It runs the same comparison a second time on a copy of the package whose driveInertia is the
decimal 1.07325e-4 that the hand-kept OSP file had, one ulp above the drive's N^2 J_rotor =
1.0732499999999999e-4 that the package carries: the hosts follow the fmpy master with the same
value bit for bit, and the one ulp moves the final crank speed by the amount reported.
"""

from __future__ import annotations

import argparse
import json
import tempfile
from pathlib import Path

import numpy as np

from . import common, ecos_run, fmpy_master, libcosim_run, ssp

STATES = ["vehicle.crankAngle", "vehicle.crankSpeed", "motor.batteryEnergy", "motor.stateOfCharge"]


def summary(table: dict) -> dict:
    a = common.analyse(table, min(common.WINDOW, float(table["time"][-1])))
    return {
        "crank_angle_rad": float(table["vehicle.crankAngle"][-1]),
        "crank_speed_rad_s": float(table["vehicle.crankSpeed"][-1]),
        "frequency_Hz": float(a["settled"]["frequency_Hz"]),
        "battery_energy_J": a["energy"]["battery_energy_J"],
    }


def difference(a: dict, b: dict) -> dict:
    """Per column of both: max |a - b| relative to the column's peak, and the first differing sample."""
    out = {}
    for k in a:
        if k == "time" or k not in b:
            continue
        d = np.abs(a[k] - b[k])
        nz = np.nonzero(d)[0]
        peak = float(np.abs(a[k]).max()) or 1.0
        out[k] = {"max_relative_to_peak": float(d.max()) / peak, "first_differing_sample": int(nz[0]) if len(nz) else None}
    return out


def compare(path: Path, t_end: float | None) -> dict:
    runs = {
        "fmpy_jacobi": fmpy_master.run(path, "jacobi", t_end)[0],
        "fmpy_gauss_seidel": fmpy_master.run(path, "gauss-seidel", t_end)[0],
        "libcosim": libcosim_run.run(path, t_end)[0],
        "ecos": ecos_run.run(path, t_end)[0],
    }
    ref = runs["fmpy_jacobi"]
    out = {"system": str(path), "drive_inertia": ssp.read(path).parameters()[("vehicle", "driveInertia")], "runs": {}}
    for name, table in runs.items():
        diff = difference(ref, table)
        out["runs"][name] = {
            "final": summary(table),
            "identical_to_fmpy_jacobi": [k for k, v in diff.items() if v["first_differing_sample"] is None],
            "differing_from_fmpy_jacobi": {k: v for k, v in diff.items() if v["first_differing_sample"] is not None},
        }
    return out, runs


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ssp", type=Path, default=ssp.SSP)
    ap.add_argument("--t-end", type=float)
    ap.add_argument("--out", type=Path, default=common.ROOT / "out" / "cosim" / "hosts.json")
    a = ap.parse_args(argv)
    result, runs = compare(a.ssp, a.t_end)
    with tempfile.TemporaryDirectory() as d:
        variant = ssp.with_start_values(a.ssp, {"vehicle.driveInertia": 1.07325e-4}, Path(d) / "decimal_inertia.ssp")
        ulp, ulp_runs = compare(variant, a.t_end)
    ulp["against_the_package"] = {
        k: {"final_crank_speed_relative": ulp_runs[k]["vehicle.crankSpeed"][-1] / runs[k]["vehicle.crankSpeed"][-1] - 1}
        for k in runs
    }
    out = {"package": result, "decimal_inertia_1.07325e-4": ulp}
    a.out.parent.mkdir(parents=True, exist_ok=True)
    a.out.write_text(json.dumps(out, indent=2) + "\n")
    for label, r in out.items():
        print(f"{label}: driveInertia = {r['drive_inertia']!r}")
        print(f"  {'run':18s} {'crank angle':>20s} {'crank speed':>20s} {'frequency':>18s} {'battery energy':>20s}  identical to fmpy Jacobi")
        for name, v in r["runs"].items():
            f = v["final"]
            same = "all columns" if not v["differing_from_fmpy_jacobi"] else f"{len(v['identical_to_fmpy_jacobi'])} of {len(v['identical_to_fmpy_jacobi']) + len(v['differing_from_fmpy_jacobi'])} columns"
            print(f"  {name:18s} {f['crank_angle_rad']!r:>20} {f['crank_speed_rad_s']!r:>20} {f['frequency_Hz']!r:>18} {f['battery_energy_J']!r:>20}  {same}")
    for k, v in out["decimal_inertia_1.07325e-4"]["against_the_package"].items():
        print(f"one ulp of driveInertia, {k}: final crank speed moves by {v['final_crank_speed_relative']:.3g} relative")
    print(f"wrote {a.out}")


if __name__ == "__main__":
    main()
