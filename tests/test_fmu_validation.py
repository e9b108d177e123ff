"""The packaged FMU as a host sees it before simulating: fmpy's validation, the archive's
contents and the exported symbols."""

import pathlib
import subprocess
import zipfile

from conftest import binaries_in
from fmpy.validation import validate_fmu

ROOT = pathlib.Path(__file__).resolve().parent.parent


def test_fmpy_validation_reports_no_problems(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_archive_contents(fmu_path):
    with zipfile.ZipFile(fmu_path) as z:
        names = set(z.namelist())
        binaries = binaries_in(names, "FlappingWing")
        assert names - binaries == {
            "modelDescription.xml",
            "model.png",
            "documentation/index.html",
            "documentation/FlappingWing_ref.csv",
        }
        checked_in = (ROOT / "modelDescription" / "modelDescription.xml").read_bytes()
        assert z.read("modelDescription.xml") == checked_in


def test_capabilities(model_description):
    cs = model_description.coSimulation
    me = model_description.modelExchange
    assert cs.modelIdentifier == me.modelIdentifier == "FlappingWing"
    assert me.canGetAndSetFMUstate and me.canSerializeFMUstate
    assert model_description.numberOfEventIndicators == 0
    states = [d.variable.derivative.name for d in model_description.derivatives]
    assert states == ["crankAngle", "crankSpeed", "crankWork", "aeroWork"]
    assert cs.canHandleVariableCommunicationStepSize
    assert cs.canGetAndSetFMUstate
    assert cs.canSerializeFMUstate
    assert cs.canInterpolateInputs
    exp = model_description.defaultExperiment
    assert (float(exp.startTime), float(exp.stopTime), float(exp.stepSize)) == (0.0, 2.0, 0.001)


def test_contract_names_are_present(model_description):
    names = {v.name for v in model_description.modelVariables}
    contract = """crankTorque prescribedSpeed flappingFrequency crankLength couplerLength rockerLength
    wingLength pivotX pivotY crankMass couplerMass rockerMass wingMass driveInertia wingChord
    flightSpeed airDensity flappingAxisAngle twistRate strips suctionEfficiency springStiffness
    springFreeLength springAttachment crankAngleStart crankSpeedStart crankAngle crankSpeed
    couplerAngleRight rockerAngleRight couplerAngleLeft rockerAngleLeft flapAngleRight flapAngleLeft
    lift thrust liftRight liftLeft thrustRight thrustLeft aeroTorque springTorque inertiaTorque
    gravityTorque loadTorque crankPower aeroPower kineticEnergy potentialEnergy""".split()
    assert set(contract) <= names, set(contract) - names


def test_the_fmi2_and_fmi3_functions_are_exported(unzipped):
    """The 44 FMI 2.0 functions and the 75 of fmi3Functions.h (the same binary serves the FMI
    3.0 FMU; fmi_check::harness lists the 3.0 names), nothing else."""
    so = pathlib.Path(unzipped) / "binaries" / "linux64" / "FlappingWing.so"
    out = subprocess.run(["nm", "-D", "--defined-only", str(so)], check=True, capture_output=True, text=True).stdout
    symbols = {line.split()[-1] for line in out.splitlines() if line.strip()}
    fmi2 = """GetTypesPlatform GetVersion SetDebugLogging Instantiate FreeInstance SetupExperiment
    EnterInitializationMode ExitInitializationMode Terminate Reset GetReal GetInteger GetBoolean
    GetString SetReal SetInteger SetBoolean SetString GetFMUstate SetFMUstate FreeFMUstate
    SerializedFMUstateSize SerializeFMUstate DeSerializeFMUstate GetDirectionalDerivative
    EnterEventMode NewDiscreteStates EnterContinuousTimeMode CompletedIntegratorStep SetTime
    SetContinuousStates GetDerivatives GetEventIndicators GetContinuousStates
    GetNominalsOfContinuousStates SetRealInputDerivatives GetRealOutputDerivatives DoStep
    CancelStep GetStatus GetRealStatus GetIntegerStatus GetBooleanStatus GetStringStatus""".split()
    three = {x for x in symbols if x.startswith("fmi3")}
    assert symbols - three == {"fmi2" + f for f in fmi2}
    assert len(three) == 75 and {"fmi3InstantiateCoSimulation", "fmi3InstantiateModelExchange",
                                 "fmi3DoStep", "fmi3EnterConfigurationMode"} <= three
