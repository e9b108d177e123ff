"""A fixed-step co-simulation master in fmpy for the SSP package of the coupled vehicle
(`target/ssp/FlappingVehicle.ssp`): its components, connections, start values and default
experiment (1 ms steps, 5 s, from rest, throttle 0.843).

    python -m cosim.fmpy_master [--scheme gauss-seidel|jacobi] [--set motor.throttle=0.9]
        [--tolerance 1e-8] [--out DIR]

Schemes, at each communication point t_k = k h:
- gauss-seidel (default): the connections are transferred in the order of the components in
  the SSD (the vehicle's outputs first): the motor gets the crank speed w_k, then the vehicle
  gets the motor's torque M(w_k); then every component steps over [t_k, t_k + h].
- jacobi: every connected output is read first, then every input is set, then every
  component steps: the vehicle gets the torque the motor computed with the previous crank
  speed. This is libcosim's and ecos' fixed-step algorithm (step all, then transfer).

Writes `<out>/fmpy.csv` (or fmpy_jacobi.csv), the analysis `.json` (see common.analyse) and
the plot `.png`.
"""

from __future__ import annotations

import argparse
import json
import time
from pathlib import Path

import numpy as np

from . import common, ssp
from .slave import Slave

SCHEMES = ("gauss-seidel", "jacobi")


def real_outputs(md) -> list[str]:
    """The Real (FMI 3.0: scalar Float64) outputs of an FMU, in the order of its model description."""
    return [v.name for v in md.modelVariables
            if v.causality == "output" and v.type in ("Real", "Float64") and not getattr(v, "dimensions", None)]


def default_record(system: ssp.System) -> dict[str, list[str]]:
    """What the masters record: every Real output of each component and its connected inputs."""
    from .slave import model_description

    out = {}
    for name, c in system.components.items():
        inputs = [b for (_, _), (el, b) in system.connections if el == name]
        out[name] = real_outputs(model_description(c.fmu)) + [x for x in inputs if x not in out.get(name, [])]
    return out


def start_values(system: ssp.System, parameters: dict[str, float] | None = None) -> dict[tuple[str, str], float]:
    """The package's start values with `parameters` ("component.variable" -> value) applied."""
    values = system.parameters()
    for key, v in (parameters or {}).items():
        comp, _, name = key.partition(".")
        if comp not in system.components or not name:
            raise KeyError(f"{key!r}: expected <component>.<variable> with a component of {list(system.components)}")
        values[(comp, name)] = float(v)
    return values


