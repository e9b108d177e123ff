"""cosim/omsimulator_result.py against a MAT v4 result written here in OMSimulator's layout
(OpenModelica's binTrans: Aclass, name, description, dataInfo, data_1, data_2; every
communication point twice, before and after the transfer) from an fmpy Gauss-Seidel run:
CI cannot build OMSimulator (docs/coupling.md gives the real run)."""

import numpy as np
import pytest

from cosim import fmpy_master, omsimulator_result

pytestmark = pytest.mark.usefixtures("ssp_package")

PREFIX = "FlappingVehicle.FlappingVehicle."


def _matrix(name: str, x: np.ndarray, typ: int) -> bytes:
    """One MAT v4 matrix: x (mrows x ncols) stored column-major."""
    x = np.asarray(x)
    head = np.array([typ, x.shape[0], x.shape[1], 0, len(name) + 1], "<i4").tobytes()
    dt = {0: "<f8", 20: "<i4", 51: "u1"}[typ]
    return head + name.encode() + b"\0" + np.ascontiguousarray(x.T, dt).tobytes()


def _text(rows: list[str]) -> np.ndarray:
    width = max(map(len, rows))
    return np.array([[ord(c) for c in r.ljust(width, "\0")] for r in rows], "u1")


def write_result(path, table: dict[str, np.ndarray], parameters: dict[str, float], before: float):
    """`table` (time first) as OMSimulator writes it: the first point once, every later point
    twice, first with every signal + `before` (before the transfer), then as in `table`."""
    signals = [k for k in table if k != "time"]
    n = len(table["time"])
    rows = [0] + [k for k in range(1, n) for _ in (0, 1)]
    data2 = np.array([[table["time"][k]] + [table[s][k] for s in signals] for k in rows])
    for j, k in enumerate(rows):
        if j and k == rows[j - 1] + 1:  # the first of the pair
            data2[j, 1:] += before
    # One alias of the first signal, stored negated (column -2).
    names = ["time"] + [PREFIX + s for s in signals] + [PREFIX + "vehicle.negated"] + [PREFIX + p for p in parameters]
    info = [[0, 1, 0, -1]] + [[2, 2 + i, 0, -1] for i in range(len(signals))] + [[2, -2, 0, -1]]
    info += [[1, 2 + i, 0, 0] for i in range(len(parameters))]
    p = list(parameters.values())
    data1 = np.array([[table["time"][0]] + p, [table["time"][-1]] + p]).T
    with open(path, "wb") as f:
        f.write(_matrix("Aclass", _text(["Atrajectory", "1.1", "", "binTrans"]), 51))
        f.write(_matrix("name", _text(names).T, 51))
        f.write(_matrix("description", _text([""] * len(names)).T, 51))
        f.write(_matrix("dataInfo", np.array(info, "<i4").T, 20))
        f.write(_matrix("data_1", data1, 0))
        f.write(_matrix("data_2", data2.T, 0))


@pytest.fixture(scope="module")
def fmpy_run():
    table, _ = fmpy_master.run(scheme="gauss-seidel", t_end=0.05)
    return table


def test_reads_signals_aliases_and_parameters(fmpy_run, tmp_path):
    path = tmp_path / "r.mat"
    write_result(path, fmpy_run, {"motor.throttle": 0.843}, before=1.0)
    r = omsimulator_result.read(path)
    assert len(r["time"]) == 2 * len(fmpy_run["time"]) - 1
    speed = r[PREFIX + "vehicle.crankSpeed"]
    assert np.array_equal(speed[2::2], fmpy_run["vehicle.crankSpeed"][1:])
    assert np.array_equal(speed[1::2], fmpy_run["vehicle.crankSpeed"][1:] + 1.0)
    assert np.array_equal(r[PREFIX + "vehicle.negated"], -r[PREFIX + list(fmpy_run)[1]])
    assert (r[PREFIX + "motor.throttle"] == 0.843).all()
    points = omsimulator_result.communication_points(r)
    assert np.array_equal(points["vehicle.crankSpeed"], fmpy_run["vehicle.crankSpeed"])
    assert np.array_equal(points["time"], fmpy_run["time"])


def test_compares_every_column_at_every_communication_point(fmpy_run, tmp_path):
    path = tmp_path / "same.mat"
    write_result(path, fmpy_run, {}, before=1.0)
    c = omsimulator_result.compare(path)
    assert c["differing_columns"] == {} and c["columns"] == len(fmpy_run) - 1
    assert c["final"]["omsimulator.crankSpeed"] == c["final"]["fmpy.crankSpeed"] == fmpy_run["vehicle.crankSpeed"][-1]
    assert c["communication_points"] == 51 and c["t_end_s"] == 0.05
    # One value one ulp off is found.
    off = dict(fmpy_run)
    off["motor.crankTorque"] = off["motor.crankTorque"].copy()
    off["motor.crankTorque"][17] = np.nextafter(off["motor.crankTorque"][17], np.inf)
    write_result(tmp_path / "off.mat", off, {}, before=0.0)
    assert list(omsimulator_result.compare(tmp_path / "off.mat")["differing_columns"]) == ["motor.crankTorque"]
