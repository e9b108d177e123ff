"""Parameter campaigns of the coupled vehicle on Dask (dask.distributed):

    flapping-campaign SPEC.toml --out DIR [--workers N | --scheduler ADDRESS | --serial]
                      [--master native|fmpy] [--chunk RUNS]

Without `--scheduler` a local Dask cluster of N worker processes (default 2, one thread each)
runs on this machine; with an address the same study runs unchanged on an existing cluster
(its workers need this package, `pip install -e cosim`, and the built master,
`cargo build --release -p cosim-master`; the SSP package itself is sent to them).
`--serial` runs every task in this process, without Dask.

SPEC.toml (cosim/examples/campaign.toml is the documented example):

    [system]
    ssp = "target/ssp/FlappingVehicle.ssp"  # or fmu = "target/fmu/FlappingWing.fmu" (alone);
                                             # relative paths: to the repository root
    [experiment]
    stop_time = 3.0          # [s]; default: the package's stop time
    step = 1e-3              # [s]; default: the package's fixed step
    scheme = "jacobi"        # or "gauss-seidel"
    window = 1.0             # [s] final window for the settled values (whole revolutions)
    cutoff_output = "motor.driveCutOff"   # optional: output that turns non-zero at the drive's cutoff
    tolerance = 1e-6         # optional: the relative tolerance every FMU gets (default: their own)

    [parameters]             # "component.variable" (a Real parameter or input of the FMU)
    "motor.throttle" = { values = [0.75, 0.85, 0.95] }      # a list
    "vehicle.twistRate" = { linspace = [0.6, 1.2, 4] }      # start, stop, number of points
    "motor.batteryCapacity" = { uniform = [0.18, 0.30] }    # sampled, see [sampling]

    [sampling]               # needed by `uniform` parameters
    method = "lhs"           # Latin hypercube, or "random"
    samples = 8
    seed = 1

The runs are the product of the lists and grids (in the spec's order, the last varying
fastest) with the samples; run_id numbers them in that order. Each run is reduced to the
metrics of METRICS. `--master native` (the default) runs them through the compiled master
(cosim-master/, `target/release/cosim-master`, see cosim/native.py): a Dask task runs a chunk of
runs in one master process (`--chunk`), `--serial` one process for all; its steps and metrics
are bit for bit those of the fmpy master, the reference, which `--master fmpy` runs one
co-simulation per task (cosim/fmpy_master.py). A failed run is kept with status "failed" and its
error (the FMU's log); a run whose master process crashed is failed with the signal, and the
chunk's other runs go on. Each finished run is written at once to
DIR/runs/<run_id>.json, so an interrupted campaign resumes where it stopped (`--out` the same
DIR): only the missing runs are computed. The design hash (the package's bytes, the experiment
and every run's parameters) identifies the campaign: a DIR holding another one is refused, and
a rebuilt package is another campaign. DIR/results.parquet has one row per run sorted by
run_id, the parameters as columns, and the spec, the design hash and the package versions as
metadata; DIR/report.md and DIR/*.png summarise it.
"""

from __future__ import annotations

import argparse
import hashlib
import importlib.metadata
import itertools
import json
import math
import os
import platform
import sys
import time
import tomllib
import xml.etree.ElementTree as ET
import zipfile
from dataclasses import dataclass, field
from pathlib import Path

import numpy as np

from . import common, ssp
from .campaign_metrics import METRICS, metrics  # noqa: F401 (campaign.METRICS, campaign.metrics)

#: Metrics of each run (Parquet columns, float64, null when not defined for the run).
SCHEMES = ("jacobi", "gauss-seidel")
#: The variable types a parameter may have: FMI 2.0 Real, FMI 3.0 scalar Float64.
REALS = ("Real", "Float64")


class SpecError(ValueError):
    """A campaign spec that cannot run; the message names what is wrong."""


