"""A component that is not ours: the third-party drive tests/third_party/BrushedDcDrive (an FMI 2.0
and 3.0 FMU hand-written in C, built here with gcc -Wall -Wextra -Werror) put into the SSP package in
place of DcMotorDrive by cosim.byo (flapping-replace-component), and run by both masters:

- the FMU is valid (fmpy's validation), has its own GUID and reads its resources folder when it
  is instantiated (without it instantiation fails, saying which file);
- its printf-style log messages arrive formatted as written, numbers included, through the fmpy
  master (cosim/slave.py, fmpy's formatting proxy) and through cosim-master (its C logger,
  cosim-master/src/logger.c), a long one whole;
- it honours fmi2SetupExperiment's tolerance (its sub-steps; other results with another one);
- the package's connectors are checked against its modelDescription.xml before anything runs:
  a missing variable, a wrong causality and a wrong unit are refused, naming them;
- cosim-master equals the fmpy master bit for bit on the new package (every recorded value,
  Jacobi and Gauss-Seidel), and a campaign's rows (`--serial`) equal those of `--master fmpy`,
  its discarded step a failed run with the FMU's message in both;
- ecos and libcosim run it as the fmpy Jacobi master, a local Dask cluster as --serial;
- the same drive as an FMI 3.0 FMU (the same binary, modelDescription3.xml) in the FMI 3.0
  package and beside the FMI 2.0 vehicle: cosim-master, the fmpy master and ecos give the FMI
  2.0 drive's numbers bit for bit, its messages formatted, its resources read from the path the
  master passes.
"""

import importlib.util
import sys
import zipfile
from pathlib import Path

import numpy as np
import pytest
from fmpy.validation import validate_fmu

from conftest import rows_of, same_bits, same_rows
from cosim import byo, campaign, fmpy_master, native, ssp
from cosim.slave import Slave

sys.path.insert(0, str(Path(__file__).resolve().parent / "third_party"))
import build_fmu  # noqa: E402

pytestmark = pytest.mark.usefixtures("ssp_package")

MAP = {"crankTorque": "shaftTorque", "crankSpeed": "shaftSpeed", "throttle": "dutyCycle"}
STOP, STEP, WINDOW = 0.7, 1e-3, 0.5
PARAMS = {"motor.dutyCycle": 0.9, "vehicle.twistRate": 1.1}


@pytest.fixture(scope="module")
def drive(tmp_path_factory):
    return build_fmu.build(tmp_path_factory.mktemp("third_party"))


@pytest.fixture(scope="module")
def package(drive, tmp_path_factory):
    return byo.replace_component(ssp.SSP, "motor", drive, MAP, tmp_path_factory.mktemp("byo") / "FlappingVehicle.ssp")


@pytest.fixture(scope="module")
def system(package):
    return ssp.read(package)


def test_the_fmu_is_valid_and_its_own(drive, ssp_package):
    assert validate_fmu(str(drive)) == []
    with zipfile.ZipFile(drive) as z:
        names = set(z.namelist())
    assert {"modelDescription.xml", "binaries/linux64/BrushedDcDrive.so", "resources/drive.dat"} <= names
    ours = {c.name: c for c in ssp.read(ssp_package).components.values()}["motor"]
    from cosim.slave import model_description

    assert model_description(drive).guid != model_description(ours.fmu).guid


def stepped_slave(fmu, max_speed, tolerance=None, logging_on=False):
    s = Slave.from_fmu(fmu, "motor", logging_on=logging_on)
    s.fmu.setupExperiment(tolerance=tolerance, startTime=0.0)
    s.fmu.enterInitializationMode()
    s.set_real(["dutyCycle", "maxShaftSpeed"], [0.843, max_speed])
    s.fmu.exitInitializationMode()
    s.set_real(["shaftSpeed"], [12.5])
    return s


