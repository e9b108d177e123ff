"""The compiled co-simulation master (the crate cosim-master/, `target/release/cosim-master`)
from Python: a chunk of runs goes to one master process as JSON lines and comes back as one
result line per run (see cosim-master/src/job.rs for the protocol).

The master steps exactly as cosim/fmpy_master.py (the same FMI calls on the same doubles,
Jacobi or Gauss-Seidel; an FMI 3.0 component through the FMI 3.0 calls of the same meaning) and reduces each run to campaign_metrics.METRICS without a Python call per
step. Its job is built here from the same SSP reading (cosim/ssp.py) and model descriptions
the fmpy master uses, every variable resolved to its value reference.

Each chunk runs in its own process: an FMU that crashes (a segfault, an abort) costs the run
it was running, kept as failed with the signal, and the rest of the chunk goes on in a new
process. An FMU that hangs is stopped alike: a run that gives no result within
COSIM_RUN_TIMEOUT seconds (default 120; the project's FMUs bound every call by their work
budget, well under a second) has its process killed and is kept as failed, saying so.

    build: cargo build --release -p cosim-master   (scripts/run.sh and scripts/test.sh do)
    override: COSIM_MASTER=/path/to/cosim-master
"""

from __future__ import annotations

import json
import math
import os
import signal
import struct
import subprocess
import tempfile
import threading
import time
from pathlib import Path
from typing import Callable, Iterable

from . import ssp

ROOT = Path(__file__).resolve().parent.parent
BINARY = ROOT / "target" / "release" / "cosim-master"

#: The vehicle's outputs the metrics read (campaign.metrics), by the master's role names.
VEHICLE_PROBES = {
    "crank_angle": "crankAngle", "crank_speed": "crankSpeed", "lift": "lift", "thrust": "thrust",
    "kinetic_energy": "kineticEnergy", "potential_energy": "potentialEnergy", "aero_work": "aeroWork",
    "crank_work": "crankWork",
}
LOSSES = ["batteryLoss", "copperLoss", "frictionLoss", "gearLoss"]  # common.LOSSES
#: The variable types the master reads as doubles: FMI 2.0 Real, FMI 3.0 Float64.
REALS = ("Real", "Float64")


class MasterMissing(RuntimeError):
    """The compiled master is not built."""


def binary() -> Path:
    """The master's executable (COSIM_MASTER, else target/release/cosim-master)."""
    p = Path(os.environ.get("COSIM_MASTER", BINARY))
    if not (p.is_file() and os.access(p, os.X_OK)):
        raise MasterMissing(f"the compiled co-simulation master {p} is missing: build it with "
                            "`cargo build --release -p cosim-master` (or run with --master fmpy)")
    return p


def _variables(fmu: Path) -> dict:
    from .slave import model_description

    return {v.name: v for v in model_description(fmu).modelVariables}


def bits(x: float) -> int:
    """A double as its IEEE 754 bit pattern: the master's input form (exact, whatever the parser)."""
    return struct.unpack("<Q", struct.pack("<d", float(x)))[0]


