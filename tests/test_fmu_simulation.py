"""Simulations through fmpy.simulate_fmu: prescribed speed against the library's cycle
means, a torque-driven run with an input signal, and the default experiment against the
checked-in reference result."""

import pathlib

import numpy as np
from fmpy import simulate_fmu

ROOT = pathlib.Path(__file__).resolve().parent.parent
F = 3.5  # default flappingFrequency [Hz]


def test_prescribed_speed_reproduces_the_constant_speed_cycle_means(fmu_path, cycle_means):
    period = 1.0 / F
    r = simulate_fmu(fmu_path, start_values={"prescribedSpeed": True}, stop_time=period,
                     output_interval=period / 360)
    assert len(r) == 361
    # Samples k = 0..359 are the library's crank angles 2 pi k / 360 (up to rounding).
    lift, thrust = r["lift"][:360].mean(), r["thrust"][:360].mean()
    assert np.isclose(lift, cycle_means["mean_lift"], rtol=1e-9, atol=0)
    assert np.isclose(thrust, cycle_means["mean_thrust"], rtol=1e-9, atol=0)
    assert np.isclose(r["loadTorque"][:360].mean(), cycle_means["mean_load"], rtol=1e-9)
    assert np.allclose(r["crankSpeed"], 2 * np.pi * F)


def test_torque_driven_run_follows_the_input_signal(fmu_path):
    t = np.linspace(0, 2, 201)
    torque = 0.07 + 0.03 * np.sin(2 * np.pi * t)
    signal = np.array(list(zip(t, torque)), dtype=[("time", np.float64), ("crankTorque", np.float64)])
    r = simulate_fmu(fmu_path, input=signal, stop_time=2.0, output_interval=1e-3,
                     output=["crankTorque", "loadTorque", "crankAngle", "crankSpeed", "lift", "thrust"])
    # The input reaches the FMU: the interpolated signal, applied at the communication points.
    u = np.interp(r["time"], t, torque)
    assert np.max(np.abs(r["crankTorque"] - u)) < 2e-4
    # Torque-driven, the load torque balances the applied torque at every sample, also where
    # the acceleration sits on a strip's stall jump (the model's Filippov blend; measured
    # max 1.3e-13 N m on ~0.07 N m).
    d = np.abs(r["loadTorque"] - r["crankTorque"])
    assert d.max() < 1e-9, d.max()
    assert r["crankAngle"][-1] > 2 * np.pi, "the crank keeps turning under ~0.07 N m"
    assert np.all(np.isfinite(r["lift"])) and np.all(np.isfinite(r["thrust"]))


def test_default_experiment_matches_the_reference_result(fmu_path):
    ref = np.genfromtxt(ROOT / "tests" / "reference" / "FlappingWing_ref.csv", delimiter=",", names=True)
    r = simulate_fmu(fmu_path, output_interval=1e-3)  # DefaultExperiment: 0..2 s, step 1 ms
    assert np.isclose(r["time"][-1], 2.0)
    every = int(round((ref["time"][1] - ref["time"][0]) / 1e-3))
    sim = r[::every]
    assert len(sim) == len(ref)
    for name in ref.dtype.names:
        # Same code, same steps: agreement to rounding; tolerances allow another libm.
        assert np.allclose(sim[name], ref[name], rtol=1e-7, atol=1e-10), (
            f"{name} differs from the reference; if the model changed on purpose, regenerate it with "
            "`cargo run --release -p packaging -- --write-reference tests/reference/FlappingWing_ref.csv`")


# Model exchange (fmpy's CVode) against co-simulation (the FMU's Dormand-Prince), both at
# relative tolerance 1e-9 (fmpy passes it to CVode, with absolute tolerances 1e-9 times the
# nominals 1, 10, 1, 1; and to fmi2SetupExperiment, where it becomes rtol 1e-9, atol 1e-11).
# Measured against a co-simulation at 1e-12, the crank angle after 2 s (46 rad) is off by
# 2.1e-6 rad (CS) and 2.9e-7 rad (ME); ME and CS differ by at most 4.1e-6 rad over the run
# and by 2.6e-7 J / 6.5e-7 J in crankWork / aeroWork. The stall jumps of the right-hand side
# keep this above the tolerance times the angle (5e-8 rad): CVode and Dormand-Prince step
# across them differently. The bounds leave a factor of about 5 to 8.
OUT = ["crankAngle", "crankSpeed", "crankWork", "aeroWork"]


def _me_and_cs(fmu_path, start_values):
    kw = dict(relative_tolerance=1e-9, start_values=start_values, stop_time=2.0, output_interval=1e-3, output=OUT)
    me = simulate_fmu(fmu_path, fmi_type="ModelExchange", solver="CVode", **kw)
    cs = simulate_fmu(fmu_path, fmi_type="CoSimulation", **kw)
    assert len(me) == len(cs) == 2001
    return me, cs


def test_model_exchange_agrees_with_co_simulation_torque_driven(fmu_path):
    me, cs = _me_and_cs(fmu_path, {})
    assert np.max(np.abs(me["crankAngle"] - cs["crankAngle"])) < 2e-5
    assert abs(me["crankAngle"][-1] - cs["crankAngle"][-1]) < 2e-5
    assert np.max(np.abs(me["crankWork"] - cs["crankWork"])) < 5e-6
    assert np.max(np.abs(me["aeroWork"] - cs["aeroWork"])) < 5e-6
    assert cs["crankAngle"][-1] > 40.0


# Prescribed speed: the angle's derivative is the constant 2 pi f in both, so the angles agree
# to rounding (measured 4.5e-13 rad); the works integrate loadTorque*w and aeroPower, which
# vary within a cycle (measured ME - CS 1.9e-6 J on 2.76 J; bound 1e-5 J).
def test_model_exchange_agrees_with_co_simulation_prescribed_speed(fmu_path):
    me, cs = _me_and_cs(fmu_path, {"prescribedSpeed": True})
    w = 2 * np.pi * F
    assert np.max(np.abs(me["crankAngle"] - w * me["time"])) < 1e-9
    assert np.max(np.abs(me["crankAngle"] - cs["crankAngle"])) < 1e-9
    assert np.all(me["crankSpeed"] == w) and np.all(cs["crankSpeed"] == w)
    assert np.max(np.abs(me["crankWork"] - cs["crankWork"])) < 1e-5
    assert np.max(np.abs(me["aeroWork"] - cs["aeroWork"])) < 1e-5