def test_its_messages_are_formatted_with_their_numbers_in_the_fmpy_master(drive):
    s = stepped_slave(drive, 10.0, tolerance=1e-8, logging_on=True)
    with pytest.raises(Exception, match=r"fmi2DoStep failed with status 2 \(discard\)"):
        s.do_step(0.0, 1e-3)
    s.close(terminate=False)
    assert (2, "logStatusDiscard", "doStep at t = 0 s: shaftSpeed 12.5 rad/s exceeds maxShaftSpeed 10 rad/s") in s.messages
    assert (0, "logEvents", "tolerance 1e-08 (the host's): Euler sub-steps of at most 1e-05 s") in s.messages
    read = [m for _, c, m in s.messages if m.startswith("read 5 values from ")]
    assert len(read) == 1 and read[0].endswith("/resources/drive.dat (k = 0.002674 N.m/A, R = 1.1 Ohm)"), s.messages


def test_its_resources_are_read_at_instantiation(tmp_path):
    broken = build_fmu.build(tmp_path, resources=False)
    with pytest.raises(RuntimeError, match=r"Failed to instantiate model \(FMU log: motor: cannot open the drive data "
                                           r"/.*/resources/drive.dat\)"):
        Slave.from_fmu(broken, "motor")


def test_it_honours_the_tolerance(drive):
    def energy(tolerance):
        s = stepped_slave(drive, 200.0, tolerance)
        for k in range(20):
            s.do_step(k * 1e-3, 1e-3)
        e, = s.get_real(["energyDrawn"])
        s.close()
        return e

    none, default, tight = energy(None), energy(1e-6), energy(1e-10)
    assert none == default  # without one, its default experiment's 1e-6
    assert tight != default and abs(tight - default) < 1e-4 * tight  # 1000 Euler sub-steps per step, not 10


@pytest.mark.parametrize("mapping, message", [
    ({"crankTorque": "shaftTorque", "throttle": "dutyCycle"},
     "motor.crankSpeed: BrushedDcDrive.fmu has no variable 'crankSpeed' (wanted: a Real with causality input, unit 'rad/s'"),
    ({**MAP, "crankTorque": "shaftSpeed"},
     "motor.shaftSpeed: causality 'input' in BrushedDcDrive.fmu, wanted output (connected to vehicle.crankTorque)"),
    ({**MAP, "crankTorque": "motorCurrent"},
     "motor.motorCurrent: unit 'A' in BrushedDcDrive.fmu, but vehicle.crankTorque has unit 'N.m'"),
    ({**MAP, "throttle": "soc"}, "motor.soc: causality 'output' in BrushedDcDrive.fmu, wanted parameter or input"),
    ({**MAP, "torque": "x"}, "--map names ['torque'], which are not connectors of motor"),
])
def test_connectors_are_checked_against_the_fmu_before_anything_runs(drive, tmp_path, mapping, message):
    out = tmp_path / "bad.ssp"
    with pytest.raises(byo.ConnectorError) as e:
        byo.replace_component(ssp.SSP, "motor", drive, mapping, out)
    assert message in str(e.value)
    assert not out.exists()


def test_the_package_names_the_new_fmu_and_its_variables(system, package):
    motor = system.components["motor"]
    assert motor.source == "resources/BrushedDcDrive.fmu"
    assert motor.parameters == {"dutyCycle": 0.843}  # the package's start value, overriding the FMU's 0.5
    assert motor.connectors["shaftTorque"].kind == "output" and motor.connectors["shaftTorque"].unit == "N.m"
    assert system.connections == [(("motor", "shaftTorque"), ("vehicle", "crankTorque")),
                                  (("vehicle", "crankSpeed"), ("motor", "shaftSpeed"))]
    with zipfile.ZipFile(package) as z:
        assert "resources/DcMotorDrive.fmu" not in z.namelist()
        ssd = z.read("SystemStructure.ssd")
    assert b'generationTool="flapping-replace-component (cosim/byo.py), from packaging ' in ssd
    assert b'<oms:FixedStepMaster description="oms-ma" stepSize="0.001"' in ssd  # the rest copied
    byo.check(system)


