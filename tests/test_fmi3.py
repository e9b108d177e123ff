"""The FMI 3.0 FMUs (target/fmu/fmi3/) through fmpy: `fmpy validate` of all four FMUs, the
same numbers as the FMI 2.0 FMUs (co-simulation bit for bit, model exchange identical), the
spanwise arrays summing to the totals at several strip counts (the structural parameter
`strips` set in Configuration Mode), the published ranges, and the FMI 3.0 refusals.
"""

import ctypes
import importlib.util
import xml.etree.ElementTree as ET
import zipfile

import numpy as np
import pytest
from fmpy import extract, read_model_description, simulate_fmu
from fmpy.fmi3 import FMU3Model, FMU3Slave
from fmpy.validation import validate_fmu

from conftest import ROOT, packaged

FMU2 = {m: ROOT / "target" / "fmu" / f"{m}.fmu" for m in ("FlappingWing", "DcMotorDrive")}
FMU3 = {m: ROOT / "target" / "fmu" / "fmi3" / f"{m}.fmu" for m in ("FlappingWing", "DcMotorDrive")}
ARRAYS = ["stripSpan", "stripLiftRight", "stripLiftLeft", "stripThrustRight", "stripThrustLeft"]


@pytest.mark.parametrize("path", list(FMU2.values()) + list(FMU3.values()), ids=str)
def test_fmpy_validate_finds_no_problem(path):
    assert validate_fmu(packaged(path)) == []


@pytest.mark.parametrize("model", ["FlappingWing", "DcMotorDrive"])
@pytest.mark.parametrize("fmi_type", ["CoSimulation", "ModelExchange"])
def test_simulate_fmu_gives_the_fmi2_numbers(model, fmi_type):
    md = read_model_description(packaged(FMU2[model]))
    outputs = [v.name for v in md.modelVariables if v.causality == "output"]
    kw = dict(fmi_type=fmi_type, stop_time=0.3, output_interval=1e-3, output=outputs)
    r2 = simulate_fmu(str(FMU2[model]), **kw)
    r3 = simulate_fmu(str(FMU3[model]), **kw)
    assert len(r2) == len(r3) == 301
    for name in ["time"] + outputs:
        # Bit for bit: the same core, integrator and steps (CS); the same derivatives, hence
        # the same CVode run (ME).
        assert np.array_equal(r2[name], r3[name]), name


def slave3(model="FlappingWing", strips=None, **start):
    """An FMU3Slave initialised with `strips` set in Configuration Mode and Float64 starts."""
    path = packaged(FMU3[model])
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    s = FMU3Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier=model,
                  instanceName="t3")
    s.instantiate()
    if strips is not None:
        s.enterConfigurationMode()
        s.setUInt64([vr["strips"]], [strips])
        s.exitConfigurationMode()
    for name, x in start.items():
        s.setFloat64([vr[name]], [x])
    s.enterInitializationMode(startTime=0.0)
    s.exitInitializationMode()
    return s, vr


@pytest.mark.parametrize("strips", [1, 7, 20, 80])
def test_spanwise_arrays_sum_to_the_totals(strips):
    s, vr = slave3(strips=strips)
    t, h = 0.0, 1e-3
    worst = 0.0
    for k in range(120):
        s.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        t += h
        if k % 20:
            continue
        a = {n: np.array(s.getFloat64([vr[n]], nValues=strips)) for n in ARRAYS}
        tot = dict(zip(["liftRight", "liftLeft", "thrustRight", "thrustLeft", "lift", "thrust"],
                       s.getFloat64([vr[n] for n in ["liftRight", "liftLeft", "thrustRight",
                                                     "thrustLeft", "lift", "thrust"]])))
        for arr, total in [("stripLiftRight", "liftRight"), ("stripLiftLeft", "liftLeft"),
                           ("stripThrustRight", "thrustRight"), ("stripThrustLeft", "thrustLeft")]:
            scale = np.abs(a[arr]).sum()
            err = abs(a[arr].sum() - tot[total])
            assert err <= 1e-12 * scale, (arr, a[arr].sum(), tot[total])
            worst = max(worst, err / scale)
        both = a["stripLiftRight"].sum() + a["stripLiftLeft"].sum()
        assert abs(both - tot["lift"]) <= 1e-12 * (abs(a["stripLiftRight"]).sum()
                                                   + abs(a["stripLiftLeft"]).sum())
        y = a["stripSpan"]
        assert np.allclose(y, (np.arange(strips) + 0.5) * 0.33 / strips, rtol=0, atol=1e-15)
    print(f"strips {strips}: worst |sum - total| / sum|terms| = {worst:.1e}")
    s.terminate()
    s.freeInstance()


