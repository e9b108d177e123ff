"""Bad calls get fmi2Error and a logged message that says what was expected. Every fmi2Error
puts the instance in the error state (FMI 2.0.4, 2.1.3): only the calls the state table
allows there succeed until fmi2Reset or fmi2SetFMUstate leaves it."""

import math

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import FMU2Model, FMU2Slave

ERROR = 3


def test_wrong_call_order_is_an_error_with_a_message(slave):
    s = slave()
    with pytest.raises(FMICallException) as e:
        s.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    assert e.value.status == ERROR
    assert "fmi2DoStep: not allowed in state Instantiated; allowed in: StepComplete" in s.text()
    with pytest.raises(FMICallException):
        s.fmu.enterInitializationMode()
    assert "fmi2EnterInitializationMode: not allowed in state Error" in s.text()
    s.fmu.reset()
    with pytest.raises(FMICallException):
        s.fmu.exitInitializationMode()
    assert "fmi2ExitInitializationMode: not allowed in state Instantiated" in s.text()
    s.fmu.reset()
    s.init()


def test_bad_value_reference(slave):
    s = slave()
    s.init()
    with pytest.raises(FMICallException) as e:
        s.fmu.getReal([99])
    assert e.value.status == ERROR
    assert "fmi2GetReal: value reference 99 is not a Real variable; valid references are" in s.text()
    s.fmu.getReal([s.vr["lift"]])  # the get functions stay allowed in the error state
    s.fmu.reset()
    s.init()
    with pytest.raises(FMICallException):
        s.fmu.setReal([s.vr["lift"]], [1.0])
    assert "`lift` (value reference" in s.text() and "is an output" in s.text()
    s.fmu.reset()
    s.init()
    with pytest.raises(FMICallException):
        s.fmu.setReal([s.vr["wingChord"]], [0.2])
    assert "cannot be set in state StepComplete" in s.text()


def test_nan_parameter_is_refused_at_exit_initialization_mode(slave):
    s = slave()
    s.fmu.setupExperiment(startTime=0.0)
    s.fmu.setReal([s.vr["wingChord"]], [math.nan])
    s.fmu.enterInitializationMode()
    with pytest.raises(FMICallException) as e:
        s.fmu.exitInitializationMode()
    assert e.value.status == ERROR
    assert "`wingChord` (model field aero.chord)" in s.text() and "finite" in s.text()


def test_bad_steps(slave):
    s = slave()
    s.init()
    with pytest.raises(FMICallException):
        s.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=0.0)
    assert "communicationStepSize must be > 0" in s.text()
    s.fmu.reset()
    s.init()
    with pytest.raises(FMICallException):
        s.fmu.doStep(currentCommunicationPoint=0.5, communicationStepSize=1e-3)
    assert "currentCommunicationPoint 0.5 does not match the instance's time 0" in s.text()


def test_unknown_log_category(slave):
    s = slave()
    with pytest.raises(FMICallException):
        s.fmu.setDebugLogging(True, ["logNoSuchThing"])
    assert "unknown log category `logNoSuchThing`" in s.text()
    s.fmu.setDebugLogging(True, ["logEvents"])  # allowed in the error state
    s.fmu.reset()
    s.init()
    assert any(cat == "logEvents" and "initialised" in m for _, cat, m in s.messages)


def test_model_exchange_instantiates_and_wrong_guid_is_refused(model_description, unzipped):
    md = model_description
    me = FMU2Model(guid=md.guid, unzipDirectory=unzipped, modelIdentifier="FlappingWing", instanceName="me")
    me.instantiate()
    me.setupExperiment(startTime=0.0)
    me.enterInitializationMode()
    with pytest.raises(FMICallException) as e:
        me.enterContinuousTimeMode()  # only from EventMode
    assert e.value.status == ERROR
    me.reset()
    me.setupExperiment(startTime=0.0)
    me.enterInitializationMode()
    me.exitInitializationMode()
    assert me.newDiscreteStates() == (False, False, False, False, False, 0.0)
    me.enterContinuousTimeMode()
    assert me.completedIntegratorStep() == (False, False)
    me.terminate()
    me.freeInstance()
    wrong = FMU2Slave(guid="{00000000-0000-0000-0000-000000000000}", unzipDirectory=unzipped,
                      modelIdentifier="FlappingWing", instanceName="wrong")
    with pytest.raises(Exception, match="Failed to instantiate"):
        wrong.instantiate()


def test_failed_integration_is_discarded_with_the_last_successful_time(slave):
    from fmpy.fmi2 import fmi2LastSuccessfulTime
    s = slave()
    s.init()
    s.fmu.setReal([s.vr["crankTorque"]], [1e12])  # far beyond what the step limit can follow
    with pytest.raises(FMICallException) as e:
        s.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=10.0)
    assert e.value.status == 2  # fmi2Discard
    t = s.fmu.getRealStatus(fmi2LastSuccessfulTime)
    assert 0.0 < t < 10.0
    assert "fmi2DoStep: integration from t = 0 s to 10 s failed" in s.text()
    s.fmu.terminate()


def test_the_error_state_allows_only_the_table_and_set_fmu_state_leaves_it(slave):
    from fmpy.fmi2 import fmi2PendingStatus
    s = slave()
    s.init()
    saved = s.fmu.getFMUstate()
    with pytest.raises(FMICallException):
        s.fmu.setReal([s.vr["crankTorque"]], [math.nan])
    assert "input `crankTorque` must be finite" in s.text()
    for call in (lambda: s.fmu.doStep(0.0, 1e-3), s.fmu.terminate,
                 lambda: s.fmu.setReal([s.vr["crankTorque"]], [0.0])):
        with pytest.raises(FMICallException) as e:
            call()
        assert e.value.status == ERROR
    assert "not allowed in state Error" in s.text()
    s.get("lift")  # diagnosis is allowed
    s.fmu.setFMUstate(saved)  # back to StepComplete
    s.fmu.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    with pytest.raises(FMICallException) as e:
        s.fmu.getStatus(fmi2PendingStatus)
    assert e.value.status == 2  # fmi2Discard (section 4.2.3): no asynchronous step
    s.fmu.doStep(currentCommunicationPoint=1e-3, communicationStepSize=1e-3)
    s.fmu.freeFMUstate(saved)