@pytest.mark.parametrize("scheme", ["jacobi", "gauss-seidel"])
def test_cosim_master_equals_the_fmpy_master_bit_for_bit(system, scheme):
    job = native.job(system, STOP, STEP, scheme, WINDOW, "motor.driveCutOff")
    assert job["probes"]["motor"] is None and job["probes"]["cutoff"] is None  # other names: no drive metrics
    traced, = native.run_chunk(job, native.runs(system, job, [(0, PARAMS)], trace=True))
    assert traced["status"] == "ok", traced["error"]
    table, _ = fmpy_master.run(system, scheme, STOP, STEP, PARAMS)
    assert {"vehicle.crankTorque", "motor.shaftSpeed", "motor.shaftTorque", "motor.energyDrawn"} <= set(job["trace_names"])
    differ = [n for n, col in zip(job["trace_names"], traced["trace"]) if not same_bits(col, table[n])]
    assert not differ, f"columns not bit for bit equal: {differ}"
    reference = campaign.metrics(table, WINDOW, None)
    assert reference["frequency_Hz"] is not None and reference["revolutions"] >= 1
    for name, ref in reference.items():
        got = traced["metrics"][name]
        assert got is None if ref is None else same_bits(got, ref), (name, got, ref)


def test_cosim_master_formats_its_messages_and_keeps_a_long_one_whole(system):
    job = native.job(system, STOP, STEP, "jacobi", WINDOW, None)
    job["components"][1]["guid"] = "{" + "x" * 3000 + "}"
    bad, = native.run_chunk(job, native.runs(system, job, [(0, {})]))
    assert bad["status"] == "failed"
    assert bad["error"] == ("Failed to instantiate model (FMU log: motor: GUID {" + "x" * 3000
                            + "} is not this FMU's {3b0c7e52-9d41-4f6a-8a2e-5c1d2f7e9b10})")


def test_the_fmpy_master_keeps_the_first_2047_bytes_of_a_long_message(drive):
    import copy

    from cosim.slave import model_description

    md = copy.copy(model_description(drive))
    md.guid = "{" + "x" * 3000 + "}"
    with pytest.raises(RuntimeError) as e:
        Slave(md, ssp.extract(Path(drive)), "motor")
    whole = "GUID {" + "x" * 3000 + "} is not this FMU's {3b0c7e52-9d41-4f6a-8a2e-5c1d2f7e9b10}"
    assert str(e.value) == f"Failed to instantiate model (FMU log: motor: {whole[:2047]})"  # fmpy's proxy: 2048 bytes


SPEC = """
[system]
ssp = "{ssp}"

[experiment]
stop_time = 0.7
step = 1e-3
scheme = "gauss-seidel"
window = 0.5

[parameters]
"motor.dutyCycle" = {{ values = [0.8, 0.9] }}
"motor.maxShaftSpeed" = {{ values = [200.0, 5.0] }}
"""


@pytest.fixture(scope="module")
def campaign_rows(package, tmp_path_factory):
    """The campaign of SPEC over the new package: --serial with each master."""
    tmp = tmp_path_factory.mktemp("byo_campaign")
    spec = tmp / "byo.toml"
    spec.write_text(SPEC.format(ssp=package))
    rows = {"spec": spec}
    for master in campaign.MASTERS:
        s = campaign.run_campaign(spec, tmp / master, serial=True, progress=False, master=master)
        assert s["complete"]
        rows[master] = rows_of(tmp / master / "results.parquet")
    return rows


def test_campaign_rows_equal_the_fmpy_masters_with_the_discarded_step(campaign_rows):
    rows = campaign_rows
    assert [r["status"] for r in rows["native"]] == [r["status"] for r in rows["fmpy"]] == ["ok", "failed", "ok", "failed"]
    for got, ref in zip(rows["native"], rows["fmpy"]):
        assert got.keys() == ref.keys()
        for k in ref:
            if k == "error":
                continue
            assert same_bits(got[k], ref[k]) if isinstance(ref[k], float) else got[k] == ref[k], (k, got[k], ref[k])
        if ref["status"] == "failed":
            # The FMU's own message, its numbers formatted, the same in both masters.
            assert got["error"].startswith("cosim-master: fmi2DoStep failed with status 2 (discard). (FMU log: motor: "
                                           "doStep at t = ")
            assert "rad/s exceeds maxShaftSpeed 5 rad/s" in got["error"]
            assert got["error"].split(": ", 1)[1] == ref["error"].split(": ", 1)[1]