def job(system: ssp.System, stop: float, step: float, scheme: str, window: float,
        cutoff: str | None, tolerance: float | None = None) -> dict:
    """The master's job line for `system` (see campaign.run_one for the reads: the metrics'
    probes, the cutoff output, and the fmpy master's default record as the trace);
    `tolerance`: the relative tolerance every FMU gets (None: none defined, their own)."""
    from fmpy import platform, platform_tuple, sharedLibraryExtension

    from .fmpy_master import default_record
    from .slave import model_description

    names = list(system.components)
    variables = {c: _variables(system.components[c].fmu) for c in names}

    def var(comp: str, name: str) -> dict:
        """The variable as the master names it; KeyError("comp.name") where there is none."""
        v = variables.get(comp, {}).get(name)
        if v is None:
            raise KeyError(f"{comp}.{name}")
        return {"component": names.index(comp), "vr": v.valueReference}

    components = []
    for c in names:
        fmu = system.components[c].fmu
        md = model_description(fmu)
        d = ssp.extract(Path(fmu))
        if md.fmiVersion.startswith("3"):  # FMI 3.0: the platform tuple, the token, a resource path
            lib = d / "binaries" / platform_tuple / (md.coSimulation.modelIdentifier + sharedLibraryExtension)
            components.append({"name": c, "library": str(lib), "guid": md.instantiationToken,
                               "resources": str(Path(d, "resources")) + os.sep, "fmi_version": "3.0",
                               # FMI 3.0 logs nothing with logging off: its warnings and errors on
                               "log_categories": [k.name for k in md.logCategories if k.name.startswith("logStatus")]})
        else:
            lib = d / "binaries" / platform / (md.coSimulation.modelIdentifier + sharedLibraryExtension)
            components.append({"name": c, "library": str(lib), "guid": md.guid,
                               "resources": Path(d, "resources").as_uri(), "fmi_version": "2.0"})
    starts = [{**var(c, n), "name": n, "value": bits(v)} for (c, n), v in system.parameters().items()]
    vehicle = "vehicle"
    probes: dict = {role: var(vehicle, n) for role, n in VEHICLE_PROBES.items()}
    motor = variables.get("motor", {})
    be = motor.get("batteryEnergy")
    probes["motor"] = None
    if be is not None and be.causality == "output" and be.type in REALS:
        probes["motor"] = {"battery_energy": var("motor", "batteryEnergy"),
                           "state_of_charge": var("motor", "stateOfCharge"),
                           "losses": [var("motor", n) for n in LOSSES]}
    record = default_record(system)
    probes["cutoff"] = None
    if cutoff is not None:
        comp, _, name = cutoff.partition(".")
        v = variables.get(comp, {}).get(name)
        if v is not None and v.type in ("Boolean",) + REALS:
            probes["cutoff"] = {"var": var(comp, name), "boolean": v.type == "Boolean"}
            if v.type in REALS and name not in record[comp]:
                record[comp].append(name)
    return {
        "components": components,
        "connections": [[var(*a), var(*b)] for a, b in system.connections],
        "start_values": starts,
        "start_time": bits(system.start_time), "stop_time": bits(stop), "step": bits(step),
        "scheme": scheme, "window": bits(window), "probes": probes,
        "trace": [var(c, n) for c, ns in record.items() for n in ns],
        "trace_names": [f"{c}.{n}" for c, ns in record.items() for n in ns],
        "tolerance": None if tolerance is None else bits(tolerance),
    }


def run_request(job_: dict, system: ssp.System, run_id: int, params: dict[str, float], trace: bool = False) -> dict:
    """A run line: the run's start values ("component.variable" -> value), resolved."""
    names = [c["name"] for c in job_["components"]]
    out = []
    for key, v in params.items():
        comp, _, name = key.partition(".")
        if comp not in names or not name:
            raise KeyError(f"{key!r}: expected <component>.<variable> with a component of {names}")
        var = _variables(system.components[comp].fmu).get(name)
        if var is None:
            raise KeyError(f"{comp}: no variables {[name]} in {system.components[comp].fmu.name}")
        out.append({"component": names.index(comp), "name": name, "vr": var.valueReference, "value": bits(v)})
    return {"run_id": run_id, "parameters": out, "trace": trace}


def _number(x):
    if isinstance(x, str):
        return {"NaN": math.nan, "Infinity": math.inf, "-Infinity": -math.inf}[x]
    return x


def decode(line: str) -> dict:
    """A result line: metrics as a dict, non-finite numbers back to floats."""
    r = json.loads(line)
    r["metrics"] = {k: _number(v) for k, v in r["metrics"]}
    if "trace" in r:
        r["trace"] = [[_number(x) for x in col] for col in r["trace"]]
    return r


