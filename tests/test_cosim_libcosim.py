"""The SSP package of the coupled vehicle (target/ssp/FlappingVehicle.ssp) in libcosim
(libcosimpy's `CosimExecution.from_ssp_file`: fixedStep, h = 1 ms, throttle 0.843, from rest,
5 s), against the library's monolithic reference and steady state, and against the fmpy master.

Fails while the package is missing (the `ssp_package` fixture of conftest.py); skips while
libcosimpy is not installed.

libcosim's fixed-step algorithm steps every simulator, then transfers the outputs (a Jacobi
scheme): the vehicle gets the torque the motor computed at the previous crank speed, one step
late. Its coupling error is therefore larger than the fmpy master's Gauss-Seidel one; the
bounds below are 0.5 % on the frequency and 1 % on the battery energy against the monolithic
run, 2.5e-3 of the battery energy on the energy balance. The fmpy master with the same Jacobi
scheme reproduces libcosim bit for bit (docs/coupling.md: the earlier 1.6e-6 difference was the
one-ulp driveInertia of the hand-kept OSP file).
"""

import importlib.util

import numpy as np
import pytest

from cosim import common, fmpy_master, ssp


pytestmark = [
    pytest.mark.skipif(importlib.util.find_spec("libcosimpy") is None,
                       reason="libcosimpy is not installed (pip install -r requirements.txt)"),
    pytest.mark.usefixtures("ssp_package"),
]


@pytest.fixture(scope="module")
def library():
    return common.library_steady_state(ssp.read().parameters()[("motor", "throttle")])


@pytest.fixture(scope="module")
def coupled():
    from cosim import libcosim_run

    table, info = libcosim_run.run()
    return table, info, common.analyse(table)


def test_runs_the_packages_experiment_and_start_values(coupled):
    table, info, _ = coupled
    system = ssp.read()
    assert info["step_s"] == system.step and info["t_end_s"] == system.stop_time
    assert len(table["time"]) == 5001
    # crankSpeedStart = 0 from the parameter set (the vehicle's default is 2 pi f).
    assert table["vehicle.crankSpeed"][0] == 0.0


def test_energy_balance_closes_to_the_coupling_error(coupled):
    _, _, a = coupled
    e = a["energy"]
    eb = e["battery_energy_J"]
    assert 10.0 < eb < 20.0, eb
    assert abs(e["motor_residual_J"]) < 1e-6 * eb, e
    assert abs(e["vehicle_residual_J"]) < 1e-6 * eb, e
    assert abs(e["residual_J"]) < 2.5e-3 * eb, e


def test_settles_to_the_library_steady_state(coupled, library):
    _, _, a = coupled
    s = a["settled"]
    mono = library["monolithic"]["settled"]
    f_star = library["steady_state"]["frequency_Hz"]
    assert s["revolutions"] >= 3
    assert abs(s["frequency_Hz"] / mono["frequency_Hz"] - 1) < 5e-3, (s, mono)
    assert abs(s["frequency_Hz"] / f_star - 1) < 1e-2, (s, f_star)
    assert abs(s["mean_lift_N"] / mono["mean_lift_N"] - 1) < 2e-2, (s, mono)
    assert abs(a["energy"]["battery_energy_J"] / library["monolithic"]["battery_energy_J"] - 1) < 1e-2


def test_agrees_with_the_fmpy_jacobi_master_bit_for_bit(coupled):
    """Same scheme, same FMUs, same start values (the package's): every state, integral and
    output that does not depend on the current input is identical at every step. libcosim's
    observer samples after the step and before the transfer, the fmpy master after the
    transfer, so libcosim's inputs at step k are the fmpy master's at step k - 1 exactly, and
    the outputs that depend on the input (torques, lift, powers) are not compared."""
    table, _, a = coupled
    jac, _ = fmpy_master.run(scheme="jacobi")
    for name in ("vehicle.crankAngle", "vehicle.crankSpeed", "vehicle.crankWork", "vehicle.aeroWork",
                 "vehicle.kineticEnergy", "motor.stateOfCharge", "motor.batteryEnergy", "motor.shaftWork",
                 "motor.batteryLoss", "motor.copperLoss", "motor.frictionLoss", "motor.gearLoss"):
        assert np.array_equal(table[name], jac[name]), name
    for name in ("vehicle.crankTorque", "motor.crankSpeed"):
        assert table[name][0] == jac[name][0], name
        assert np.array_equal(table[name][1:], jac[name][:-1]), name
    b = common.analyse(jac)
    assert a["settled"]["frequency_Hz"] == b["settled"]["frequency_Hz"]
    assert a["energy"]["battery_energy_J"] == b["energy"]["battery_energy_J"]


def test_one_ulp_of_drive_inertia_is_what_moved_the_crank_speed(coupled, tmp_path):
    """The package with the old OSP file's decimal 1.07325e-4 (one ulp above the drive's
    N^2 J_rotor): libcosim still equals the fmpy master given the same value, and the final
    crank speed moves, by 5.5e-14 relative (docs/coupling.md). (Before the FMU located the
    stall flips it moved by the 6e-7 that the earlier comparison had put down to libcosim: the
    integrator's steps straddled the flips, and one ulp changed which.)"""
    from cosim import libcosim_run

    table, _, _ = coupled
    variant = ssp.with_start_values(ssp.SSP, {"vehicle.driveInertia": 1.07325e-4}, tmp_path / "decimal.ssp")
    lib, _ = libcosim_run.run(variant)
    jac, _ = fmpy_master.run(variant, "jacobi")
    assert np.array_equal(lib["vehicle.crankSpeed"], jac["vehicle.crankSpeed"])
    moved = lib["vehicle.crankSpeed"][-1] / table["vehicle.crankSpeed"][-1] - 1
    assert 0 < abs(moved) < 1e-10, moved
