"""FMI 3.0 in the compiled master (cosim-master/src/fmi.rs): the FMI 3.0 package
target/ssp/fmi3/FlappingVehicle.ssp and a package mixing an FMI 3.0 vehicle with the FMI 2.0
drive (made by cosim.byo, as a user's toolchain would mix them) run as the FMI 2.0 package:

- every recorded value of every communication point bit for bit (the FMUs of both standards are
  bit for bit equal), Jacobi and Gauss-Seidel, and the metrics; the FMI 3.0 vehicle's array
  outputs are not recorded (the trace is the 2.0 package's);
- a campaign (`--serial`) over each gives the FMI 2.0 package's rows bit for bit, its failed
  runs with the FMU's message through fmi3's log callback (the call named fmi3...);
- a discarded FMI 3.0 step is a failed run with the FMU's message;
- the fmpy master (cosim/slave.py through fmpy's FMU3Slave) runs both packages as the FMI 2.0
  one too, and a `--master fmpy` campaign gives the compiled master's rows.
"""

import zipfile
from pathlib import Path

import pytest

from conftest import rows_of, same_bits
from cosim import byo, campaign, native, ssp

pytestmark = pytest.mark.usefixtures("ssp_package")

ROOT = Path(__file__).resolve().parent.parent
SSP3 = ROOT / "target" / "ssp" / "fmi3" / "FlappingVehicle.ssp"
FMU3 = ROOT / "target" / "fmu" / "fmi3"
STOP, STEP, WINDOW = 0.7, 1e-3, 0.5
PARAMS = {"motor.throttle": 0.9, "vehicle.twistRate": 1.1}


@pytest.fixture(scope="module")
def packages(tmp_path_factory):
    assert SSP3.is_file(), f"{SSP3} is missing: run `cargo run --release -p packaging`"
    mixed = byo.replace_component(ssp.SSP, "vehicle", FMU3 / "FlappingWing.fmu", {},
                                  tmp_path_factory.mktemp("mixed") / "FlappingVehicle.ssp")
    return {"fmi2": ssp.SSP, "fmi3": SSP3, "mixed": mixed}


def traced(path, scheme):
    system = ssp.read(path)
    job = native.job(system, STOP, STEP, scheme, WINDOW, "motor.driveCutOff")
    (r,) = native.run_chunk(job, native.runs(system, job, [(0, PARAMS)], trace=True))
    return job, r


def test_the_mixed_package_mixes_the_standards(packages):
    with zipfile.ZipFile(packages["mixed"]) as z:
        assert b'fmiVersion="3.0"' in zipfile.ZipFile(z.open("resources/FlappingWing.fmu")).read("modelDescription.xml")
    system = ssp.read(packages["mixed"])
    job = native.job(system, STOP, STEP, "jacobi", WINDOW, None)
    assert [c["fmi_version"] for c in job["components"]] == ["3.0", "2.0"]
    assert job["components"][0]["resources"].endswith("/resources/")  # FMI 3.0: a path, not a URI
    assert job["components"][1]["resources"].startswith("file:///")


@pytest.mark.parametrize("scheme", ["jacobi", "gauss-seidel"])
@pytest.mark.parametrize("which", ["fmi3", "mixed"])
def test_every_step_and_metric_equal_the_fmi2_package_bit_for_bit(packages, which, scheme):
    job2, two = traced(packages["fmi2"], scheme)
    job3, three = traced(packages[which], scheme)
    assert two["status"] == three["status"] == "ok", (two["error"], three["error"])
    assert job3["trace_names"] == job2["trace_names"]
    assert job3["probes"] == job2["probes"]
    assert three["steps"] == two["steps"] == 700
    differ = [n for n, a, b in zip(job2["trace_names"], two["trace"], three["trace"]) if not same_bits(a, b)]
    assert not differ, f"columns not bit for bit equal: {differ}"
    assert three["metrics"]["frequency_Hz"] is not None
    for name, ref in two["metrics"].items():
        got = three["metrics"][name]
        assert got is None if ref is None else same_bits(got, ref), (name, got, ref)