def _died(code: int, stderr: str) -> str:
    if code < 0:
        try:
            how = f"signal {-code} ({signal.Signals(-code).name})"
        except ValueError:
            how = f"signal {-code}"
    else:
        how = f"exit status {code}"
    tail = stderr.strip().splitlines()[-5:]
    return f"the co-simulation master process died with {how} during this run" + (f" (stderr: {' | '.join(tail)})" if tail else "")


#: Seconds a run may take before its master process is killed (COSIM_RUN_TIMEOUT).
RUN_TIMEOUT = 120.0


def run_timeout() -> float:
    """COSIM_RUN_TIMEOUT [s], or RUN_TIMEOUT."""
    return float(os.environ.get("COSIM_RUN_TIMEOUT", RUN_TIMEOUT))


def run_chunk(job_: dict, requests: list[dict], on_result: Callable[[dict], None] | None = None,
              timeout: float | None = None) -> list[dict]:
    """Runs `requests` (run lines) through master processes; returns one decoded result per
    request, in order. A run the master was running when its process died is a failed result
    naming the signal, and a run that gave no result within `run_timeout()` seconds has its
    process killed and is a failed result saying so; the runs after it go to a new process.
    `on_result` sees each result as it arrives."""
    exe = binary()
    limit = run_timeout()
    header = json.dumps({k: v for k, v in job_.items() if k != "trace_names"})
    pending = list(requests)
    results: dict[int, dict] = {}
    clock = time.perf_counter()
    while pending:
        with tempfile.TemporaryFile(mode="w+") as err:
            proc = subprocess.Popen([str(exe)], stdin=subprocess.PIPE, stdout=subprocess.PIPE, stderr=err,
                                    text=True, bufsize=1)
            batch = pending

            def feed(batch=batch, proc=proc):
                try:
                    proc.stdin.write(header + "\n")
                    for r in batch:
                        proc.stdin.write(json.dumps(r) + "\n")
                    proc.stdin.close()
                except (BrokenPipeError, OSError):
                    pass  # the process died: told by its exit status

            writer = threading.Thread(target=feed, daemon=True)
            writer.start()
            answered = 0
            last = [time.perf_counter()]
            hung = threading.Event()

            def watch(proc=proc):
                # A run with no result for `limit` seconds: the FMU hangs; kill its process.
                while proc.poll() is None:
                    if time.perf_counter() - last[0] > limit:
                        hung.set()
                        proc.kill()
                        return
                    time.sleep(0.05)

            watchdog = threading.Thread(target=watch, daemon=True)
            watchdog.start()
            try:
                for line in proc.stdout:
                    r = decode(line)
                    results[r["run_id"]] = r
                    answered += 1
                    clock = last[0] = time.perf_counter()
                    if on_result is not None:
                        on_result(r)
            finally:
                proc.stdout.close()
                code = proc.wait(timeout=timeout)
                writer.join()
                watchdog.join()
            err.seek(0)
            stderr = err.read()
        if code == 2 and answered == 0:
            raise RuntimeError(f"cosim-master refused its input: {stderr.strip()}")
        pending = pending[answered:]
        if pending:
            culprit = pending.pop(0)
            why = (f"the run gave no result within {limit:g} s (COSIM_RUN_TIMEOUT): its master process was killed"
                   if hung.is_set() else _died(code, stderr))
            r = {"run_id": culprit["run_id"], "status": "failed", "error": why, "metrics": {},
                 "wall_s": time.perf_counter() - clock, "loop_s": None, "do_step_s": [], "steps": 0}
            clock = time.perf_counter()
            results[r["run_id"]] = r
            if on_result is not None:
                on_result(r)
    return [results[r["run_id"]] for r in requests]


def runs(system: ssp.System, job_: dict, design: Iterable[tuple[int, dict[str, float]]], trace: bool = False) -> list[dict]:
    """Run lines for (run_id, parameters) pairs."""
    return [run_request(job_, system, i, p, trace) for i, p in design]
