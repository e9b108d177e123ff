"""What the SSP-host runners (`libcosim_run`, `ecos_run`) share: the run record and the command
line that runs the package, analyses it and writes `<out>/<name>.csv`, `.json` and `.png`."""

from __future__ import annotations

import argparse
import importlib.metadata
import json
import time
from pathlib import Path
from typing import Callable

from . import common, ssp


def run_info(master: str, package: str, scheme: str, path, h: float, t_end: float, system,
             loop_wall: float, wall0: float) -> dict:
    """The run record of one host run: master and its Python package's version, scheme, start
    values by `component.variable`, step, stop time and wall times [s]."""
    return {
        "master": f"{master} ({package} {importlib.metadata.version(package)})",
        "scheme": scheme,
        "system": str(path),
        "step_s": h,
        "t_end_s": t_end,
        "start_values": {f"{a}.{b}": v for (a, b), v in system.parameters().items()},
        "wall_time_loop_s": loop_wall,
        "wall_time_total_s": time.perf_counter() - wall0,
    }


def main(argv, doc: str, run: Callable, name: str, title: str) -> None:
    """Runs `run(ssp, t_end) -> (table, info)` from the command line and writes the results;
    `title` is formatted with the step `h` [s] for the plot."""
    ap = argparse.ArgumentParser(description=doc, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ssp", type=Path, default=ssp.SSP)
    ap.add_argument("--t-end", type=float, help="default: the package's stop time")
    ap.add_argument("--window", type=float, default=common.WINDOW)
    ap.add_argument("--steady-json", type=Path, help="`flapping-design drive` JSON for the plot's f*")
    ap.add_argument("--out", type=Path, default=common.ROOT / "out" / "cosim")
    a = ap.parse_args(argv)
    table, info = run(a.ssp, a.t_end)
    result = {"run": info, **common.analyse(table, min(a.window, info["t_end_s"]))}
    a.out.mkdir(parents=True, exist_ok=True)
    common.write_csv(a.out / f"{name}.csv", table)
    (a.out / f"{name}.json").write_text(json.dumps(result, indent=2) + "\n")
    f_star = None
    if a.steady_json and a.steady_json.exists():
        f_star = json.loads(a.steady_json.read_text())["steady_state"]["frequency_Hz"]
    common.plot(table, a.out / f"{name}.png", title.format(h=info["step_s"]), f_star)
    print(json.dumps(result, indent=2))