@dataclass
class Parameter:
    name: str  # component.variable
    kind: str  # values | linspace | uniform
    values: list[float] = field(default_factory=list)  # values, linspace
    bounds: tuple[float, float] | None = None  # uniform


@dataclass
class Spec:
    text: str
    system_kind: str  # ssp | fmu
    system_path: Path
    component: str  # the FMU alone's component name
    stop_time: float
    step: float
    scheme: str
    window: float
    cutoff_output: str | None
    parameters: list[Parameter]
    method: str | None
    samples: int
    seed: int | None
    tolerance: float | None  # every FMU's relative tolerance; None: their own

    def design(self) -> list[dict[str, float]]:
        """The runs, in run_id order: the lists and grids' product times the samples."""
        fixed = [p for p in self.parameters if p.kind != "uniform"]
        sampled = [p for p in self.parameters if p.kind == "uniform"]
        rows = []
        samples = sample(sampled, self.method, self.samples, self.seed) if sampled else [{}]
        for combo in itertools.product(*[p.values for p in fixed]):
            for s in samples:
                row = {p.name: float(v) for p, v in zip(fixed, combo)}
                row.update(s)
                rows.append({p.name: row[p.name] for p in self.parameters})
        return rows


def sample(params: list[Parameter], method: str, n: int, seed: int) -> list[dict[str, float]]:
    """n samples of the `uniform` parameters: independent uniform ("random") or a Latin
    hypercube ("lhs": each parameter's range cut into n strata, one sample per stratum, the
    strata shuffled independently), from numpy's PCG64 with `seed`."""
    rng = np.random.Generator(np.random.PCG64(seed))
    d = len(params)
    if method == "random":
        u = rng.random((n, d))
    else:
        u = np.empty((n, d))
        for j in range(d):
            u[:, j] = (rng.permutation(n) + rng.random(n)) / n
    out = []
    for i in range(n):
        out.append({p.name: float(p.bounds[0] + (p.bounds[1] - p.bounds[0]) * u[i, j]) for j, p in enumerate(params)})
    return out


def _resolve(path: str) -> Path:
    p = Path(path)
    return p if p.is_absolute() else common.ROOT / p


def _finite(name: str, what: str, x) -> float:
    if isinstance(x, bool) or not isinstance(x, (int, float)) or not math.isfinite(x):
        raise SpecError(f"parameter {name!r}: {what} must be finite numbers, got {x!r}")
    return float(x)


def _check_keys(table: dict, allowed: set[str], where: str):
    unknown = sorted(set(table) - allowed)
    if unknown:
        raise SpecError(f"{where}: unknown keys {unknown} (allowed: {sorted(allowed)})")


def system_of(kind: str, path: Path, stop_time: float | None = None, step: float | None = None,
              component: str = "vehicle") -> ssp.System:
    """The system a spec names: the SSP package, or one FMU alone as the component `component`
    (no connections; its inputs keep their start values)."""
    if kind == "ssp":
        return ssp.read(path)
    from .slave import model_description

    md = model_description(path)
    exp = md.defaultExperiment
    comp = ssp.Component(component, path.name, path, {}, {})
    return ssp.System(
        path=path, name=md.modelName, components={component: comp}, connections=[],
        start_time=float(exp.startTime or 0.0) if exp else 0.0,
        stop_time=float(stop_time if stop_time is not None else (exp.stopTime if exp else 1.0)),
        step=float(step if step is not None else (exp.stepSize if exp and exp.stepSize else 1e-3)),
    )