def test_a_changed_strips_changes_the_arrays_and_the_old_size_is_refused():
    s, vr = slave3(strips=20)
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    assert len(s.getFloat64([vr["stripLiftRight"]], nValues=20)) == 20
    s.reset()
    s.enterConfigurationMode()
    s.setUInt64([vr["strips"]], [5])
    s.exitConfigurationMode()
    s.enterInitializationMode(startTime=0.0)
    s.exitInitializationMode()
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    assert len(s.getFloat64([vr["stripLiftRight"]], nValues=5)) == 5
    with pytest.raises(Exception, match="fmi3GetFloat64"):
        s.getFloat64([vr["stripLiftRight"]], nValues=20)
    s.freeInstance()


def test_strips_outside_configuration_mode_and_beyond_its_range_are_refused():
    path = packaged(FMU3["FlappingWing"])
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    strips = next(v for v in md.modelVariables if v.name == "strips")
    assert (strips.type, strips.causality, strips.start) == ("UInt64", "structuralParameter", "20")
    # fmpy 0.3 does not read min and max of integer variables: the XML itself.
    with zipfile.ZipFile(path) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    e = next(e for e in root.iter("UInt64") if e.get("name") == "strips")
    assert (e.get("min"), e.get("max")) == ("1", "1000")
    s = FMU3Slave(guid=md.guid, unzipDirectory=extract(path), modelIdentifier="FlappingWing",
                  instanceName="t3")
    s.instantiate()
    with pytest.raises(Exception, match="fmi3SetUInt64"):
        s.setUInt64([vr["strips"]], [7])  # in Instantiated: Configuration Mode only
    s.reset()
    s.enterConfigurationMode()
    s.setUInt64([vr["strips"]], [1001])
    s.exitConfigurationMode()
    s.enterInitializationMode(startTime=0.0)
    with pytest.raises(Exception, match="fmi3ExitInitializationMode"):
        s.exitInitializationMode()
    s.freeInstance()


def test_model_exchange_arrays_and_derivatives():
    path = packaged(FMU3["FlappingWing"])
    md = read_model_description(path)
    vr = {v.name: v.valueReference for v in md.modelVariables}
    m = FMU3Model(guid=md.guid, unzipDirectory=extract(path), modelIdentifier="FlappingWing",
                  instanceName="me3")
    m.instantiate()
    m.enterInitializationMode(startTime=0.0)
    m.exitInitializationMode()
    # In Event Mode: FMI 3.0 lists fmi3GetNumberOfContinuousStates in Instantiated and Event
    # Mode only (sections 2.3.2 and 2.3.5).
    assert m.getNumberOfContinuousStates() == 4
    m.enterContinuousTimeMode()
    m.setTime(0.01)
    x = (ctypes.c_double * 4)(0.4, 20.0, 0.0, 0.0)
    m.setContinuousStates(x, 4)
    lift = np.array(m.getFloat64([vr["stripLiftRight"]], nValues=20)).sum()
    (total,) = m.getFloat64([vr["liftRight"]])
    assert abs(lift - total) <= 1e-12 * abs(lift)
    dx = (ctypes.c_double * 4)()
    m.getContinuousStateDerivatives(dx, 4)
    assert dx[0] == 20.0
    m.terminate()
    m.freeInstance()


