"""The vehicle FMU coupled with the DcMotorDrive FMU in libcosim (libcosimpy), from
cosim/OspSystemStructure.xml (fixedStep, h = 1 ms, throttle 0.843, from rest, 5 s), against
the library's monolithic reference and steady state, and against the fmpy master.

Skips, with the reason, while target/fmu/DcMotorDrive.fmu or libcosimpy is missing, or the
vehicle FMU has no work outputs yet.

libcosim's fixed-step algorithm steps every simulator, then transfers the outputs (a Jacobi
scheme): the vehicle gets the torque the motor computed at the previous crank speed, one step
late. Its coupling error is therefore larger than the fmpy master's Gauss-Seidel one (the
stand-in motor measured 0.17 % on the settled frequency and 0.5 % on the battery energy, against
0.03 % and 0.1 %); the bounds below are 0.5 % on the frequency and 1 % on the battery energy
against the monolithic run, 2.5e-3 of the battery energy on the energy balance. The fmpy master
with the same Jacobi scheme reproduces libcosim to rounding (1e-9 relative).
"""

import importlib.util
import sys
from pathlib import Path

import numpy as np
import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "cosim"))
import common  # noqa: E402
import fmpy_master  # noqa: E402


def _skip_reason():
    if importlib.util.find_spec("libcosimpy") is None:
        return "libcosimpy is not installed (pip install -r requirements.txt)"
    if not common.MOTOR_FMU.exists():
        return f"{common.MOTOR_FMU} does not exist yet (the DcMotorDrive FMU is built by packaging once it lands)"
    if not common.VEHICLE_FMU.exists():
        return f"{common.VEHICLE_FMU} is missing: run `cargo run --release -p packaging`"
    from fmpy import read_model_description

    names = {v.name for v in read_model_description(str(common.VEHICLE_FMU)).modelVariables}
    if not {"crankWork", "aeroWork"} <= names:
        return "the vehicle FMU has no crankWork/aeroWork outputs yet"
    return None


REASON = _skip_reason()
pytestmark = pytest.mark.skipif(REASON is not None, reason=str(REASON))


@pytest.fixture(scope="module")
def library():
    return common.library_steady_state(common.THROTTLE)


@pytest.fixture(scope="module")
def coupled():
    import libcosim_run

    table, info = libcosim_run.run()
    return table, info, common.analyse(table)


def test_system_structure_matches_the_delivered_run():
    import libcosim_run

    cfg = libcosim_run.read_config(libcosim_run.CONFIG)
    assert cfg["step"] == common.STEP
    assert cfg["initial"][("motor", "throttle")] == common.THROTTLE
    assert cfg["initial"][("vehicle", "crankSpeedStart")] == 0.0
    assert set(cfg["simulators"]) == {"vehicle", "motor"}
    inertia = libcosim_run.check_inertia(cfg)
    assert abs(inertia["relative_difference"]) < 1e-9, inertia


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


def test_agrees_with_the_fmpy_master(coupled):
    table, _, a = coupled
    jac, _ = fmpy_master.run(scheme="jacobi")
    gs, _ = fmpy_master.run(scheme="gauss-seidel")
    # Same scheme, same FMUs: the same states and integrals up to rounding differences that
    # the dynamics amplify. Measured with the real FMUs: the first differences appear at
    # 1e-13 relative within two steps (libcosim's time arithmetic or call order; not
    # pinned down) and grow through the stall switches to 3.0e-8 (crank angle), 4.8e-8
    # (works), 8.5e-8 (battery energy) and 1.6e-6 (crank speed, the most sensitive) of each
    # variable's peak after 5 s; 1e-5 bounds that growth while a wrong connection or scheme
    # is off by orders of magnitude more (Gauss-Seidel vs Jacobi: 1.4e-3 in the frequency). Outputs that
    # depend on the current input (torques, lift) are recorded before the transfer by
    # libcosim's observer and after it by the fmpy master, so they are not compared.
    for name in ("vehicle.crankAngle", "vehicle.crankSpeed", "vehicle.crankWork", "vehicle.aeroWork",
                 "motor.stateOfCharge", "motor.batteryEnergy", "motor.shaftWork"):
        scale = np.abs(jac[name]).max()
        assert np.abs(table[name] - jac[name]).max() <= 1e-5 * scale, name
    # Gauss-Seidel differs by the coupling error only.
    b = common.analyse(gs)
    assert abs(a["settled"]["frequency_Hz"] / b["settled"]["frequency_Hz"] - 1) < 5e-3
    assert abs(a["energy"]["battery_energy_J"] / b["energy"]["battery_energy_J"] - 1) < 1e-2
