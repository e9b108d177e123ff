"""OMSimulator's result file for the SSP package, read back with full doubles and compared
with the fmpy Gauss-Seidel master at the same tolerance (docs/coupling.md):

    OMSimulator --stopTime=5 --tolerance=1e-8 --resultFile=omsimulator.mat target/ssp/FlappingVehicle.ssp
    python -m cosim.omsimulator_result omsimulator.mat --tolerance 1e-8

The `.mat` result is MAT v4 in OpenModelica's transposed layout (`Aclass` "binTrans"):
`name` and `dataInfo` list the variables, `data_1` holds the parameters (start and stop
values), `data_2` one row per output (time first). OMSimulator writes each communication
point twice, before and after the transfer along the connections; the row after it is what
the fmpy master records. (Its `.csv` result has 12 significant digits only.)

Prints the final crank speed and angle of both, the largest time difference and the columns
that differ at any communication point.
"""

from __future__ import annotations

import argparse
import json
from pathlib import Path

import numpy as np

from . import fmpy_master, ssp

#: MAT v4 type codes (MOPT with M = 0, little-endian; O = 0): P (data type) * 10 + T.
_TYPES = {0: "<f8", 10: "<f4", 20: "<i4", 30: "<i2", 40: "<u2", 50: "u1", 51: "u1"}


def _matrices(data: bytes) -> dict[str, np.ndarray]:
    """The matrices of a MAT v4 file, each as stored (column-major): shape (ncols, mrows)."""
    out, i = {}, 0
    while i < len(data):
        typ, mrows, ncols, imagf, namlen = (int(x) for x in np.frombuffer(data, "<i4", 5, i))
        i += 20
        if typ not in _TYPES or imagf:
            raise ValueError(f"MAT v4 type {typ} (imaginary part {imagf}) is not supported")
        name = data[i:i + namlen].rstrip(b"\0").decode()
        i += namlen
        dt = np.dtype(_TYPES[typ])
        n = mrows * ncols
        out[name] = np.frombuffer(data, dt, n, i).reshape(ncols, mrows)
        i += n * dt.itemsize
    return out


def read(path: Path | str) -> dict[str, np.ndarray]:
    """Every variable of an OMSimulator `.mat` result by its full name (`time`,
    `<model>.<system>.<component>.<variable>`), each over the result's rows; a parameter is
    constant over them."""
    m = _matrices(Path(path).read_bytes())
    aclass = ["".join(map(chr, row)).rstrip("\0 ") for row in m["Aclass"].T]  # 4 rows of text
    if aclass[3:] != ["binTrans"]:
        raise ValueError(f"{path}: not a transposed (binTrans) result")
    names = ["".join(map(chr, row)).rstrip("\0 ") for row in m["name"]]
    data2 = m["data_2"]
    out = {}
    for name, (matrix, column, _, _) in zip(names, m["dataInfo"]):
        # Matrix 0 is the abscissa (time, column 1 of data_2); a negative column is negated.
        source = m["data_1"] if matrix == 1 else data2
        v = source[:, abs(column) - 1] * np.sign(column)
        out[name] = np.full(len(data2), v[0]) if matrix == 1 else v
    return out


def communication_points(result: dict[str, np.ndarray]) -> dict[str, np.ndarray]:
    """The last row at each time (after the transfer), names without `<model>.<system>.`."""
    t = result["time"]
    last = np.r_[np.nonzero(np.diff(t))[0], len(t) - 1]
    return {k if k == "time" else k.split(".", 2)[-1]: v[last] for k, v in result.items()}


def compare(result_path: Path | str, system: Path | str = ssp.SSP, tolerance: float | None = None) -> dict:
    """Runs the fmpy Gauss-Seidel master over `system` to the result's last time at
    `tolerance` and compares every column it records with OMSimulator's at every communication
    point."""
    om = communication_points(read(result_path))
    t_end = float(om["time"][-1])
    fm, _ = fmpy_master.run(system, "gauss-seidel", t_end, tolerance=tolerance)
    if len(om["time"]) != len(fm["time"]):
        raise ValueError(f"{len(om['time'])} communication points in the result, {len(fm['time'])} in the fmpy run")
    missing = sorted(set(fm) - set(om))
    if missing:
        raise KeyError(f"{result_path}: no columns {missing}")
    columns = [k for k in fm if k != "time"]
    differ = {k: float(np.max(np.abs(om[k] - fm[k]))) for k in columns if not np.array_equal(om[k], fm[k])}
    final = {f"{who}.{k}": float(t[f"vehicle.{k}"][-1]) for who, t in (("omsimulator", om), ("fmpy", fm))
             for k in ("crankSpeed", "crankAngle")}
    return {
        "result": str(result_path),
        "tolerance": tolerance,
        "t_end_s": t_end,
        "communication_points": len(fm["time"]),
        "columns": len(columns),
        "max_time_difference_s": float(np.max(np.abs(om["time"] - fm["time"]))),
        "final": final,
        "differing_columns": differ,
    }


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("result", type=Path, help="OMSimulator's .mat result file")
    ap.add_argument("--ssp", type=Path, default=ssp.SSP)
    ap.add_argument("--tolerance", type=float, help="the tolerance OMSimulator ran with (its --tolerance)")
    a = ap.parse_args(argv)
    print(json.dumps(compare(a.result, a.ssp, a.tolerance), indent=2))


if __name__ == "__main__":
    main()