def run(
    system: ssp.System | Path | str = ssp.SSP,
    scheme: str = "gauss-seidel",
    t_end: float | None = None,
    h: float | None = None,
    parameters: dict[str, float] | None = None,
    record: dict[str, list[str]] | None = None,
    record_bool: dict[str, list[str]] | None = None,
    tolerance: float | None = None,
) -> tuple[dict[str, np.ndarray], dict]:
    """Runs the system from its start time to `t_end` (default: its stop time) with step `h`
    (default: its fixed step); returns the table (`time` and `<component>.<output>` at every
    communication point, after the transfer) and run information. `record` maps component ->
    output names (default: default_record); `record_bool` Boolean outputs (as 0.0/1.0).
    `tolerance`: the relative tolerance passed to every FMU's fmi2SetupExperiment (default:
    none defined, the FMUs use their own)."""
    if scheme not in SCHEMES:
        raise ValueError(f"scheme must be one of {SCHEMES}, got {scheme!r}")
    wall0 = time.perf_counter()
    if not isinstance(system, ssp.System):
        system = ssp.read(system)
    t0 = system.start_time
    t_end = system.stop_time if t_end is None else t_end
    h = system.step if h is None else h
    starts = start_values(system, parameters)
    slaves = {name: Slave.from_fmu(c.fmu, name) for name, c in system.components.items()}
    order = list(slaves)
    try:
        for name, s in slaves.items():
            s.fmu.setupExperiment(tolerance=tolerance, startTime=t0, stopTime=t_end)
            s.fmu.enterInitializationMode()
            mine = [(n, v) for (c, n), v in starts.items() if c == name]
            unknown = [n for n, _ in mine if not s.has(n)]
            if unknown:
                raise KeyError(f"{name}: no variables {unknown} in {system.components[name].fmu.name}")
            if mine:
                s.set_real([n for n, _ in mine], [v for _, v in mine])
        for s in slaves.values():
            s.fmu.exitInitializationMode()

        conns = list(system.connections)
        if scheme == "gauss-seidel":
            conns.sort(key=lambda c: order.index(c[0][0]))
        transfer = [(slaves[a], [an], slaves[b], [bn]) for (a, an), (b, bn) in conns]
        rec = record or default_record(system)
        n = int(round((t_end - t0) / h))
        arrays = {c: np.empty((n + 1, len(names))) for c, names in rec.items()}
        vrs = {c: [slaves[c].vr[x] for x in names] for c, names in rec.items()}
        rec_b = record_bool or {}
        arrays_b = {c: np.empty((n + 1, len(names))) for c, names in rec_b.items()}
        vrs_b = {c: [slaves[c].vr[x] for x in names] for c, names in rec_b.items()}
        t_loop = time.perf_counter()
        for k in range(n + 1):
            t = t0 + k * h
            if scheme == "jacobi":
                values = [src.get_real(out) for src, out, _, _ in transfer]
                for (_, _, dst, inp), v in zip(transfer, values):
                    dst.set_real(inp, v)
            else:
                for src, out, dst, inp in transfer:
                    dst.set_real(inp, src.get_real(out))
            for c, a in arrays.items():
                a[k] = slaves[c].fmu.getReal(vrs[c])
            for c, a in arrays_b.items():
                a[k] = slaves[c].fmu.getBoolean(vrs_b[c])
            if k < n:
                for s in slaves.values():
                    s.do_step(t, h)
        loop_wall = time.perf_counter() - t_loop
    except Exception as e:
        logs = "; ".join(f"{s.name}: {s.text()}" for s in slaves.values() if s.messages)
        for s in slaves.values():
            s.close(terminate=False)
        if logs:
            raise RuntimeError(f"{e} (FMU log: {logs})") from e
        raise
    for s in slaves.values():
        s.close()

    table = {"time": t0 + np.arange(n + 1) * h}
    for c, names in rec.items():
        for j, x in enumerate(names):
            table[f"{c}.{x}"] = arrays[c][:, j]
    for c, names in rec_b.items():
        for j, x in enumerate(names):
            table[f"{c}.{x}"] = arrays_b[c][:, j]
    info = {
        "master": "fmpy " + __import__("fmpy").__version__,
        "scheme": scheme,
        "system": str(system.path),
        "step_s": h,
        "t_end_s": t_end,
        "tolerance": tolerance,
        "start_values": {f"{a}.{b}": v for (a, b), v in starts.items()},
        "wall_time_loop_s": loop_wall,
        "wall_time_total_s": time.perf_counter() - wall0,
    }
    return table, info


def parse_set(items: list[str]) -> dict[str, float]:
    out = {}
    for it in items:
        key, sep, value = it.partition("=")
        if not sep:
            raise SystemExit(f"--set {it!r}: expected component.variable=value")
        out[key] = float(value)
    return out


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--ssp", type=Path, default=ssp.SSP)
    ap.add_argument("--scheme", choices=SCHEMES, default="gauss-seidel")
    ap.add_argument("--t-end", type=float, help="default: the package's stop time")
    ap.add_argument("--step", type=float, help="default: the package's fixed step")
    ap.add_argument("--tolerance", type=float,
                    help="relative tolerance passed to the FMUs (default: none, the FMUs' own)")
    ap.add_argument("--set", action="append", default=[], metavar="COMPONENT.VARIABLE=VALUE",
                    help="override a start value of the package")
    ap.add_argument("--window", type=float, default=common.WINDOW)
    ap.add_argument("--steady-json", type=Path, help="`flapping-design drive` JSON for the plot's f*")
    ap.add_argument("--out", type=Path, default=common.ROOT / "out" / "cosim")
    a = ap.parse_args(argv)
    table, info = run(a.ssp, a.scheme, a.t_end, a.step, parse_set(a.set), tolerance=a.tolerance)
    result = {"run": info, **common.analyse(table, min(a.window, info["t_end_s"]))}
    a.out.mkdir(parents=True, exist_ok=True)
    tag = "fmpy" if a.scheme == "gauss-seidel" else "fmpy_jacobi"
    common.write_csv(a.out / f"{tag}.csv", table)
    (a.out / f"{tag}.json").write_text(json.dumps(result, indent=2) + "\n")
    f_star = None
    if a.steady_json and a.steady_json.exists():
        f_star = json.loads(a.steady_json.read_text())["steady_state"]["frequency_Hz"]
    common.plot(table, a.out / f"{tag}.png", f"fmpy master ({a.scheme}, h = {info['step_s']} s): spin-up from rest", f_star)
    print(json.dumps(result, indent=2))


if __name__ == "__main__":
    main()
