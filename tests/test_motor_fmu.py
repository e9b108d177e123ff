"""The packaged DcMotorDrive FMU through fmpy: validation, archive, exported symbols, the
energy balance of its integrals, the stall torque against the motor crate's closed form,
the state-of-charge rate, the default experiment against the checked-in reference, and
model exchange (CVode) against co-simulation."""

import pathlib
import subprocess
import zipfile

import numpy as np
import pytest
from conftest import binaries_in
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.validation import validate_fmu

ROOT = pathlib.Path(__file__).resolve().parent.parent
ENERGIES = ["batteryEnergy", "batteryLoss", "copperLoss", "frictionLoss", "gearLoss", "shaftWork"]
# Default parameters (dc-motor-drive/README.md): N, eta, k_t, R_m, R_b, capacity, full-cell OCV.
N, ETA, KT, RM, RB, CAP, VOC = 45.0, 0.70, 2.67e-3, 1.1, 0.080, 0.240, 4.2


def constant(speed, throttle=0.843, stop=5.0):
    """A constant input signal for simulate_fmu."""
    return np.array([(0.0, speed, throttle), (stop, speed, throttle)],
                    dtype=[("time", np.float64), ("crankSpeed", np.float64), ("throttle", np.float64)])


def test_fmpy_validation_reports_no_problems(motor_fmu):
    assert validate_fmu(motor_fmu) == []


def test_archive_and_capabilities(motor_fmu):
    with zipfile.ZipFile(motor_fmu) as z:
        names = set(z.namelist())
        assert names - binaries_in(names, "DcMotorDrive") == {
            "modelDescription.xml",
            "model.png",
            "documentation/index.html",
            "documentation/DcMotorDrive_ref.csv",
        }
        assert z.read("modelDescription.xml") == (ROOT / "modelDescription" / "DcMotorDrive.xml").read_bytes()
    md = read_model_description(motor_fmu)
    assert md.coSimulation.modelIdentifier == md.modelExchange.modelIdentifier == "DcMotorDrive"
    assert [d.variable.derivative.name for d in md.derivatives] == ["stateOfCharge"] + ENERGIES
    starts = {v.name: v.start for v in md.modelVariables}
    assert float(starts["throttle"]) == 0.843 and float(starts["crankSpeed"]) == 0.0
    assert int(starts["batteryCells"]) == 1 and float(starts["batteryCapacity"]) == CAP
    units = {u.name: u for u in md.unitDefinitions}
    assert float(units["A.h"].baseUnit.factor) == 3600.0


def exported(fmu, directory, identifier):
    extract(fmu, str(directory))
    so = directory / "binaries" / "linux64" / f"{identifier}.so"
    out = subprocess.run(["nm", "-D", "--defined-only", str(so)], check=True, capture_output=True, text=True).stdout
    return {line.split()[-1] for line in out.splitlines() if line.strip()}


def test_the_fmi2_and_fmi3_functions_are_exported(motor_fmu, fmu_path, tmp_path):
    """Exactly the 44 FMI 2.0 and 75 FMI 3.0 functions, the same set as the vehicle's FMU
    (whose test lists the FMI 2.0 ones by name): nothing of the vehicle leaks in, nothing is
    missing."""
    symbols = exported(motor_fmu, tmp_path / "drive", "DcMotorDrive")
    assert len([s for s in symbols if s.startswith("fmi2")]) == 44, sorted(symbols)
    assert len([s for s in symbols if s.startswith("fmi3")]) == 75, sorted(symbols)
    assert len(symbols) == 119, sorted(symbols)
    assert symbols == exported(fmu_path, tmp_path / "wing", "FlappingWing")


def test_energy_integrals_balance_at_constant_crank_speed(motor_fmu):
    """5 s at crankSpeed 22 rad/s, throttle 0.843 (co-simulation, 1 ms steps): the integrals
    close to rounding (measured 4.8e-14 J on 13.7 J); the bound 1e-9 J is far above rounding and
    far below any missing term (the smallest, batteryLoss, is 0.17 J)."""
    r = simulate_fmu(motor_fmu, input=constant(22.0), stop_time=5.0, output_interval=1e-3)
    e = {n: r[n] for n in ENERGIES}
    residual = e["batteryEnergy"] - sum(e[n] for n in ENERGIES[1:])
    assert np.max(np.abs(residual)) < 1e-9, np.max(np.abs(residual))
    assert e["batteryEnergy"][-1] > 13.0 and e["batteryLoss"][-1] > 0.1
    # shaftWork integrates crankTorque * crankSpeed.
    work = np.trapezoid(r["crankTorque"] * 22.0, r["time"])
    assert np.isclose(e["shaftWork"][-1], work, rtol=1e-9)


def test_stall_torque_equals_the_closed_form(motor_fmu):
    """crankSpeed 0, full throttle, fresh battery: N eta k_t V_oc / (R_m + R_b) = 0.29936 N m."""
    r = simulate_fmu(motor_fmu, input=constant(0.0, 1.0, 0.1), stop_time=0.1, output_interval=1e-2)
    closed = N * ETA * KT * VOC / (RM + RB)
    assert abs(closed - 0.29935677966101687) < 1e-15
    assert np.isclose(r["crankTorque"][0], closed, rtol=1e-14, atol=0)
    assert np.all(r["shaftWork"] == 0.0) and np.all(r["frictionLoss"] == 0.0)


