"""The SSP package of the coupled vehicle (target/ssp/FlappingVehicle.ssp: the vehicle FMU
and the DcMotorDrive FMU) run by the fmpy master of cosim/fmpy_master.py (Gauss-Seidel,
h = 1 ms, throttle 0.843, from rest, 5 s), against the library's monolithic reference and
steady state (`flapping-design drive`).

Fails while the package does not exist (the `ssp_package` fixture of conftest.py).

Tolerances (cosim/README.md and docs/coupling.md give the measured values):
- Energy balance. battery energy - (aero work + losses + stored change) splits exactly into
  the motor's own balance, the vehicle's own balance (each closes to its integrator's
  accuracy) and the coupling error shaftWork - crankWork: the motor sees the crank speed only
  at communication points and the vehicle sees a torque held over the step, so the two works
  differ by O(h). Bound: 1e-3 of the battery energy for the total, 1e-6 for the two FMUs'
  own balances.
- Frequency: the co-simulation's O(h) coupling error, bound 1e-3 relative to the monolithic
  settled frequency; 1 % to the constant-speed steady state f*, which neglects the speed
  ripple (the monolithic run settles 0.45 % below f*).
"""

import json

import numpy as np
import pytest

from cosim import common, fmpy_master, ssp

pytestmark = pytest.mark.usefixtures("ssp_package")


@pytest.fixture(scope="module")
def library():
    return common.library_steady_state(ssp.read().parameters()[("motor", "throttle")])


@pytest.fixture(scope="module")
def coupled():
    table, info = fmpy_master.run(scheme="gauss-seidel")
    return table, info, common.analyse(table)


def test_energy_balance_closes_to_the_coupling_error(coupled):
    table, info, a = coupled
    e = a["energy"]
    eb = e["battery_energy_J"]
    assert 10.0 < eb < 20.0, eb
    parts = (e["motor_residual_J"], e["coupling_residual_J"], e["vehicle_residual_J"])
    assert abs(sum(parts) - e["residual_J"]) < 1e-12 * eb
    # Each FMU balances its own energy to its integrator's accuracy.
    assert abs(e["motor_residual_J"]) < 1e-6 * eb, e
    assert abs(e["vehicle_residual_J"]) < 1e-6 * eb, e
    # The coupling error is the held-value error the master makes (within 10 %).
    assert abs(e["coupling_residual_J"] - e["coupling_estimate_J"]) < 0.1 * abs(e["coupling_estimate_J"]), e
    # The whole balance: the coupling error dominates.
    assert abs(e["residual_J"]) < 1e-3 * eb, e
    # Every loss is positive and the battery delivered energy at every step.
    assert all(v > 0 for v in e["losses_J"].values())
    assert (table["motor.batteryEnergy"][1:] > 0).all()


def test_settles_to_the_library_steady_state(coupled, library):
    _, _, a = coupled
    s = a["settled"]
    mono = library["monolithic"]["settled"]
    f_star = library["steady_state"]["frequency_Hz"]
    assert s["revolutions"] >= 3
    assert abs(s["frequency_Hz"] / mono["frequency_Hz"] - 1) < 1e-3, (s, mono)
    assert abs(s["frequency_Hz"] / f_star - 1) < 1e-2, (s, f_star)
    assert abs(s["mean_lift_N"] / mono["mean_lift_N"] - 1) < 1e-2, (s, mono)
    assert abs(s["mean_thrust_N"] / mono["mean_thrust_N"] - 1) < 2e-2, (s, mono)
    eb_mono = library["monolithic"]["battery_energy_J"]
    assert abs(a["energy"]["battery_energy_J"] / eb_mono - 1) < 5e-3


def test_start_values_are_the_packages(coupled):
    _, info, _ = coupled
    starts = {f"{a}.{b}": v for (a, b), v in ssp.read().parameters().items()}
    assert info["start_values"] == starts
    assert info["step_s"] == 1e-3 and info["t_end_s"] == 5.0


def test_a_start_value_of_an_unknown_component_is_refused():
    with pytest.raises(KeyError, match="nosuch.throttle"):
        fmpy_master.run(parameters={"nosuch.throttle": 0.5}, t_end=0.01)
    with pytest.raises(KeyError, match="no variables"):
        fmpy_master.run(parameters={"motor.nosuch": 0.5}, t_end=0.01)


def test_the_tolerance_reaches_the_fmus(tmp_path):
    """`tolerance` is passed to every FMU's fmi2SetupExperiment: 1e-8, the FMUs' own default,
    runs bit for bit as none (the run OMSimulator's `--tolerance=1e-8` matches, docs/coupling.md);
    1e-4 (OMSimulator's command-line default) changes the run."""
    t_end = 0.5
    none, info = fmpy_master.run(t_end=t_end)
    same, info8 = fmpy_master.run(t_end=t_end, tolerance=1e-8)
    coarse, _ = fmpy_master.run(t_end=t_end, tolerance=1e-4)
    assert info["tolerance"] is None and info8["tolerance"] == 1e-8
    for k in none:
        assert np.array_equal(none[k], same[k]), k
    assert not np.array_equal(none["vehicle.crankSpeed"], coarse["vehicle.crankSpeed"])
    # The command line's --tolerance.
    fmpy_master.main(["--tolerance", "1e-4", "--t-end", "1", "--out", str(tmp_path)])
    assert json.loads((tmp_path / "fmpy.json").read_text())["run"]["tolerance"] == 1e-4