def parse_spec(text: str) -> Spec:
    """Parses and validates a spec; raises SpecError naming what is wrong."""
    try:
        d = tomllib.loads(text)
    except tomllib.TOMLDecodeError as e:
        raise SpecError(f"SPEC is not valid TOML: {e}") from e
    _check_keys(d, {"system", "experiment", "parameters", "sampling"}, "spec")
    sys_t = d.get("system", {"ssp": str(ssp.SSP)})
    _check_keys(sys_t, {"ssp", "fmu", "component"}, "[system]")
    kinds = [k for k in ("ssp", "fmu") if k in sys_t]
    if len(kinds) != 1:
        raise SpecError("[system] needs exactly one of ssp = PATH or fmu = PATH")
    kind, rel = kinds[0], sys_t[kinds[0]]
    component = sys_t.get("component", "vehicle")
    if kind == "ssp" and "component" in sys_t:
        raise SpecError("[system] component names the FMU alone; an SSP package names its own components")
    path = _resolve(rel)
    if not path.exists():
        raise SpecError(f"[system] {kind} = {rel!r}: {path} does not exist (build it with `cargo run --release -p packaging`)")
    exp = d.get("experiment", {})
    _check_keys(exp, {"stop_time", "step", "scheme", "window", "cutoff_output", "tolerance"}, "[experiment]")
    try:
        system = system_of(kind, path, exp.get("stop_time"), exp.get("step"), component)
    except (OSError, ValueError, KeyError, AttributeError, zipfile.BadZipFile, ET.ParseError) as e:
        raise SpecError(f"[system] {kind} = {rel!r}: not a usable {'SSP package' if kind == 'ssp' else 'FMU'}: "
                        f"{type(e).__name__}: {e}") from e
    from .slave import model_description

    for c in system.components.values():
        try:
            model_description(c.fmu)
        except Exception as e:  # noqa: BLE001 - whatever fmpy raises, the package is refused before any run
            raise SpecError(f"[system] {kind} = {rel!r}: component {c.name}: {c.source} is not a usable FMU: "
                            f"{type(e).__name__}: {e}") from e
    stop = float(exp.get("stop_time", system.stop_time))
    step = float(exp.get("step", system.step))
    if not (step > 0 and stop > system.start_time + step):
        raise SpecError(f"[experiment] needs step > 0 and stop_time > start time + step, got step {step}, stop_time {stop}")
    scheme = exp.get("scheme", "jacobi")
    if scheme not in SCHEMES:
        raise SpecError(f"[experiment] scheme must be one of {SCHEMES}, got {scheme!r}")
    window = float(exp.get("window", min(common.WINDOW, stop - system.start_time)))
    if not 0 < window <= stop - system.start_time:
        raise SpecError(f"[experiment] window must be in (0, stop_time - start time], got {window}")
    tolerance = exp.get("tolerance")
    if tolerance is not None:
        if isinstance(tolerance, bool) or not isinstance(tolerance, (int, float)) or not 0 < tolerance < 1:
            raise SpecError(f"[experiment] tolerance must be a relative tolerance in (0, 1), got {tolerance!r}")
        tolerance = float(tolerance)

    params_t = d.get("parameters", {})
    if not params_t:
        raise SpecError("[parameters] is empty: name at least one parameter to vary")
    params = []
    for name, p in params_t.items():
        comp, _, var = name.partition(".")
        if comp not in system.components or not var:
            raise SpecError(f"unknown parameter {name!r}: expected <component>.<variable> with a component of {list(system.components)}")
        md = model_description(system.components[comp].fmu)
        variables = {v.name: v for v in md.modelVariables}
        settable = sorted(v.name for v in md.modelVariables if v.causality in ("parameter", "input") and v.type in REALS)
        v = variables.get(var)
        if v is None or v.causality not in ("parameter", "input"):
            raise SpecError(f"unknown parameter {name!r}: {system.components[comp].fmu.name} has no Real parameter or input {var!r} (it has: {', '.join(settable)})")
        if v.type not in REALS or getattr(v, "dimensions", None):
            raise SpecError(f"parameter {name!r}: only Real variables can be varied, {var} is {v.type}")
        if not isinstance(p, dict) or len(p) != 1 or next(iter(p)) not in ("values", "linspace", "uniform"):
            raise SpecError(f"parameter {name!r}: expected exactly one of {{ values = [...] }}, {{ linspace = [start, stop, n] }}, {{ uniform = [low, high] }}, got {p!r}")
        ((how, arg),) = p.items()
        lo_ok = float(v.min) if v.min is not None else -math.inf
        hi_ok = float(v.max) if v.max is not None else math.inf
        if how == "values":
            if not isinstance(arg, list) or not arg:
                raise SpecError(f"parameter {name!r}: empty grid (values = {arg!r})")
            vals = [_finite(name, "values", x) for x in arg]
            par = Parameter(name, how, vals)
            check = vals
        elif how == "linspace":
            if not isinstance(arg, list) or len(arg) != 3 or isinstance(arg[2], bool) or not isinstance(arg[2], int):
                raise SpecError(f"parameter {name!r}: linspace = [start, stop, n] with an integer n, got {arg!r}")
            a, b = _finite(name, "linspace bounds", arg[0]), _finite(name, "linspace bounds", arg[1])
            if arg[2] < 1:
                raise SpecError(f"parameter {name!r}: empty grid (linspace with n = {arg[2]})")
            if arg[2] > 1 and not a < b:
                raise SpecError(f"parameter {name!r}: bad bounds: linspace start {a} must be below stop {b}")
            vals = [float(x) for x in np.linspace(a, b, arg[2])]
            par = Parameter(name, how, vals)
            check = vals
        else:
            if not isinstance(arg, list) or len(arg) != 2:
                raise SpecError(f"parameter {name!r}: uniform = [low, high], got {arg!r}")
            a, b = _finite(name, "uniform bounds", arg[0]), _finite(name, "uniform bounds", arg[1])
            if not a < b:
                raise SpecError(f"parameter {name!r}: bad bounds: uniform low {a} must be below high {b}")
            par = Parameter(name, how, bounds=(a, b))
            check = [a, b]
        outside = [x for x in check if not lo_ok <= x <= hi_ok]
        if outside:
            raise SpecError(f"parameter {name!r}: bad bounds: {outside} outside the FMU's range [{v.min}, {v.max}]")
        params.append(par)

    samp = d.get("sampling")
    method, samples, seed = None, 1, None
    if any(p.kind == "uniform" for p in params):
        if samp is None:
            raise SpecError("uniform parameters need a [sampling] table (method, samples, seed)")
        _check_keys(samp, {"method", "samples", "seed"}, "[sampling]")
        method = samp.get("method", "lhs")
        if method not in ("lhs", "random"):
            raise SpecError(f"[sampling] method must be 'lhs' or 'random', got {method!r}")
        samples, seed = samp.get("samples"), samp.get("seed")
        if not isinstance(samples, int) or isinstance(samples, bool) or samples < 1:
            raise SpecError(f"[sampling] samples must be a positive integer, got {samples!r}")
        if not isinstance(seed, int) or isinstance(seed, bool) or seed < 0:
            raise SpecError(f"[sampling] seed must be a non-negative integer (results must be reproducible), got {seed!r}")
    elif samp is not None:
        raise SpecError("[sampling] is given but no parameter is uniform")
    cutoff = exp.get("cutoff_output", "motor.driveCutOff" if "motor" in system.components else None)
    return Spec(text, kind, path, component, stop, step, scheme, window, cutoff, params, method, samples, seed,
                tolerance)