def test_state_of_charge_falls_at_battery_current_over_capacity(motor_fmu):
    r = simulate_fmu(motor_fmu, input=constant(22.0), stop_time=5.0, output_interval=1e-3,
                     output=["stateOfCharge", "batteryCurrent", "der(stateOfCharge)"])
    rate = -r["batteryCurrent"] / (3600 * CAP)
    assert np.allclose(r["der(stateOfCharge)"], rate, rtol=1e-14, atol=0)
    charge = np.trapezoid(r["batteryCurrent"], r["time"])
    drop = r["stateOfCharge"][0] - r["stateOfCharge"][-1]
    # Measured: drop 3.78e-3, agreement 3.8e-13 relative (the trapezoid's error).
    assert np.isclose(drop, charge / (3600 * CAP), rtol=1e-8), (drop, charge / (3600 * CAP))


def test_default_experiment_matches_the_reference_result(motor_fmu):
    ref = np.genfromtxt(ROOT / "tests" / "reference" / "DcMotorDrive_ref.csv", delimiter=",", names=True)
    r = simulate_fmu(motor_fmu, output_interval=1e-3)  # DefaultExperiment: 0..5 s, step 1 ms
    assert np.isclose(r["time"][-1], 5.0)
    sim = r[::10]
    assert len(sim) == len(ref)
    for name in ref.dtype.names:
        assert np.allclose(sim[name], ref[name], rtol=1e-9, atol=1e-12), (
            f"{name} differs from the reference; regenerate it with `cargo run --release -p packaging -- "
            "--model DcMotorDrive --write-reference tests/reference/DcMotorDrive_ref.csv`")


def test_model_exchange_agrees_with_co_simulation(motor_fmu):
    """fmpy's CVode (relative tolerance 1e-9) against the FMU's own Dormand-Prince, 5 s at
    22 rad/s and full throttle. Measured: batteryEnergy differs by 1.2e-8 J (of 16 J),
    stateOfCharge by 1.5e-12; CVode's integrals balance to 7e-15 J (the identity is linear)."""
    u = constant(22.0, 1.0)
    cs = simulate_fmu(motor_fmu, input=u, stop_time=5.0, output_interval=1e-2)
    me = simulate_fmu(motor_fmu, fmi_type="ModelExchange", input=u, stop_time=5.0, output_interval=1e-2,
                      relative_tolerance=1e-9)
    for n in ["stateOfCharge", "crankTorque"] + ENERGIES:
        assert np.allclose(me[n], cs[n], rtol=1e-6, atol=1e-9), (n, np.max(np.abs(me[n] - cs[n])))
    residual = me["batteryEnergy"] - sum(me[n] for n in ENERGIES[1:])
    assert np.max(np.abs(residual)) < 1e-9, np.max(np.abs(residual))


def test_coupled_to_the_vehicle_flaps_near_three_and_a_half_hertz(motor_fmu, fmu_path):
    """A fixed-step Gauss-Jacobi master over 3 s (h = 1 ms): the vehicle's crankSpeed into the
    drive, the drive's crankTorque into the vehicle, driveInertia = reflectedInertia. At the
    start throttle the crank settles near 22 rad/s (measured mean over the last second
    21.56 rad/s), the work the vehicle receives equals the drive's shaftWork up to the
    one-step lag of the held inputs (measured 3.0e-5 J of 3.81 J), and the drive's integrals
    still close (2e-14 J)."""
    from fmpy.fmi2 import FMU2Slave

    def load(path, name):
        md = read_model_description(path)
        s = FMU2Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=md.coSimulation.modelIdentifier,
                      instanceName=name)
        s.instantiate()
        s.setupExperiment(startTime=0.0)
        s.enterInitializationMode()
        return s, {v.name: v.valueReference for v in md.modelVariables}

    drive, dv = load(motor_fmu, "drive")
    wing, wv = load(fmu_path, "wing")
    drive.exitInitializationMode()
    inertia, = drive.getReal([dv["reflectedInertia"]])
    assert np.isclose(inertia, N * N * 0.53e-7, rtol=1e-15)
    wing.setReal([wv["driveInertia"]], [inertia])
    wing.exitInitializationMode()
    h, speeds = 1e-3, []
    for k in range(3000):
        speed, = wing.getReal([wv["crankSpeed"]])
        drive.setReal([dv["crankSpeed"]], [speed])
        torque, = drive.getReal([dv["crankTorque"]])
        wing.setReal([wv["crankTorque"]], [torque])
        drive.doStep(k * h, h)
        wing.doStep(k * h, h)
        speeds.append(speed)
    e = drive.getReal([dv[n] for n in ENERGIES])
    crank_work, = wing.getReal([wv["crankWork"]])
    for s in (drive, wing):
        s.terminate()
        s.freeInstance()
    mean = np.mean(speeds[-1000:])
    assert 20.5 < mean < 23.0, mean
    assert abs(e[0] - sum(e[1:])) < 1e-9
    assert np.isclose(crank_work, e[5], rtol=1e-4), (crank_work, e[5])
