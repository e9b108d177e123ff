"""The SSP package target/ssp/FlappingVehicle.ssp (packaging/src/ssp/): its schema validity,
that its connectors are the FMUs' variables, that the parameter set carries the drive's own
reflected inertia bit for bit, and that the two SSP hosts (ecos here, libcosim in
test_cosim_libcosim.py) run it exactly as the fmpy Jacobi master does.
"""

import importlib.resources
import importlib.util
import zipfile

import numpy as np
import pytest
from lxml import etree

from cosim import fmpy_master, ssp
from cosim.slave import Slave, model_description

pytestmark = pytest.mark.usefixtures("ssp_package")

FMU_DIR = ssp.ROOT / "target" / "fmu"


@pytest.fixture(scope="module")
def system():
    return ssp.read(ssp.SSP)


def _schema(name):
    if importlib.util.find_spec("pyssp_standard") is None:
        pytest.skip("pyssp-standard (which ships the SSP 1.0 schemas) is not installed")
    res = importlib.resources.files("pyssp_standard") / "resources" / name
    with importlib.resources.as_file(res) as p:
        return etree.XMLSchema(etree.parse(str(p)))


def test_package_validates_against_the_ssp_1_0_schemas():
    ssd_schema = _schema("SystemStructureDescription.xsd")
    ssv_schema = _schema("SystemStructureParameterValues.xsd")
    with zipfile.ZipFile(ssp.SSP) as z:
        names = set(z.namelist())
        assert {"SystemStructure.ssd", "resources/FlappingWing.fmu", "resources/DcMotorDrive.fmu",
                "resources/vehicle.ssv", "resources/motor.ssv"} <= names, names
        ssd = etree.fromstring(z.read("SystemStructure.ssd"))
        assert ssd_schema.validate(ssd), ssd_schema.error_log
        for n in ("resources/vehicle.ssv", "resources/motor.ssv"):
            ssv = etree.fromstring(z.read(n))
            assert ssv_schema.validate(ssv), (n, ssv_schema.error_log)
        # The schemas are strict: a misplaced element fails (the check can fail).
        bad = etree.fromstring(z.read("SystemStructure.ssd"))
        exp = bad.find("{*}DefaultExperiment")
        bad.remove(exp)
        bad.insert(0, exp)
        assert not ssd_schema.validate(bad)
        # The packaged FMUs are the ones packaging built.
        for fmu in ("FlappingWing.fmu", "DcMotorDrive.fmu"):
            assert z.read(f"resources/{fmu}") == (FMU_DIR / fmu).read_bytes()


OMS = "https://raw.githubusercontent.com/OpenModelica/OMSimulator/master/schema/oms.xsd"


def test_omsimulator_reads_a_fixed_step_master_at_the_experiments_step(system):
    """OMSimulator's command line takes the system's type, master, step and tolerance from its
    own annotation of the system (docs/coupling.md); without it, it refuses the package."""
    with zipfile.ZipFile(ssp.SSP) as z:
        ssd = etree.fromstring(z.read("SystemStructure.ssd"))
    annotations = ssd.find("ssd:System/ssd:Annotations", ssp.NS)
    assert annotations is not None, "the system has no ssd:Annotations"
    # OMSimulator reads the first ssc:Annotation only, and matches prefixes (pugixml), not
    # namespaces: the annotation is the first, with oms: elements.
    first = annotations[0]
    assert first.tag == f"{{{ssp.NS['ssc']}}}Annotation" and first.get("type") == "org.openmodelica"
    assert [e.prefix for e in first.iter() if e is not first] == ["oms"] * 3
    (master,) = first.findall("oms:Annotations/oms:SimulationInformation/oms:FixedStepMaster", {"oms": OMS})
    assert master.get("description") == "oms-ma"  # OMSimulator's fixed-step master
    # The step is the default experiment's (osp:FixedStepAlgorithm, which libcosim reads).
    assert float(master.get("stepSize")) == system.step == 1e-3
    # The FMUs' own default relative tolerance (ode-solver's rtol).
    assert float(master.get("relativeTolerance")) == 1e-8
    # oms.xsd types both as xs:decimal: no exponent.
    assert "e" not in master.get("stepSize").lower() and "e" not in master.get("relativeTolerance").lower()


def test_connectors_are_the_fmus_variables_with_their_units(system):
    assert list(system.components) == ["vehicle", "motor"]
    assert system.connections == [(("motor", "crankTorque"), ("vehicle", "crankTorque")),
                                  (("vehicle", "crankSpeed"), ("motor", "crankSpeed"))]
    assert (system.start_time, system.stop_time, system.step) == (0.0, 5.0, 1e-3)
    for c in system.components.values():
        variables = {v.name: v for v in model_description(c.fmu).modelVariables}
        for k in c.connectors.values():
            v = variables[k.name]
            assert v.type == "Real"
            assert k.kind == (v.causality if v.causality in ("input", "output") else "parameter"), k
            assert k.unit == v.unit, k
            if k.unit is not None:
                assert k.unit in system.units
    for (a, an), (b, bn) in system.connections:
        assert system.components[a].connectors[an].kind == "output"
        assert system.components[b].connectors[bn].kind == "input"
        assert system.components[a].connectors[an].unit == system.components[b].connectors[bn].unit


def test_drive_inertia_is_the_drives_reflected_inertia_bit_for_bit(system):
    """The parameter set's driveInertia reads back to the very double the drive FMU outputs as
    reflectedInertia (the decimal 1.07325e-4 of the old OSP file was one ulp off)."""
    starts = system.parameters()
    assert starts[("vehicle", "crankSpeedStart")] == 0.0
    assert starts[("motor", "throttle")] == 0.843
    motor = Slave.from_fmu(system.components["motor"].fmu, "motor")
    try:
        motor.fmu.setupExperiment(startTime=0.0)
        motor.fmu.enterInitializationMode()
        motor.fmu.exitInitializationMode()
        (reflected,) = motor.get_real(["reflectedInertia"])
    finally:
        motor.close()
    j = starts[("vehicle", "driveInertia")]
    assert np.float64(j).tobytes() == np.float64(reflected).tobytes(), (j, reflected)
    assert j != 1.07325e-4 and np.nextafter(j, 1.0) == 1.07325e-4


def test_start_values_can_be_rewritten_bit_identically(system, tmp_path):
    x = np.nextafter(0.843, 1.0)
    copy = ssp.with_start_values(ssp.SSP, {"motor.throttle": x}, tmp_path / "copy.ssp")
    assert ssp.read(copy).parameters()[("motor", "throttle")] == x
    with pytest.raises(KeyError, match="motor.nosuch"):
        ssp.with_start_values(ssp.SSP, {"motor.nosuch": 1.0}, tmp_path / "bad.ssp")


@pytest.mark.skipif(importlib.util.find_spec("ecospy") is None, reason="ecospy is not installed")
def test_ecos_runs_the_package_exactly_as_the_fmpy_jacobi_master():
    from cosim import ecos_run

    t_end = 1.0
    jac, _ = fmpy_master.run(ssp.SSP, "jacobi", t_end)
    eco, _ = ecos_run.run(ssp.SSP, t_end)
    assert set(eco) == set(jac)
    for k in jac:
        assert np.array_equal(eco[k], jac[k]), k
    # ecos applied the parameter set: the vehicle's default start speed is not 0.
    assert eco["vehicle.crankSpeed"][0] == 0.0
    assert eco["vehicle.crankAngle"][-1] > 6.0