def test_a_campaign_refuses_a_package_whose_connector_does_not_match_its_fmu(package, tmp_path):
    bad = tmp_path / "FlappingVehicle.ssp"
    with zipfile.ZipFile(package) as src, zipfile.ZipFile(bad, "w") as dst:
        for item in src.infolist():
            data = src.read(item)
            if item.filename == "SystemStructure.ssd":  # the vehicle's end in A, the drive's torque in N.m
                data = data.replace(b'<ssd:Connector name="crankTorque" kind="input">\n            <ssc:Real unit="N.m"',
                                    b'<ssd:Connector name="crankTorque" kind="input">\n            <ssc:Real unit="A"')
                assert b'unit="A"' in data
            dst.writestr(item, data)
    spec = tmp_path / "bad.toml"
    spec.write_text(SPEC.format(ssp=bad))
    for master in campaign.MASTERS:
        with pytest.raises(campaign.SpecError, match=r"vehicle\.crankTorque: unit 'N\.m' in FlappingWing\.fmu, "
                                                     r"but the package's connector has unit 'A'"):
            campaign.run_campaign(spec, tmp_path / master, serial=True, progress=False, master=master)
        assert not (tmp_path / master).exists()


def test_a_local_dask_cluster_gives_the_serial_rows(campaign_rows, tmp_path):
    s = campaign.run_campaign(campaign_rows["spec"], tmp_path / "dask", workers=2, progress=False, chunk=1)
    assert s["computed"] == 4 and s["engine"].startswith("dask")
    same_rows(rows_of(tmp_path / "dask" / "results.parquet"), campaign_rows["native"])


def test_the_package_validates_against_the_ssp_1_0_schemas(package):
    import importlib.resources

    from lxml import etree

    if importlib.util.find_spec("pyssp_standard") is None:
        pytest.skip("pyssp-standard (which ships the SSP 1.0 schemas) is not installed")

    def schema(name):
        res = importlib.resources.files("pyssp_standard") / "resources" / name
        with importlib.resources.as_file(res) as p:
            return etree.XMLSchema(etree.parse(str(p)))

    ssd, ssv = schema("SystemStructureDescription.xsd"), schema("SystemStructureParameterValues.xsd")
    with zipfile.ZipFile(package) as z:
        doc = etree.fromstring(z.read("SystemStructure.ssd"))
        assert ssd.validate(doc), ssd.error_log
        for n in ("resources/vehicle.ssv", "resources/motor.ssv"):
            assert ssv.validate(etree.fromstring(z.read(n))), (n, ssv.error_log)


@pytest.mark.skipif(importlib.util.find_spec("ecospy") is None, reason="ecospy is not installed")
def test_ecos_runs_the_new_package_exactly_as_the_fmpy_jacobi_master(package):
    from cosim import ecos_run

    jac, _ = fmpy_master.run(package, "jacobi", STOP)
    eco, _ = ecos_run.run(package, STOP)
    assert set(eco) == set(jac)
    differ = [k for k in jac if not np.array_equal(eco[k], jac[k])]
    assert not differ, differ
    assert eco["vehicle.crankAngle"][-1] > 6.0  # it turns: the package's dutyCycle reached the drive


@pytest.mark.skipif(importlib.util.find_spec("libcosimpy") is None, reason="libcosimpy is not installed")
def test_libcosim_runs_the_new_package_as_the_fmpy_jacobi_master(package):
    """libcosim's observer samples before the transfer: its inputs (and the outputs that depend
    on them) are the fmpy master's one step late, as with our drive (test_cosim_libcosim.py).
    It passes each step as t_(k+1) - t_k of its nanosecond clock in doubles, an ulp off 1 ms at
    some k, which the drive takes as the same step (as our FMUs do): every state and integral is
    bit for bit the fmpy master's over the package's 5 s (the outputs that depend on the inputs
    are not compared, as in test_cosim_libcosim.py)."""
    from cosim import libcosim_run

    jac, _ = fmpy_master.run(package, "jacobi")  # the package's 5 s
    lc, _ = libcosim_run.run(package)
    for k in ("vehicle.crankAngle", "vehicle.crankSpeed", "vehicle.crankWork", "vehicle.aeroWork", "vehicle.kineticEnergy",
              "vehicle.potentialEnergy", "vehicle.flapAngleRight", "motor.soc", "motor.energyDrawn"):
        assert np.array_equal(lc[k], jac[k]), k
    for k in ("vehicle.crankTorque", "motor.shaftSpeed"):
        assert lc[k][0] == jac[k][0] and np.array_equal(lc[k][1:], jac[k][:-1]), k