# ---------------------------------------------------------------------------------------
# One run (a Dask task)

_systems: dict[str, ssp.System] = {}


def _system(kind: str, blob: bytes, name: str, component: str, stop: float, step: float) -> ssp.System:
    """The system from the package's bytes (written once per content to the temporary
    directory of the worker's machine: no shared file system needed)."""
    digest = hashlib.sha256(blob).hexdigest()
    key = f"{digest}:{stop}:{step}"
    if key not in _systems:
        import tempfile

        path = Path(tempfile.gettempdir()) / f"flapping-{digest[:16]}-{name}"
        if not path.exists():
            tmp = path.with_suffix(f".{os.getpid()}.tmp")
            tmp.write_bytes(blob)
            os.replace(tmp, path)
        _systems[key] = system_of(kind, path, stop, step, component)
    return _systems[key]


def run_one(run_id: int, params: dict[str, float], kind: str, blob: bytes, name: str, component: str,
            stop: float, step: float, scheme: str, window: float, cutoff: str | None,
            tolerance: float | None = None) -> dict:
    """One co-simulation reduced to its metrics: a row (run_id, parameters, status, error,
    metrics) and its wall time (`tolerance`: every FMU's relative tolerance, None: their own).
    Never raises for a failing simulation: the row says why.
    status: "ok"; "unsettled" (fewer than two whole revolutions in the final window: the
    cycle metrics are null); "failed" (the simulation raised: `error` says why)."""
    from . import fmpy_master
    from .slave import model_description

    t0 = time.perf_counter()
    row: dict = {"run_id": run_id, **params, "status": "ok", "error": None, **dict.fromkeys(METRICS)}
    try:
        system = _system(kind, blob, name, component, stop, step)
        record = fmpy_master.default_record(system)
        record_bool = {}
        if cutoff is not None:
            comp, _, var = cutoff.partition(".")
            if comp in system.components:
                v = {x.name: x for x in model_description(system.components[comp].fmu).modelVariables}.get(var)
                if v is not None and v.type == "Boolean":
                    record_bool[comp] = [var]
                elif v is not None and v.type in REALS and var not in record[comp]:
                    record[comp].append(var)
        table, _ = fmpy_master.run(system, scheme, stop, step, params, record, record_bool, tolerance=tolerance)
        row.update(metrics(table, window, cutoff))
        if row["frequency_Hz"] is None:
            row["status"] = "unsettled"
    except Exception as e:  # noqa: BLE001 - a failed run is a result, recorded with its error
        row["status"] = "failed"
        row["error"] = f"{type(e).__name__}: {e}"
    return {"row": row, "wall_s": time.perf_counter() - t0}


