"""The vehicle FMU coupled with the DcMotorDrive FMU by the fmpy master of cosim/fmpy_master.py
(Gauss-Seidel, h = 1 ms, throttle 0.843, from rest, 5 s), against the library's monolithic
reference and steady state (`flapping-design drive`).

Skips, with the reason, while target/fmu/DcMotorDrive.fmu does not exist or the vehicle FMU
has no work outputs yet. The stand-in test at the end needs only the vehicle FMU.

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

import sys
from pathlib import Path

import pytest

ROOT = Path(__file__).resolve().parent.parent
sys.path.insert(0, str(ROOT / "cosim"))
import common  # noqa: E402
import fmpy_master  # noqa: E402


def _skip_reason():
    if not common.MOTOR_FMU.exists():
        return f"{common.MOTOR_FMU} does not exist yet (the DcMotorDrive FMU is built by packaging once it lands)"
    if not common.VEHICLE_FMU.exists():
        return f"{common.VEHICLE_FMU} is missing: run `cargo run --release -p packaging`"
    from fmpy import read_model_description

    names = {v.name for v in read_model_description(str(common.VEHICLE_FMU)).modelVariables}
    if not {"crankWork", "aeroWork"} <= names:
        return "the vehicle FMU has no crankWork/aeroWork outputs yet"
    return None


needs_fmus = pytest.mark.skipif(_skip_reason() is not None, reason=str(_skip_reason()))


@pytest.fixture(scope="module")
def library():
    return common.library_steady_state(common.THROTTLE)


@pytest.fixture(scope="module")
def coupled():
    table, info = fmpy_master.run(scheme="gauss-seidel")
    return table, info, common.analyse(table)


@needs_fmus
def test_energy_balance_closes_to_the_coupling_error(coupled):
    table, info, a = coupled
    e = a["energy"]
    eb = e["battery_energy_J"]
    assert 10.0 < eb < 20.0, eb
    assert info["work_outputs_integrated_by_master"] == []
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


@needs_fmus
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


@needs_fmus
def test_drive_inertia_is_the_motors_reflected_inertia(coupled):
    _, info, _ = coupled
    assert info["drive_inertia_kg_m2"] == pytest.approx(common.reflected_inertia_default(), rel=1e-12)


@pytest.mark.skipif(not common.VEHICLE_FMU.exists(), reason=f"{common.VEHICLE_FMU} is missing")
def test_master_with_the_stand_in_motor_follows_the_monolithic_run(library):
    """The master logic with the Python transcription of the motor crate in place of the FMU
    (runs before DcMotorDrive.fmu exists): same settled frequency as the monolithic run."""
    table, info = fmpy_master.run(scheme="gauss-seidel", motor_fmu=None)
    a = common.analyse(table)
    mono = library["monolithic"]["settled"]
    assert abs(a["settled"]["frequency_Hz"] / mono["frequency_Hz"] - 1) < 1e-3, (a, mono)
    assert abs(a["energy"]["motor_residual_J"]) < 1e-9 * a["energy"]["battery_energy_J"]
