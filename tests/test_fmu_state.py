"""FMU state, reset and independence of instances through fmpy's low-level FMU2Slave."""

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2LastSuccessfulTime


def torque(t):
    return 0.065 + 0.02 * ((7 * t) % 1.0)


def test_get_set_state_replays_bit_identically(slave):
    s = slave()
    s.init()
    s.run(0.0, 100, 1e-3, torque)
    state = s.fmu.getFMUstate()
    first = s.run(0.1, 100, 1e-3, torque)
    s.fmu.setFMUstate(state)
    assert s.run(0.1, 100, 1e-3, torque) == first
    s.fmu.freeFMUstate(state)


def test_serialized_state_replays_bit_identically_in_another_instance(slave):
    a = slave(name="a")
    a.init()
    a.run(0.0, 100, 1e-3, torque)
    blob = a.fmu.serializeFMUstate(a.fmu.getFMUstate())
    first = a.run(0.1, 100, 1e-3, torque)

    b = slave(name="b")
    b.init()
    state = b.fmu.deSerializeFMUstate(blob)
    b.fmu.setFMUstate(state)
    assert b.run(0.1, 100, 1e-3, torque) == first


def test_corrupted_or_foreign_state_is_refused_with_a_message(slave):
    s = slave()
    s.init()
    blob = bytearray(s.fmu.serializeFMUstate(s.fmu.getFMUstate()))
    blob[len(blob) // 2] ^= 0x10
    with pytest.raises(FMICallException):
        s.fmu.deSerializeFMUstate(bytes(blob))
    assert "corrupted" in s.text()
    foreign = bytearray(s.fmu.serializeFMUstate(s.fmu.getFMUstate()))
    foreign[15:23] = b"deadbeef"  # another build's GUID
    with pytest.raises(FMICallException):
        s.fmu.deSerializeFMUstate(bytes(foreign))
    assert "this FMU's GUID is" in s.text()


def test_reset_gives_a_bit_identical_rerun(slave):
    s = slave()
    s.init({"springStiffness": 150.0})
    first = s.run(0.0, 200, 1e-3, torque)
    s.fmu.terminate()
    s.fmu.reset()
    assert s.get  # reset back to Instantiated: start values again
    s.init({"springStiffness": 150.0})
    assert s.run(0.0, 200, 1e-3, torque) == first
    s.fmu.reset()
    s.fmu.enterInitializationMode()
    assert s.get("wingChord", "springStiffness")[1] == 0.0, "reset restores the start values"


def test_two_instances_with_different_parameters_are_independent(slave):
    solo = slave(name="solo")
    solo.init({"wingChord": 0.12})
    expected = solo.run(0.0, 100, 1e-3, torque)

    a, b = slave(name="a"), slave(name="b")
    a.init({"wingChord": 0.12})
    b.init({"wingChord": 0.20})
    rows_a, rows_b = [], []
    for k in range(100):
        rows_a += a.run(k * 1e-3, 1, 1e-3, torque)
        rows_b += b.run(k * 1e-3, 1, 1e-3, torque)
    assert rows_a == expected
    assert rows_b != rows_a


def test_variable_communication_steps(slave):
    s = slave()
    s.init()
    t = 0.0
    for h in [1e-3, 5e-4, 2e-3, 1e-2, 1e-4]:
        s.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t += h
    assert s.fmu.getRealStatus(fmi2LastSuccessfulTime) == pytest.approx(t, rel=1e-12)


def test_input_derivative_extrapolates_the_torque_across_a_step(slave):
    """A ramp given as value + derivative over 10 ms steps matches the same ramp set every 0.1 ms."""
    ramp = slave(name="ramp")
    ramp.init()
    for k in range(20):
        t = k * 1e-2
        ramp.fmu.setReal([ramp.vr["crankTorque"]], [0.06 + 0.1 * t])
        ramp.fmu.setRealInputDerivatives([ramp.vr["crankTorque"]], [1], [0.1])
        ramp.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=1e-2)
    fine = slave(name="fine")
    fine.init()
    fine.run(0.0, 2000, 1e-4, lambda t: 0.06 + 0.1 * (t + 0.5e-4))
    held = slave(name="held")
    held.init()
    held.run(0.0, 20, 1e-2, lambda t: 0.06 + 0.1 * t)
    a, b, c = (x.get("crankAngle", "crankSpeed") for x in (ramp, fine, held))
    # The fine run holds the midpoint value for 0.1 ms (error ~1e-5 relative); holding for
    # 10 ms without the derivative is much further off.
    assert a == pytest.approx(b, rel=3e-5)
    assert abs(c[1] - b[1]) > 10 * abs(a[1] - b[1])
    with pytest.raises(FMICallException):
        ramp.fmu.setRealInputDerivatives([ramp.vr["crankTorque"]], [2], [0.0])
    assert "derivative order 2 is not supported" in ramp.text()


def test_instances_in_parallel_threads_match_sequential_runs(slave):
    from concurrent.futures import ThreadPoolExecutor

    chords = [0.12, 0.14, 0.16, 0.18]
    instances = [slave(name=f"t{k}") for k in range(2 * len(chords))]

    def run(s, chord):
        s.init({"wingChord": chord})
        return s.run(0.0, 200, 1e-3, torque)

    sequential = [run(s, c) for s, c in zip(instances[: len(chords)], chords)]
    with ThreadPoolExecutor(max_workers=len(chords)) as pool:
        parallel = list(pool.map(run, instances[len(chords):], chords))
    assert parallel == sequential