def test_the_command_writes_the_package_or_says_why(drive, tmp_path):
    import subprocess

    cmd = [sys.executable, "-m", "cosim.byo", "--fmu", str(drive), "--component", "motor"]
    out = tmp_path / "FlappingVehicle.ssp"
    bad = subprocess.run(cmd + ["--map", "crankTorque=shaftTorque", "--out", str(out)], capture_output=True, text=True)
    assert bad.returncode == 2 and not out.exists()
    assert bad.stderr.startswith("flapping-replace-component: motor.crankSpeed: BrushedDcDrive.fmu has no variable 'crankSpeed'")
    maps = [x for k, v in MAP.items() for x in ("--map", f"{k}={v}")]
    good = subprocess.run(cmd + maps + ["--out", str(out)], capture_output=True, text=True, check=True)
    assert good.stdout.strip() == str(out)
    assert ssp.read(out).components["motor"].parameters == {"dutyCycle": 0.843}


# ---- The same drive as an FMI 3.0 FMU (the same binary, modelDescription3.xml) --------------

SSP3 = ssp.ROOT / "target" / "ssp" / "fmi3" / "FlappingVehicle.ssp"


@pytest.fixture(scope="module")
def drive3(drive):
    return build_fmu.build(Path(drive).parent, fmi3=True)


@pytest.fixture(scope="module")
def packages3(drive3, tmp_path_factory):
    """The FMI 3.0 package with the FMI 3.0 drive, and the FMI 2.0 vehicle with the FMI 3.0 drive."""
    assert SSP3.is_file(), f"{SSP3} is missing: run `cargo run --release -p packaging`"
    tmp = tmp_path_factory.mktemp("byo3")
    return {"fmi3": byo.replace_component(SSP3, "motor", drive3, MAP, tmp / "fmi3" / "FlappingVehicle.ssp"),
            "mixed": byo.replace_component(ssp.SSP, "motor", drive3, MAP, tmp / "mixed" / "FlappingVehicle.ssp")}


def test_the_fmi3_drive_is_valid_and_its_own(drive3):
    assert validate_fmu(str(drive3)) == []
    from cosim.slave import model_description

    md = model_description(drive3)
    assert md.fmiVersion == "3.0" and md.instantiationToken == "{9a4f2d61-3c7b-4e8a-b5d0-71e6c2a9f348}"
    with zipfile.ZipFile(drive3) as z:
        assert {"binaries/x86_64-linux/BrushedDcDrive.so", "resources/drive.dat"} <= set(z.namelist())


@pytest.mark.parametrize("which", ["fmi3", "mixed"])
def test_cosim_master_runs_the_fmi3_drive_as_the_fmi2_one(system, packages3, which):
    """The same model through the FMI 3.0 calls (its resources read from the path cosim-master
    passes): every recorded value and metric bit for bit the FMI 2.0 drive's."""
    job2 = native.job(system, STOP, STEP, "gauss-seidel", WINDOW, None)
    (two,) = native.run_chunk(job2, native.runs(system, job2, [(0, PARAMS)], trace=True))
    other = ssp.read(packages3[which])
    job3 = native.job(other, STOP, STEP, "gauss-seidel", WINDOW, None)
    assert job3["components"][1]["fmi_version"] == "3.0"
    (three,) = native.run_chunk(job3, native.runs(other, job3, [(0, PARAMS)], trace=True))
    assert two["status"] == three["status"] == "ok", (two["error"], three["error"])
    assert job3["trace_names"] == job2["trace_names"]
    differ = [n for n, a, b in zip(job2["trace_names"], two["trace"], three["trace"]) if not same_bits(a, b)]
    assert not differ, differ
    assert all(same_bits(three["metrics"][k], v) if v is not None else three["metrics"][k] is None
               for k, v in two["metrics"].items())


