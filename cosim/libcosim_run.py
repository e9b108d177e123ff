"""The coupled co-simulation in libcosim (Open Simulation Platform, through libcosimpy), loaded
from the SSP package with `CosimExecution.from_ssp_file`:

    python -m cosim.libcosim_run [--ssp target/ssp/FlappingVehicle.ssp] [--t-end 5] [--out DIR]

libcosim's fixed-step algorithm (the step comes from the package's OSP annotation) steps every
simulator over [t_k, t_k + h], then transfers the outputs to the connected inputs (a Jacobi
scheme; `python -m cosim.fmpy_master --scheme jacobi` is the same scheme). The start values are
the package's parameter sets. A buffered time-series observer records every Real output of both
simulators at every step; the script writes `<out>/libcosim.csv`, `.json` (common.analyse) and
`.png`.
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from . import host_cli, ssp
from .fmpy_master import default_record

NANO = 1_000_000_000


def run(path: Path | str = ssp.SSP, t_end: float | None = None, record=None) -> tuple[dict, dict]:
    """Runs the package for t_end seconds (default: its stop time); returns the recorded table
    and run information. `record` maps component -> output names (default: fmpy_master.default_record)."""
    from libcosimpy.CosimEnums import CosimVariableType
    from libcosimpy.CosimExecution import CosimExecution
    from libcosimpy.CosimLogging import CosimLogLevel, log_output_level
    from libcosimpy.CosimObserver import CosimObserver

    log_output_level(CosimLogLevel.WARNING)
    system = ssp.read(path)
    h = system.step
    t_end = system.stop_time if t_end is None else t_end
    n = int(round(t_end / h))
    wall0 = time.perf_counter()
    ex = CosimExecution.from_ssp_file(str(Path(path).resolve()))
    record = record or default_record(system)
    obs = CosimObserver.create_time_series(buffer_size=n + 16)
    ex.add_observer(obs)
    refs = {}
    for sim, names in record.items():
        idx = ex.slave_index_from_instance_name(sim)
        if idx is None:
            raise KeyError(f"no simulator {sim!r} in {path}")
        by_name = {v.name.decode(): v.reference for v in ex.slave_variables(idx)}
        missing = [x for x in names if x not in by_name]
        if missing:
            raise KeyError(f"{sim}: no variables {missing}")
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
    info = host_cli.run_info("libcosim", "libcosimpy", "fixedStep (Jacobi: step all, then transfer)", path, h, t_end, system, loop_wall, wall0)
    return table, info


def main(argv=None):
    host_cli.main(argv, __doc__, run, "libcosim", "libcosim fixedStep (h = {h} s): spin-up from rest")


if __name__ == "__main__":
    main()