SPEC = """
[system]
ssp = "{ssp}"

[experiment]
stop_time = 0.7
step = 1e-3
scheme = "gauss-seidel"
window = 0.5

[parameters]
"motor.throttle" = {{ values = [0.8, 0.9] }}
"vehicle.crankLength" = {{ values = [0.006, 0.05] }}
"""


def test_campaigns_over_the_fmi3_and_mixed_packages_give_the_fmi2_rows(packages, tmp_path):
    rows = {}
    for which, path in packages.items():
        spec = tmp_path / f"{which}.toml"
        spec.write_text(SPEC.format(ssp=path))
        s = campaign.run_campaign(spec, tmp_path / which, serial=True, progress=False)
        assert s["master"] == "native" and s["complete"]
        rows[which] = rows_of(tmp_path / which / "results.parquet")
    assert [r["status"] for r in rows["fmi2"]] == ["ok", "failed", "ok", "failed"]
    for which in ("fmi3", "mixed"):
        assert [r["status"] for r in rows[which]] == [r["status"] for r in rows["fmi2"]]
        for got, ref in zip(rows[which], rows["fmi2"]):
            assert got.keys() == ref.keys()
            for k in ref:
                if k == "error":
                    continue
                assert same_bits(got[k], ref[k]) if isinstance(ref[k], float) else got[k] == ref[k], (which, k)
            if ref["status"] == "failed":  # the vehicle's refusal, through fmi3's log callback
                assert got["error"].startswith("cosim-master: fmi3ExitInitializationMode failed with status 3 (error).")
                assert got["error"].replace("fmi3", "fmi2") == ref["error"].replace("fmi3", "fmi2")
                assert "invalid linkage" in got["error"]


def test_the_fmpy_master_runs_them_as_the_fmi2_package(packages, tmp_path):
    """cosim/slave.py runs an FMI 3.0 FMU through fmpy's FMU3Slave behind the same calls: the
    fmpy master's every column and a --master fmpy campaign's rows equal the FMI 2.0 package's,
    and so the compiled master's, bit for bit."""
    from cosim import fmpy_master

    two, _ = fmpy_master.run(packages["fmi2"], "gauss-seidel", STOP, STEP, PARAMS)
    for which in ("fmi3", "mixed"):
        three, _ = fmpy_master.run(packages[which], "gauss-seidel", STOP, STEP, PARAMS)
        assert set(three) == set(two)
        differ = [k for k in two if not same_bits(two[k], three[k])]
        assert not differ, (which, differ)
    rows = {}
    for which in ("fmi3", "mixed"):
        spec = tmp_path / f"{which}.toml"
        spec.write_text(SPEC.format(ssp=packages[which]))
        for master in campaign.MASTERS:
            campaign.run_campaign(spec, tmp_path / f"{which}-{master}", serial=True, progress=False, master=master)
            rows[which, master] = rows_of(tmp_path / f"{which}-{master}" / "results.parquet")
        assert [r["status"] for r in rows[which, "fmpy"]] == ["ok", "failed", "ok", "failed"]
        for got, ref in zip(rows[which, "native"], rows[which, "fmpy"]):
            for k in ref:
                if k != "error":
                    assert same_bits(got[k], ref[k]) if isinstance(ref[k], float) else got[k] == ref[k], (which, k)
            if ref["status"] == "failed":  # the same message, fmpy's through its exception
                assert ref["error"].startswith("RuntimeError: fmi3ExitInitializationMode failed with status 3 (error).")
                assert got["error"].split(": ", 1)[1] == ref["error"].split(": ", 1)[1]


def test_a_discarded_fmi3_step_is_a_failed_run_with_its_message(packages):
    system = ssp.read(packages["fmi3"])
    job = native.job(system, 1.0, 0.25, "jacobi", 0.5, None)
    (r,) = native.run_chunk(job, native.runs(system, job, [(0, {})]))
    assert r["status"] == "failed"
    assert r["error"].startswith("fmi3DoStep failed with status 2 (discard).")
    assert "(FMU log: vehicle: " in r["error"] and "integration from t = 0.25 s to 0.5 s failed" in r["error"]