def _failed(run_id: int, params: dict[str, float], error: str, wall_s: float = 0.0) -> dict:
    row = {"run_id": run_id, **params, "status": "failed", "error": error, **dict.fromkeys(METRICS)}
    return {"row": row, "wall_s": wall_s}


_jobs: dict[str, dict] = {}


def native_job(kind: str, blob: bytes, name: str, component: str, stop: float, step: float, scheme: str,
               window: float, cutoff: str | None, tolerance: float | None = None) -> tuple[ssp.System, dict]:
    """The system and the compiled master's job line (cached per process)."""
    from . import native

    system = _system(kind, blob, name, component, stop, step)
    key = f"{hashlib.sha256(blob).hexdigest()}:{kind}:{component}:{stop}:{step}:{scheme}:{window}:{cutoff}:{tolerance}"
    if key not in _jobs:
        _jobs[key] = native.job(system, stop, step, scheme, window, cutoff, tolerance)
    return system, _jobs[key]


def run_chunk(chunk: list[tuple[int, dict[str, float]]], kind: str, blob: bytes, name: str, component: str,
              stop: float, step: float, scheme: str, window: float, cutoff: str | None,
              tolerance: float | None = None, on_result=None) -> list[dict]:
    """A chunk of runs through the compiled master (cosim/native.py), one process for the
    chunk: the same rows as run_one's, in the chunk's order (an error from the master is
    prefixed "cosim-master: "). `on_result` sees each record as it arrives."""
    from . import native

    params = dict(chunk)
    out: dict[int, dict] = {}
    try:
        system, job = native_job(kind, blob, name, component, stop, step, scheme, window, cutoff, tolerance)
    except native.MasterMissing:
        raise
    except Exception as e:  # noqa: BLE001 - every run of the chunk fails for this reason
        recs = [_failed(i, p, f"{type(e).__name__}: {e}") for i, p in chunk]
        for r in recs:
            if on_result is not None:
                on_result(r)
        return recs
    requests = []
    for i, p in chunk:
        try:
            requests.append(native.run_request(job, system, i, p))
        except Exception as e:  # noqa: BLE001
            out[i] = _failed(i, p, f"{type(e).__name__}: {e}")
            if on_result is not None:
                on_result(out[i])

    def record(r: dict) -> dict:
        i = r["run_id"]
        if r["status"] != "ok":
            return _failed(i, params[i], f"cosim-master: {r['error']}", r["wall_s"])
        row = {"run_id": i, **params[i], "status": "ok", "error": None, **{m: r["metrics"][m] for m in METRICS}}
        if row["frequency_Hz"] is None:
            row["status"] = "unsettled"
        return {"row": row, "wall_s": r["wall_s"]}

    def arrived(r: dict):
        out[r["run_id"]] = record(r)
        if on_result is not None:
            on_result(out[r["run_id"]])

    native.run_chunk(job, requests, on_result=arrived)
    return [out[i] for i, _ in chunk]


