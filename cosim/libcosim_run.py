"""The coupled co-simulation in libcosim (Open Simulation Platform, through libcosimpy), loaded
from the system-structure file `cosim/OspSystemStructure.xml`:

    python cosim/libcosim_run.py [--config cosim/OspSystemStructure.xml] [--t-end 5] [--out DIR]

libcosim's fixed-step algorithm steps every simulator over [t_k, t_k + h], then transfers the
outputs to the connected inputs (a Jacobi scheme; `fmpy_master.py --scheme jacobi` is the same
scheme). A buffered time-series observer records every output of both simulators at every
step; the script writes `<out>/libcosim.csv`, `<out>/libcosim.json` (common.analyse) and
`<out>/libcosim.png`.
"""

from __future__ import annotations

import argparse
import importlib.metadata
import json
import sys
import time
import xml.etree.ElementTree as ET
from pathlib import Path

import numpy as np

sys.path.insert(0, str(Path(__file__).resolve().parent))
import common  # noqa: E402

CONFIG = Path(__file__).resolve().parent / "OspSystemStructure.xml"
NS = {"osp": "http://opensimulationplatform.com/MSMI/OSPSystemStructure"}
NANO = 1_000_000_000


def read_config(path: Path) -> dict:
    """Step size, simulators (name -> FMU path) and initial values from the system structure."""
    root = ET.parse(path).getroot()
    step = float(root.findtext("osp:BaseStepSize", namespaces=NS))
    sims, initial = {}, {}
    for s in root.iterfind("osp:Simulators/osp:Simulator", NS):
        name = s.get("name")
        sims[name] = (path.parent / s.get("source")).resolve()
        for iv in s.iterfind("osp:InitialValues/osp:InitialValue", NS):
            real = iv.find("osp:Real", NS)
            if real is not None:
                initial[(name, iv.get("variable"))] = float(real.get("value"))
    return {"step": step, "simulators": sims, "initial": initial}


def run(config: Path = CONFIG, t_end: float = common.T_END, record=None) -> tuple[dict, dict]:
    """Runs the system structure for t_end seconds; returns the recorded table and run
    information. `record` maps simulator name -> output names (default: the vehicle's and
    the motor's outputs of common)."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)
    cfg = read_config(config)
    h = cfg["step"]
    n = int(round(t_end / h))
    wall0 = time.perf_counter()
    ex = CosimExecution.from_osp_config_file(str(config))
    record = record or {"vehicle": common.VEHICLE_OUTPUTS, "motor": common.MOTOR_OUTPUTS}
    obs = CosimObserver.create_time_series(buffer_size=n + 16)
    ex.add_observer(obs)
    refs = {}
    for sim, names in record.items():
        idx = ex.slave_index_from_instance_name(sim)
        if idx is None:
            raise KeyError(f"no simulator {sim!r} in {config}")
        by_name = {v.name.decode(): v.reference for v in ex.slave_variables(idx)}
        missing = [x for x in names if x not in by_name]
        if missing:
            raise KeyError(f"{sim}: no variables {missing} in {cfg['simulators'][sim].name}")
        for x in names:
            refs[(sim, x)] = (idx, by_name[x])
            obs.start_time_series(idx, by_name[x], CosimVariableType.REAL)
    t_loop = time.perf_counter()
    if not ex.simulate_until(int(round(t_end * NANO))):
        raise RuntimeError("libcosim: simulate_until failed")
    loop_wall = time.perf_counter() - t_loop
    table, times = {}, None
    for (sim, x), (idx, vr) in refs.items():
        # libcosimpy 0.0.6 trims its result by counting zero step numbers, which drops one
        # sample when step 0 is included: read step 0 alone, then steps 1..n.
        tp0, st0, v0 = obs.time_series_real_samples(idx, vr, from_step=0, sample_count=2)
        tp1, st1, v1 = obs.time_series_real_samples(idx, vr, from_step=1, sample_count=n)
        if list(st0[:1]) != [0] or list(st1) != list(range(1, n + 1)):
            raise RuntimeError(f"{sim}.{x}: unexpected step numbers from the observer")
        tp, values = list(tp0[:1]) + list(tp1), list(v0[:1]) + list(v1)
        if times is None:
            times = np.array(tp, dtype=np.int64)
        elif not np.array_equal(times, np.array(tp, dtype=np.int64)):
            raise RuntimeError(f"{sim}.{x}: sample times differ from the other variables'")
        table[f"{sim}.{x}"] = np.array(values)
    if len(times) != n + 1:
        raise RuntimeError(f"expected {n + 1} samples, got {len(times)}")
    table = {"time": times / NANO, **table}
    info = {
        "master": "libcosim (libcosimpy " + importlib.metadata.version("libcosimpy") + ")",
        "scheme": "fixedStep (Jacobi: step all, then transfer)",
        "config": str(config),
        "step_s": h,
        "t_end_s": t_end,
        "initial_values": {f"{a}.{b}": v for (a, b), v in cfg["initial"].items()},
        "wall_time_loop_s": loop_wall,
        "wall_time_total_s": time.perf_counter() - wall0,
    }
    return table, info


def check_inertia(cfg: dict) -> dict:
    """The vehicle's driveInertia in the file against the motor FMU's reflected inertia."""
    from fmpy import read_model_description

    given = cfg["initial"].get(("vehicle", "driveInertia"))
    md = read_model_description(str(cfg["simulators"]["motor"]))
    value, source = common.motor_inertia_from_description(md)
    return {"file_value_kg_m2": given, "motor_value_kg_m2": value, "motor_source": source,
            "relative_difference": None if given is None else given / value - 1.0}


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--config", type=Path, default=CONFIG)
    ap.add_argument("--t-end", type=float, default=common.T_END)
    ap.add_argument("--window", type=float, default=common.WINDOW)
    ap.add_argument("--steady-json", type=Path, help="`flapping-design drive` JSON for the plot's f*")
    ap.add_argument("--out", type=Path, default=common.ROOT / "out" / "cosim")
    a = ap.parse_args(argv)
    cfg = read_config(a.config)
    for name, p in cfg["simulators"].items():
        if not p.exists():
            sys.exit(f"{name}: {p} does not exist (build it with `cargo run --release -p packaging`)")
    inertia = check_inertia(cfg)
    if inertia["relative_difference"] is not None and abs(inertia["relative_difference"]) > 1e-9:
        print(f"warning: driveInertia in {a.config} differs from the motor's: {inertia}", file=sys.stderr)
    table, info = run(a.config, a.t_end)
    info["drive_inertia"] = inertia
    result = {"run": info, **common.analyse(table, min(a.window, a.t_end))}
    a.out.mkdir(parents=True, exist_ok=True)
    common.write_csv(a.out / "libcosim.csv", table)
    (a.out / "libcosim.json").write_text(json.dumps(result, indent=2) + "\n")
    f_star = None
    if a.steady_json and a.steady_json.exists():
        f_star = json.loads(a.steady_json.read_text())["steady_state"]["frequency_Hz"]
    common.plot(table, a.out / "libcosim.png", f"libcosim fixedStep (h = {info['step_s']} s): spin-up from rest", f_star)
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
