"""The coupled co-simulation in ecos (through ecospy), loaded from the SSP package:

    python -m cosim.ecos_run [--ssp target/ssp/FlappingVehicle.ssp] [--t-end 5] [--out DIR]

ecos' fixed-step algorithm steps every model, then transfers the connections (a Jacobi scheme,
as libcosim's and `python -m cosim.fmpy_master --scheme jacobi`). The start values are the
package's parameter sets, applied by their name at initialisation. The script reads every Real
output (and connected input) of both models after initialisation and after every step and
writes `<out>/ecos.csv`, `.json` (common.analyse) and `.png`. ecospy's native library needs the
Debian package libtbb12 (scripts/setup.sh installs it).
"""

from __future__ import annotations

import time
from pathlib import Path

import numpy as np

from . import host_cli, ssp
from .fmpy_master import default_record

#: The name of the parameter sets in the package (packaging/src/ssp/ssv.rs, PARAMETER_SET).
PARAMETER_SET = "spinUpFromRest"


def run(path: Path | str = ssp.SSP, t_end: float | None = None, record=None) -> tuple[dict, dict]:
    """Runs the package for t_end seconds (default: its stop time); returns the recorded table
    and run information. `record` maps component -> variable names (default:
    fmpy_master.default_record)."""
    from ecospy import EcosLib
    from ecospy.EcosSimulation import EcosSimulation

    EcosLib.set_log_level("warn")
    system = ssp.read(path)
    h = system.step
    t_end = system.stop_time if t_end is None else t_end
    n = int(round(t_end / h))
    record = record or default_record(system)
    ids = [(c, x, f"{c}::{x}") for c, names in record.items() for x in names]
    wall0 = time.perf_counter()
    data = np.empty((n + 1, len(ids)))
    with EcosSimulation(ssp_path=str(Path(path).resolve()), step_size=h) as sim:
        if not sim.init(parameter_set=PARAMETER_SET):
            raise RuntimeError(f"ecos: init failed: {EcosLib.get_last_error()}")
        t_loop = time.perf_counter()
        data[0] = [sim.get_real(i) for _, _, i in ids]
        for k in range(1, n + 1):
            sim.step()
            data[k] = [sim.get_real(i) for _, _, i in ids]
        loop_wall = time.perf_counter() - t_loop
        t_final = sim.get_time()
        sim.terminate()
    if abs(t_final - t_end) > 1e-9 * max(1.0, t_end):
        raise RuntimeError(f"ecos ended at t = {t_final}, expected {t_end}")
    table = {"time": np.arange(n + 1) * h}
    for j, (c, x, _) in enumerate(ids):
        table[f"{c}.{x}"] = data[:, j]
    info = host_cli.run_info("ecos", "ecospy", "fixed step (Jacobi: step all, then transfer)", path, h, t_end, system, loop_wall, wall0)
    return table, info


def main(argv=None):
    host_cli.main(argv, __doc__, run, "ecos", "ecos fixed step (h = {h} s): spin-up from rest")


if __name__ == "__main__":
    main()