def chunks(todo: list[int], size: int) -> list[list[int]]:
    return [todo[k:k + size] for k in range(0, len(todo), size)]


# ---------------------------------------------------------------------------------------
# The campaign


def versions() -> dict[str, str]:
    out = {"python": platform.python_version()}
    for p in ("flapping-cosim", "fmpy", "numpy", "dask", "distributed", "pyarrow"):
        try:
            out[p] = importlib.metadata.version(p)
        except importlib.metadata.PackageNotFoundError:
            out[p] = "absent"
    return out


def design_hash(spec: Spec, blob: bytes, design: list[dict]) -> str:
    h = hashlib.sha256()
    h.update(hashlib.sha256(blob).digest())
    experiment = {"kind": spec.system_kind, "stop": spec.stop_time, "step": spec.step, "scheme": spec.scheme,
                  "window": spec.window, "cutoff": spec.cutoff_output, "design": design}
    if spec.tolerance is not None:  # absent: the hash of a campaign before the key existed
        experiment["tolerance"] = spec.tolerance
    h.update(json.dumps(experiment, sort_keys=True).encode())
    return h.hexdigest()


def _write_json(path: Path, obj) -> None:
    tmp = path.with_suffix(f".{os.getpid()}.tmp")
    tmp.write_text(json.dumps(obj, allow_nan=True))
    os.replace(tmp, path)


def completed(out: Path, design: list[dict]) -> dict[int, dict]:
    """The runs already in out/runs whose parameters are the design's."""
    done = {}
    runs = out / "runs"
    if not runs.is_dir():
        return done
    for f in runs.glob("*.json"):
        try:
            rec = json.loads(f.read_text())
        except (OSError, json.JSONDecodeError):
            continue  # a part cut off by the interruption: recomputed
        rid = rec["row"]["run_id"]
        if 0 <= rid < len(design) and all(rec["row"].get(k) == v for k, v in design[rid].items()):
            done[rid] = rec
    return done


MASTERS = ("native", "fmpy")