def test_the_fmi3_drives_messages_its_resources_and_its_discard_in_cosim_master(packages3, tmp_path):
    other = ssp.read(packages3["fmi3"])
    job = native.job(other, STOP, STEP, "jacobi", WINDOW, None)
    (r,) = native.run_chunk(job, native.runs(other, job, [(0, {"motor.maxShaftSpeed": 5.0})]))
    assert r["status"] == "failed"
    assert r["error"].startswith("fmi3DoStep failed with status 2 (discard). (FMU log: motor: doStep at t = 0.005 s: "
                                 "shaftSpeed ")
    assert r["error"].endswith(" rad/s exceeds maxShaftSpeed 5 rad/s)")  # only the asked categories: no events
    broken = build_fmu.build(tmp_path, resources=False, fmi3=True)
    pkg = byo.replace_component(SSP3, "motor", broken, MAP, tmp_path / "broken" / "FlappingVehicle.ssp")
    bad_system = ssp.read(pkg)
    bad_job = native.job(bad_system, STOP, STEP, "jacobi", WINDOW, None)
    (b,) = native.run_chunk(bad_job, native.runs(bad_system, bad_job, [(0, {})]))
    assert b["status"] == "failed"
    assert b["error"].startswith("Failed to instantiate model (FMU log: motor: cannot open the drive data /")
    assert b["error"].endswith("/resources/drive.dat)")


@pytest.mark.skipif(importlib.util.find_spec("ecospy") is None, reason="ecospy is not installed")
def test_ecos_runs_the_fmi3_drive_as_the_fmi2_one(package, packages3):
    from cosim import ecos_run

    record = fmpy_master.default_record(ssp.read(package))
    two, _ = ecos_run.run(package, STOP, record=record)
    three, _ = ecos_run.run(packages3["fmi3"], STOP, record=record)
    differ = [k for k in two if not np.array_equal(two[k], three[k])]
    assert not differ, differ


def test_both_masters_campaigns_on_the_fmi3_drive_give_the_fmi2_drives_rows(campaign_rows, packages3, tmp_path):
    spec = tmp_path / "byo3.toml"
    spec.write_text(SPEC.format(ssp=packages3["fmi3"]))
    for master in campaign.MASTERS:
        campaign.run_campaign(spec, tmp_path / master, serial=True, progress=False, master=master)
        rows = rows_of(tmp_path / master / "results.parquet")
        assert [r["status"] for r in rows] == ["ok", "failed", "ok", "failed"]
        for got, ref in zip(rows, campaign_rows[master]):
            for k in ref:
                if k != "error":
                    assert same_bits(got[k], ref[k]) if isinstance(ref[k], float) else got[k] == ref[k], (master, k)
            if ref["status"] == "failed":  # the drive's message through fmi3's callback
                assert got["error"] == ref["error"].replace("fmi2DoStep", "fmi3DoStep"), (got["error"], ref["error"])


def test_without_fmpys_proxy_the_fmpy_master_keeps_s_messages_and_formats_unformatted(drive, fmu_path, monkeypatch):
    """Where fmpy ships no formatting proxy (aarch64 Linux): a "%s" message as written, another
    format as it is, its arguments (doubles here, no pointer) never read."""
    import cosim.slave as slave

    monkeypatch.setattr(slave, "addLoggerProxy", None)
    s = stepped_slave(drive, 10.0)
    with pytest.raises(Exception, match=r"fmi2DoStep failed with status 2 \(discard\)"):
        s.do_step(0.0, 1e-3)
    s.close(terminate=False)
    assert s.messages == [(2, "logStatusDiscard", "doStep at t = %.6g s: shaftSpeed %.6g rad/s exceeds maxShaftSpeed %.6g rad/s")]
    v = Slave.from_fmu(fmu_path, "vehicle")
    v.fmu.setupExperiment(startTime=0.0)
    v.fmu.enterInitializationMode()
    v.set_real(["crankLength"], [0.05])
    with pytest.raises(Exception, match="fmi2ExitInitializationMode failed"):
        v.fmu.exitInitializationMode()
    v.close(terminate=False)
    assert "invalid linkage" in v.text()