def test_published_ranges_in_both_standards():
    for model, name, lo, hi in [("FlappingWing", "wingChord", 2.2250738585072014e-308, 10.0),
                                ("FlappingWing", "suctionEfficiency", 0.0, 1.0),
                                ("FlappingWing", "crankSpeedStart", -1e5, 1e5),
                                ("DcMotorDrive", "gearRatio", 2.2250738585072014e-308, 1e4),
                                ("DcMotorDrive", "socStart", 0.0, 1.0),
                                # issue 26: the ranges that were missing, and the throttle's
                                ("FlappingWing", "flappingAxisAngle", -1.5707963267948963, 1.5707963267948963),
                                ("FlappingWing", "torsionStiffness", 0.0, 1e3),
                                ("FlappingWing", "torsionNeutralRight", -3.1415926535897927, 3.141592653589793),
                                ("FlappingWing", "torsionNeutralLeft", -3.1415926535897927, 3.141592653589793),
                                ("FlappingWing", "frictionCoefficient", 0.0, 1.0),
                                ("DcMotorDrive", "throttle", 0.0, 1.0)]:
        for path in (FMU2[model], FMU3[model]):
            v = next(v for v in read_model_description(packaged(path)).modelVariables
                     if v.name == name)
            assert (float(v.min), float(v.max)) == (lo, hi), (path, name)
    # fmpy reads no min and max of a UInt64: the FMI 3.0 structural parameter from the XML.
    with zipfile.ZipFile(packaged(FMU3["FlappingWing"])) as z:
        root = ET.fromstring(z.read("modelDescription.xml"))
    strips = next(e for e in root.find("ModelVariables") if e.get("name") == "strips")
    assert (strips.tag, strips.get("min"), strips.get("max")) == ("UInt64", "1", "1000")


@pytest.mark.parametrize("model", ["FlappingWing", "DcMotorDrive"])
def test_fmi3_units_are_declared_types_with_the_fmi2_units(model):
    """The FMI 3.0 descriptions give units as the Reference FMUs do: each variable with a unit
    names a Float64Type (quantity, unit, display unit) in declaredType and has no unit of its
    own; as fmpy reads them, unit and display unit are the FMI 2.0 variable's."""
    two = {v.name: v for v in read_model_description(packaged(FMU2[model])).modelVariables}
    three = read_model_description(packaged(FMU3[model]))
    assert {t.name for t in three.typeDefinitions} and all(t.quantity for t in three.typeDefinitions)
    declared = 0
    for v in three.modelVariables:
        assert v.unit is None and v.displayUnit is None, v.name
        t = v.declaredType
        unit, display = (None, None) if t is None else (t.unit, t.displayUnit)
        if v.name in two:
            assert (unit, display) == (two[v.name].unit, two[v.name].displayUnit), v.name
        declared += t is not None
    assert declared > 10


def test_an_fmi3_error_ends_in_terminated_where_reset_works():
    s, vr = slave3()
    with pytest.raises(Exception, match="fmi3SetFloat64"):
        s.setFloat64([vr["wingChord"]], [0.1])  # a fixed parameter after initialisation
    with pytest.raises(Exception, match="fmi3DoStep"):
        s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)  # Terminated
    (chord,) = s.getFloat64([vr["wingChord"]])  # getters stay allowed
    assert chord == 0.16356
    s.reset()
    s.enterInitializationMode(startTime=0.0)
    s.exitInitializationMode()
    s.doStep(currentCommunicationPoint=0.0, communicationStepSize=1e-3)
    s.freeInstance()


@pytest.mark.parametrize("model,members", [
    ("FlappingWing", {"phi": ("crankAngle", "output"), "w": ("crankSpeed", "output"),
                      "tau": ("crankTorque", "input")}),
    ("DcMotorDrive", {"w": ("crankSpeed", "input"), "tau": ("crankTorque", "output")}),
])
def test_terminals_and_icons(model, members):
    """terminalsAndIcons.xml validates against the standard's schema (fmpy's copy), its
    crank terminal names variables of the model description with the causality of its side
    of the shaft, both terminals share kind and member names (so a tool matching by
    `bus` connects w and tau), and both FMUs carry their icon (model.png, icon.png)."""
    import pathlib

    import fmpy
    from lxml import etree

    path = packaged(FMU3[model])
    with zipfile.ZipFile(path) as z:
        xml = z.read("terminalsAndIcons/terminalsAndIcons.xml")
        icon = z.read("terminalsAndIcons/icon.png")
    with zipfile.ZipFile(packaged(FMU2[model])) as z:
        assert z.read("model.png") == icon
    assert icon[1:4] == b"PNG"
    xsd = pathlib.Path(fmpy.__file__).parent / "schema" / "fmi3" / "fmi3TerminalsAndIcons.xsd"
    schema = etree.XMLSchema(etree.parse(str(xsd)))
    doc = etree.fromstring(xml)
    schema.assertValid(doc)
    (terminal,) = doc.iter("Terminal")
    assert (terminal.get("name"), terminal.get("matchingRule"), terminal.get("terminalKind")) == \
        ("crank", "bus", "_flapping_wing.RotationalShaft")
    md = {v.name: v for v in read_model_description(path).modelVariables}
    got = {m.get("memberName"): (m.get("variableName"), md[m.get("variableName")].causality)
           for m in terminal.iter("TerminalMemberVariable")}
    assert got == members