def run_campaign(spec_path: Path | str, out: Path | str, workers: int = 2, scheduler: str | None = None,
                 serial: bool = False, progress: bool = True, limit: int | None = None,
                 master: str = "native", chunk: int | None = None) -> dict:
    """Runs (or resumes) the campaign of `spec_path` into `out`; returns a summary.
    `limit` stops after that many new runs (an interrupted campaign, for the tests).
    `master`: "native", the compiled master (cosim/native.py; a Dask task runs a chunk of
    `chunk` runs in one master process, default: the runs spread as about 4 chunks per
    worker, at most 64 runs each) or "fmpy", the reference (one task per run)."""
    if master not in MASTERS:
        raise ValueError(f"master must be one of {MASTERS}, got {master!r}")
    spec_path, out = Path(spec_path), Path(out)
    text = spec_path.read_text()
    spec = parse_spec(text)
    blob = spec.system_path.read_bytes()
    if master == "native":
        from . import native

        native.binary()  # a clear error before anything runs
        try:  # a package the compiled master cannot run is refused before any run
            native_job(spec.system_kind, blob, spec.system_path.name, spec.component, spec.stop_time, spec.step,
                       spec.scheme, spec.window, spec.cutoff_output, spec.tolerance)
        except KeyError as e:
            raise SpecError(f"[system] {spec.system_path}: the package names {e.args[0]}, which its FMU does not have") from e
    if spec.system_kind == "ssp":  # every connector against its FMU's description, before any run
        from . import byo

        try:
            byo.check(ssp.read(spec.system_path))
        except byo.ConnectorError as e:
            raise SpecError(f"[system] {spec.system_path}: {e}") from e
    design = spec.design()
    dhash = design_hash(spec, blob, design)
    out.mkdir(parents=True, exist_ok=True)
    (out / "runs").mkdir(exist_ok=True)
    stamp = out / "campaign.json"
    if stamp.exists():
        old = json.loads(stamp.read_text())
        if old["design_hash"] != dhash:
            raise SpecError(f"{out} holds another campaign (design hash {old['design_hash'][:12]}, this spec's {dhash[:12]}): "
                            "use another --out or remove it")
    else:
        _write_json(stamp, {"design_hash": dhash, "spec": text, "runs": len(design)})
    done = completed(out, design)
    n_before = len(done)
    todo = [i for i in range(len(design)) if i not in done]
    if limit is not None:
        todo = todo[:limit]
    args = (spec.system_kind, blob, spec.system_path.name, spec.component, spec.stop_time, spec.step, spec.scheme,
            spec.window, spec.cutoff_output, spec.tolerance)
    bar = None
    if progress:
        from tqdm import tqdm

        bar = tqdm(total=len(design), initial=len(done), unit="run", desc="campaign", file=sys.stderr)
    wall0 = time.perf_counter()
    walls = []

    def finish(rec):
        _write_json(out / "runs" / f"{rec['row']['run_id']:06d}.json", rec)
        done[rec["row"]["run_id"]] = rec
        walls.append(rec["wall_s"])
        if bar is not None:
            bar.update(1)

    engine = "serial"
    cluster_start = 0.0
    if todo:
        if serial and master == "native":
            run_chunk([(i, design[i]) for i in todo], *args, on_result=finish)
        elif serial:
            for i in todo:
                finish(run_one(i, design[i], *args))
        else:
            from dask.distributed import Client, LocalCluster, as_completed

            cluster = None
            if scheduler is None:
                cluster = LocalCluster(n_workers=workers, threads_per_worker=1, processes=True,
                                       dashboard_address=None, silence_logs=40)
                client = Client(cluster)
                engine = f"dask LocalCluster ({workers} workers)"
            else:
                client = Client(scheduler)
                engine = f"dask scheduler {scheduler}"
            cluster_start = time.perf_counter() - wall0
            try:
                shared = client.scatter(blob, broadcast=True)
                if master == "native":
                    n_workers = max(1, len(client.scheduler_info()["workers"]))
                    size = chunk or max(1, min(64, math.ceil(len(todo) / (4 * n_workers))))
                    futures = [client.submit(run_chunk, [(i, design[i]) for i in part], args[0], shared, *args[2:],
                                             key=f"chunk-{dhash[:12]}-{part[0]}", pure=False)
                               for part in chunks(todo, size)]
                    for fut in as_completed(futures):
                        for rec in fut.result():
                            finish(rec)
                else:
                    futures = [client.submit(run_one, i, design[i], args[0], shared, *args[2:],
                                             key=f"run-{dhash[:12]}-{i}", pure=False) for i in todo]
                    for fut in as_completed(futures):
                        finish(fut.result())
            finally:
                client.close()
                if cluster is not None:
                    cluster.close()
    if bar is not None:
        bar.close()
    wall = time.perf_counter() - wall0
    summary = {"runs": len(design), "computed": len(todo), "already_done": n_before,
               "complete": len(done) == len(design), "engine": engine, "master": master, "wall_s": wall,
               "runs_per_s": len(todo) / wall if todo and wall > 0 else None,
               "mean_task_wall_s": float(np.mean(walls)) if walls else None, "cluster_start_s": cluster_start,
               "failed": sum(1 for r in done.values() if r["row"]["status"] == "failed")}
    if len(done) == len(design):
        rows = [done[i]["row"] for i in range(len(design))]
        write_parquet(out / "results.parquet", rows, spec, dhash)
        from . import campaign_report

        campaign_report.write(out, rows, spec, summary)
    _write_json(out / "last_run.json", summary)
    return summary


def write_parquet(path: Path, rows: list[dict], spec: Spec, dhash: str) -> None:
    """One row per run: run_id (int64), the parameters (float64), status and error (string),
    the METRICS (float64, null where undefined); metadata: the spec, design hash, versions."""
    import pyarrow as pa
    import pyarrow.parquet as pq

    names = [p.name for p in spec.parameters]
    fields = [pa.field("run_id", pa.int64(), nullable=False)]
    fields += [pa.field(n, pa.float64(), nullable=False) for n in names]
    fields += [pa.field("status", pa.string(), nullable=False), pa.field("error", pa.string())]
    fields += [pa.field(m, pa.float64()) for m in METRICS]
    meta = {
        "flapping.spec": spec.text,
        "flapping.design_hash": dhash,
        "flapping.versions": json.dumps(versions(), sort_keys=True),
        "flapping.metrics": json.dumps(METRICS),
        "flapping.system": spec.system_path.name,
        "flapping.system_sha256": hashlib.sha256(spec.system_path.read_bytes()).hexdigest(),
    }
    schema = pa.schema(fields, metadata=meta)
    cols = {f.name: [r.get(f.name) for r in rows] for f in fields}
    table = pa.table(cols, schema=schema)
    tmp = path.with_suffix(".tmp")
    pq.write_table(table, tmp)
    os.replace(tmp, path)


def main(argv=None):
    ap = argparse.ArgumentParser(prog="flapping-campaign", description=__doc__,
                                 formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("spec", type=Path, help="SPEC.toml")
    ap.add_argument("--out", type=Path, required=True, help="output directory (reused to resume)")
    g = ap.add_mutually_exclusive_group()
    g.add_argument("--workers", type=int, default=2, help="worker processes of the local Dask cluster (default 2)")
    g.add_argument("--scheduler", help="address of an existing Dask scheduler, e.g. tcp://host:8786")
    g.add_argument("--serial", action="store_true", help="run the tasks in this process, without Dask")
    ap.add_argument("--master", choices=MASTERS, default="native",
                    help="native: the compiled master, target/release/cosim-master (default); fmpy: the reference")
    ap.add_argument("--chunk", type=int, help="runs per task of the native master (default: about 4 tasks per worker)")
    ap.add_argument("--no-progress", action="store_true")
    a = ap.parse_args(argv)
    if a.workers < 1:
        ap.error("--workers must be at least 1")
    if a.chunk is not None and a.chunk < 1:
        ap.error("--chunk must be at least 1")
    try:
        s = run_campaign(a.spec, a.out, a.workers, a.scheduler, a.serial, not a.no_progress, master=a.master, chunk=a.chunk)
    except SpecError as e:
        sys.exit(f"flapping-campaign: {a.spec}: {e}")
    except RuntimeError as e:  # e.g. the compiled master is missing
        sys.exit(f"flapping-campaign: {e}")
    print(json.dumps(s, indent=2))


if __name__ == "__main__":
    main()