SSP3 = ROOT / "target" / "ssp" / "fmi3" / "FlappingVehicle.ssp"


def test_the_fmi3_package_declares_what_its_fmi3_fmus_have():
    """target/ssp/fmi3/FlappingVehicle.ssp is the package with the FMI 3.0 FMUs as resources;
    its connectors were read from the FMI 2.0 descriptions, so every connector must be a
    variable of the FMI 3.0 FMU with the same causality and unit (the FMI 3.0 descriptions give
    a variable's unit through its declaredType, a Float64Type of TypeDefinitions)."""
    from cosim import ssp

    system = ssp.read(packaged(SSP3))
    for name, c in system.components.items():
        with zipfile.ZipFile(c.fmu) as z:
            root = ET.fromstring(z.read("modelDescription.xml"))
        assert root.get("fmiVersion") == "3.0", name
        types = {t.get("name"): t for t in root.find("TypeDefinitions")}
        variables = {e.get("name"): e for e in root.find("ModelVariables")}
        for conn in c.connectors.values():
            v = variables[conn.name]
            assert v.get("causality") == conn.kind, (name, conn.name)
            assert v.get("unit") is None, (name, conn.name)
            declared = v.get("declaredType")
            unit = None if declared is None else types[declared].get("unit")
            assert unit == conn.unit, (name, conn.name)


@pytest.mark.skipif(importlib.util.find_spec("ecospy") is None, reason="ecospy is not installed")
def test_ecos_runs_the_fmi3_package_as_the_fmi2_package():
    """ecos (ecospy 0.7.2) loads the FMI 3.0 package and runs it, 0.5 s from rest, to every
    value its run of the FMI 2.0 package records (every Real output and connected input of
    the 2.0 descriptions), bit for bit."""
    from cosim import ecos_run, ssp
    from cosim.fmpy_master import default_record

    two_path = packaged(ROOT / "target" / "ssp" / "FlappingVehicle.ssp")
    record = default_record(ssp.read(two_path))
    three, _ = ecos_run.run(packaged(SSP3), 0.5, record=record)
    two, _ = ecos_run.run(two_path, 0.5, record=record)
    assert three.keys() == two.keys() and len(two) > 40
    for k in two:
        assert np.array_equal(np.asarray(three[k]), np.asarray(two[k])), k


@pytest.mark.skipif(importlib.util.find_spec("ecospy") is None, reason="ecospy is not installed")
def test_ecos_runs_the_coupled_fmi3_fmus_as_the_fmi2_package():
    """ecos (ecospy 0.7.2, whose FMI 3.0 support covers co-simulation) couples the two FMI 3.0
    FMUs with the package's connections and start values: after 0.5 s every recorded value
    equals, bit for bit, ecos's run of the FMI 2.0 SSP package (the same Jacobi scheme, the
    same doubles)."""
    from ecospy import EcosLib
    from ecospy.EcosSimulation import EcosSimulation
    from ecospy.EcosSimulationStructure import EcosSimulationStructure

    from cosim import ecos_run, ssp

    EcosLib.set_log_level("warn")
    system = ssp.read(ssp.SSP)
    files = {"vehicle": FMU3["FlappingWing"], "motor": FMU3["DcMotorDrive"]}
    structure = EcosSimulationStructure()
    for name, c in system.components.items():
        assert c.fmu.name == files[name].name
        structure.add_model(name, str(files[name]))
    for (a, x), (b, y) in system.connections:
        structure.make_real_connection(f"{a}::{x}", f"{b}::{y}")
    structure.add_parameter_set(
        ecos_run.PARAMETER_SET, {f"{c}::{k}": v for (c, k), v in system.parameters().items()})
    names = ["vehicle::crankAngle", "vehicle::crankSpeed", "vehicle::lift", "vehicle::crankWork",
             "motor::batteryEnergy", "motor::crankTorque"]
    n = 500
    with EcosSimulation(structure=structure, step_size=system.step) as sim:
        assert sim.init(parameter_set=ecos_run.PARAMETER_SET), EcosLib.get_last_error()
        for _ in range(n):
            sim.step()
        three = [sim.get_real(i) for i in names]
    two_table, _ = ecos_run.run(ssp.SSP, n * system.step)
    two = [two_table[i.replace("::", ".")][-1] for i in names]
    assert three == two, (three, two)
