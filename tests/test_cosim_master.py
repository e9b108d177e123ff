"""The compiled co-simulation master (cosim-master/, driven through cosim/native.py) against the
reference, the fmpy master (cosim/fmpy_master.py), on the SSP package:

- every recorded value of every communication point (the exchanged inputs and every output)
  equal bit for bit, Jacobi and Gauss-Seidel, and every campaign metric equal bit for bit to
  campaign.metrics of the fmpy master's table (the requirement is 1e-12 relative);
- a campaign's rows equal those of the fmpy master (`--master fmpy`), failures included;
- a campaign's `tolerance` reaches every FMU through both masters, bit for bit alike; the
  master refuses a job line whose tolerance is not finite and positive;
- a refused parameter, a discarded step and a missing FMU binary are failed runs with the
  FMU's own message; a wrong package is refused before any run; a missing master is a clear error;
- an FMU that crashes (a deliberately broken C FMU, built here with gcc) costs only the run it
  was running: kept as failed with the signal, the other runs of the chunk go on;
- `--scheduler` on a separately started Dask scheduler and worker (loopback) gives the serial
  rows bit for bit.
"""

import hashlib
import json
import os
import socket
import subprocess
import sys
import time
import zipfile
from pathlib import Path

import pytest

from conftest import rows_of, same_bits, same_rows
from cosim import campaign, fmpy_master, native, ssp

pytestmark = pytest.mark.usefixtures("ssp_package")

STOP, STEP, WINDOW = 0.7, 1e-3, 0.5
PARAMS = {"motor.throttle": 0.9, "vehicle.twistRate": 1.1}


@pytest.fixture(scope="module")
def system():
    return ssp.read(ssp.SSP)


@pytest.mark.parametrize("scheme", ["jacobi", "gauss-seidel"])
def test_every_step_and_metric_equal_the_fmpy_master_bit_for_bit(system, scheme):
    job = native.job(system, STOP, STEP, scheme, WINDOW, "motor.driveCutOff")
    traced, plain = native.run_chunk(job, native.runs(system, job, [(0, PARAMS), (1, PARAMS)], trace=True)[:1]
                                     + native.runs(system, job, [(1, PARAMS)]))
    assert traced["status"] == plain["status"] == "ok", (traced["error"], plain["error"])
    record = fmpy_master.default_record(system)
    if "driveCutOff" not in record["motor"]:  # as campaign.run_one records it
        record["motor"].append("driveCutOff")
    table, _ = fmpy_master.run(system, scheme, STOP, STEP, PARAMS, record)
    assert job["trace_names"] == [f"{c}.{n}" for c, ns in record.items() for n in ns]
    assert {"vehicle.crankTorque", "motor.crankSpeed"} <= set(job["trace_names"])  # the exchanged inputs
    assert traced["steps"] == len(table["time"]) - 1 == 700
    differ = [n for n, col in zip(job["trace_names"], traced["trace"]) if not same_bits(col, table[n])]
    assert not differ, f"columns not bit for bit equal: {differ}"
    reference = campaign.metrics(table, WINDOW, "motor.driveCutOff")
    assert reference["frequency_Hz"] is not None and reference["revolutions"] >= 1
    for name, ref in reference.items():
        for got in (traced["metrics"][name], plain["metrics"][name]):
            if ref is None:
                assert got is None, name
            else:
                assert same_bits(got, ref), (name, got, ref)
                assert abs(got - ref) <= 1e-12 * abs(ref), name


SPEC = f"""
[system]
ssp = "target/ssp/FlappingVehicle.ssp"

[experiment]
stop_time = {STOP}
step = {STEP}
scheme = "gauss-seidel"
window = {WINDOW}

[parameters]
"motor.throttle" = {{ values = [0.8, 0.9] }}
"vehicle.crankLength" = {{ values = [0.006, 0.05] }}
"""


@pytest.fixture(scope="module")
def spec_file(tmp_path_factory):
    p = tmp_path_factory.mktemp("spec") / "gs.toml"
    p.write_text(SPEC)
    return p


@pytest.fixture(scope="module")
def serial_native(spec_file, tmp_path_factory):
    out = tmp_path_factory.mktemp("native")
    s = campaign.run_campaign(spec_file, out, serial=True, progress=False)
    assert s["master"] == "native" and s["complete"]
    return rows_of(out / "results.parquet")


def test_campaign_rows_equal_the_fmpy_masters(serial_native, spec_file, tmp_path):
    campaign.run_campaign(spec_file, tmp_path, serial=True, progress=False, master="fmpy")
    reference = rows_of(tmp_path / "results.parquet")
    assert [r["status"] for r in serial_native] == [r["status"] for r in reference] == ["ok", "failed", "ok", "failed"]
    for got, ref in zip(serial_native, reference):
        for k in ref:
            if k == "error":
                continue
            if isinstance(ref[k], float):
                assert same_bits(got[k], ref[k]), (ref["run_id"], k, got[k], ref[k])
            else:
                assert got[k] == ref[k], (ref["run_id"], k)
        if ref["status"] == "failed":
            # The same FMU message; the reference says it through fmpy's exception.
            assert got["error"].startswith("cosim-master: fmi2ExitInitializationMode failed with status 3 (error).")
            assert got["error"].split(": ", 1)[1] == ref["error"].split(": ", 1)[1]
            assert "invalid linkage" in got["error"]


def test_the_vehicle_fmu_alone_equals_the_fmpy_master_with_and_without_a_tolerance(tmp_path):
    """The vehicle FMU alone: both masters give the same rows bit for bit, at the FMUs' own
    tolerance and with `tolerance` in [experiment] (every FMU's relative tolerance), and
    the rows of the two differ (so it reached the FMU); the design hash changes with it and
    not without it."""
    base = ('[system]\nfmu = "target/fmu/FlappingWing.fmu"\n[experiment]\nstop_time = 0.7\nwindow = 0.6\n{}'
            '[parameters]\n"vehicle.crankTorque" = {{ values = [0.06, 0.07] }}\n')
    rows, hashes = {}, {}
    for tol in (None, 1e-4):
        spec = tmp_path / f"tol-{tol}.toml"
        spec.write_text(base.format("" if tol is None else f"tolerance = {tol}\n"))
        parsed = campaign.parse_spec(spec.read_text())
        assert parsed.tolerance == tol
        hashes[tol] = campaign.design_hash(parsed, parsed.system_path.read_bytes(), parsed.design())
        for master in campaign.MASTERS:
            campaign.run_campaign(spec, tmp_path / f"{master}-{tol}", serial=True, progress=False, master=master)
            rows[master, tol] = rows_of(tmp_path / f"{master}-{tol}" / "results.parquet")
    assert hashes[None] != hashes[1e-4]
    # Without the key, the hash of a campaign written before it existed (its DIR resumes).
    p = campaign.parse_spec((tmp_path / "tol-None.toml").read_text())
    old = hashlib.sha256(hashlib.sha256(p.system_path.read_bytes()).digest())
    old.update(json.dumps({"kind": p.system_kind, "stop": p.stop_time, "step": p.step, "scheme": p.scheme,
                           "window": p.window, "cutoff": p.cutoff_output, "design": p.design()},
                          sort_keys=True).encode())
    assert hashes[None] == old.hexdigest()
    for tol in (None, 1e-4):
        assert [r["status"] for r in rows["native", tol]] == ["ok", "ok"]
        same_rows(rows["native", tol], rows["fmpy", tol])
    moved = [k for k in ("mean_lift_N", "frequency_Hz", "mean_thrust_N")
             if not same_bits(rows["native", 1e-4][0][k], rows["native", None][0][k])]
    assert moved, "the tolerance did not reach the FMU"


def test_scheduler_started_apart_gives_the_serial_rows(serial_native, spec_file, tmp_path):
    with socket.socket() as s:
        s.bind(("127.0.0.1", 0))
        port = s.getsockname()[1]
    dask = Path(sys.executable).parent / "dask"
    address = f"tcp://127.0.0.1:{port}"
    logs = open(tmp_path / "dask.log", "w")
    procs = [subprocess.Popen([str(dask), "scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"],
                              stdout=logs, stderr=subprocess.STDOUT)]
    try:
        procs.append(subprocess.Popen([str(dask), "worker", address, "--nworkers", "2", "--nthreads", "1",
                                       "--host", "127.0.0.1", "--no-dashboard"], stdout=logs, stderr=subprocess.STDOUT))
        from dask.distributed import Client

        deadline = time.monotonic() + 90
        while True:
            try:
                with Client(address, timeout=5) as c:
                    c.wait_for_workers(2, timeout=max(1, deadline - time.monotonic()))
                break
            except OSError:
                if time.monotonic() > deadline:
                    raise
                time.sleep(0.5)
        s = campaign.run_campaign(spec_file, tmp_path / "out", scheduler=address, progress=False, chunk=1)
        assert s["engine"] == f"dask scheduler {address}" and s["computed"] == 4
        got = rows_of(tmp_path / "out" / "results.parquet")
        assert got == serial_native or all(
            ra.keys() == rb.keys() and all(same_bits(ra[k], rb[k]) if isinstance(ra[k], float) else ra[k] == rb[k] for k in ra)
            for ra, rb in zip(got, serial_native))
    finally:
        for p in reversed(procs):
            p.terminate()
        for p in reversed(procs):
            try:
                p.wait(timeout=20)
            except subprocess.TimeoutExpired:
                p.kill()
                p.wait()
        logs.close()


def test_a_discarded_step_and_a_missing_binary_are_failed_runs(system):
    job = native.job(system, 1.0, 0.25, "jacobi", 0.5, None)
    (r,) = native.run_chunk(job, native.runs(system, job, [(0, {})]))
    assert r["status"] == "failed"
    assert r["error"].startswith("fmi2DoStep failed with status 2 (discard).")
    assert "(FMU log: vehicle: fmi2DoStep: integration from t = 0.25 s to 0.5 s failed" in r["error"]
    gone = dict(job, components=[dict(job["components"][0], library="/nonexistent/FlappingWing.so"), job["components"][1]])
    a, b = native.run_chunk(gone, native.runs(system, gone, [(0, {}), (1, {})]))
    assert a["status"] == b["status"] == "failed"
    assert a["error"].startswith("cannot load /nonexistent/FlappingWing.so") and b["error"] == a["error"]


def package_variant(path: Path, change) -> Path:
    """A copy of the package with each entry passed through change(name, bytes) (None: left out)."""
    with zipfile.ZipFile(ssp.SSP) as src, zipfile.ZipFile(path, "w") as dst:
        for item in src.infolist():
            data = change(item.filename, src.read(item))
            if data is not None:
                dst.writestr(item, data)
    return path


@pytest.mark.parametrize("case, message", [
    ("connection", r"not a usable SSP package: ValueError: connection .*no connector vehicle.crankTorq"),
    ("variable", r"the package names motor.crankTorq, which its FMU does not have"),
    ("fmu", r"component motor: resources/DcMotorDrive.fmu is not a usable FMU: FileNotFoundError"),
    ("zip", r"not a usable SSP package: BadZipFile"),
])
def test_a_wrong_package_is_refused_before_any_run(tmp_path, case, message):
    bad = tmp_path / "bad.ssp"
    ssd = "SystemStructure.ssd"
    if case == "connection":  # a connection to a connector the SSD does not declare
        package_variant(bad, lambda f, b: b.replace(b'endConnector="crankTorque"', b'endConnector="crankTorq"') if f == ssd else b)
    elif case == "variable":  # connectors and connections agree, the FMUs have no such variable
        package_variant(bad, lambda f, b: b.replace(b'"crankTorque"', b'"crankTorq"') if f == ssd else b)
    elif case == "fmu":
        package_variant(bad, lambda f, b: None if f == "resources/DcMotorDrive.fmu" else b)
    else:
        bad.write_text("not a zip")
    spec = tmp_path / "bad.toml"
    spec.write_text(SPEC.replace("target/ssp/FlappingVehicle.ssp", str(bad)))
    with pytest.raises(campaign.SpecError, match=message):
        campaign.run_campaign(spec, tmp_path / "out", serial=True, progress=False)
    assert not (tmp_path / "out").exists()


@pytest.mark.parametrize("tolerance", [float("nan"), -1e-6, 0.0, float("inf")])
def test_the_master_refuses_a_job_with_a_bad_tolerance(system, tolerance):
    job = native.job(system, 1.0, 0.25, "jacobi", 0.5, None, tolerance)
    with pytest.raises(RuntimeError, match="cosim-master refused its input: cosim-master: the job line: tolerance .* finite positive"):
        native.run_chunk(job, native.runs(system, job, [(0, {})]))


def test_a_missing_master_is_a_clear_error(spec_file, tmp_path, monkeypatch):
    monkeypatch.setenv("COSIM_MASTER", str(tmp_path / "no-such-master"))
    with pytest.raises(native.MasterMissing, match=r"cargo build --release -p cosim-master"):
        campaign.run_campaign(spec_file, tmp_path / "out", serial=True, progress=False)


BROKEN_C = r"""
#include <stdlib.h>
#include <string.h>
/* A deliberately broken co-simulation FMU: the crank turns at 3 Hz; with crash = 1 its doStep
   dereferences NULL after 0.1 s, with crash = 2 it aborts, with crash = 3 it never returns
   after 0.1 s. Value references: 0 crankAngle, 1..7 the other outputs (0), 100 crash. */
typedef struct { double t, crash; } inst;
void *fmi2Instantiate(const char *n, int k, const char *g, const char *r, const void *cb, int v, int l) { return calloc(1, sizeof(inst)); }
void fmi2FreeInstance(void *c) { free(c); }
int fmi2SetupExperiment(void *c, int td, double tol, double t0, int sd, double t1) { ((inst *)c)->t = t0; return 0; }
int fmi2EnterInitializationMode(void *c) { return 0; }
int fmi2ExitInitializationMode(void *c) { return 0; }
int fmi2Terminate(void *c) { return 0; }
int fmi2GetReal(void *c, const unsigned *vr, size_t n, double *v) {
    inst *s = c;
    for (size_t i = 0; i < n; i++) v[i] = vr[i] == 0 ? 6.283185307179586 * 3.0 * s->t : vr[i] == 100 ? s->crash : 0.0;
    return 0;
}
int fmi2SetReal(void *c, const unsigned *vr, size_t n, const double *v) {
    for (size_t i = 0; i < n; i++) if (vr[i] == 100) ((inst *)c)->crash = v[i];
    return 0;
}
int fmi2GetBoolean(void *c, const unsigned *vr, size_t n, int *v) { memset(v, 0, n * sizeof *v); return 0; }
int fmi2DoStep(void *c, double t, double h, int x) {
    inst *s = c;
    if (s->crash == 1.0 && t > 0.1) *(volatile int *)0 = 1;
    if (s->crash == 2.0) abort();
    if (s->crash == 3.0 && t > 0.1) for (volatile int spin = 1; spin;) {}
    s->t = t + h;
    return 0;
}
"""

OUTPUTS = ["crankAngle", "crankSpeed", "lift", "thrust", "kineticEnergy", "potentialEnergy", "aeroWork", "crankWork"]


def broken_fmu(d: Path) -> Path:
    so = d / "Broken.so"
    subprocess.run(["gcc", "-shared", "-fPIC", "-O1", "-o", str(so), "-x", "c", "-"], input=BROKEN_C, text=True, check=True)
    variables = "".join(
        f'<ScalarVariable name="{n}" valueReference="{i}" causality="output" variability="continuous"><Real/></ScalarVariable>'
        for i, n in enumerate(OUTPUTS))
    variables += ('<ScalarVariable name="crash" valueReference="100" causality="parameter" variability="fixed">'
                  '<Real start="0"/></ScalarVariable>')
    unknowns = "".join(f'<Unknown index="{i + 1}"/>' for i in range(len(OUTPUTS)))
    md = ('<?xml version="1.0" encoding="UTF-8"?>'
          '<fmiModelDescription fmiVersion="2.0" modelName="Broken" guid="{broken}" numberOfEventIndicators="0">'
          '<CoSimulation modelIdentifier="Broken"/>'
          '<DefaultExperiment startTime="0" stopTime="0.5" stepSize="0.001"/>'
          f'<ModelVariables>{variables}</ModelVariables>'
          f'<ModelStructure><Outputs>{unknowns}</Outputs></ModelStructure></fmiModelDescription>')
    fmu = d / "Broken.fmu"
    with zipfile.ZipFile(fmu, "w") as z:
        z.writestr("modelDescription.xml", md)
        z.write(so, "binaries/linux64/Broken.so")
    return fmu


def test_a_crashing_fmu_costs_only_its_run(tmp_path):
    fmu = broken_fmu(tmp_path)
    spec = tmp_path / "broken.toml"
    spec.write_text(f'[system]\nfmu = "{fmu}"\n[experiment]\nstop_time = 0.9\nwindow = 0.9\n'
                    '[parameters]\n"vehicle.crash" = { values = [0.0, 1.0, 0.0, 2.0, 0.0] }\n')
    s = campaign.run_campaign(spec, tmp_path / "out", serial=True, progress=False)
    rows = rows_of(tmp_path / "out" / "results.parquet")
    assert s["complete"] and [r["status"] for r in rows] == ["ok", "failed", "ok", "failed", "ok"], rows
    assert "died with signal 11 (SIGSEGV) during this run" in rows[1]["error"]
    assert "died with signal 6 (SIGABRT) during this run" in rows[3]["error"]
    for r in rows[0::2]:
        assert r["error"] is None and abs(r["frequency_Hz"] - 3.0) < 1e-9 and r["revolutions"] == 1.0


def test_a_hanging_fmu_costs_only_its_run(tmp_path, monkeypatch):
    """A run whose FMU never returns from fmi2DoStep gives no result within COSIM_RUN_TIMEOUT:
    its master process is killed, the run is kept as failed saying so, and the runs after it
    go on in a new process."""
    monkeypatch.setenv("COSIM_RUN_TIMEOUT", "2")
    fmu = broken_fmu(tmp_path)
    spec = tmp_path / "hang.toml"
    spec.write_text(f'[system]\nfmu = "{fmu}"\n[experiment]\nstop_time = 0.9\nwindow = 0.9\n'
                    '[parameters]\n"vehicle.crash" = { values = [0.0, 3.0, 0.0] }\n')
    t0 = time.perf_counter()
    s = campaign.run_campaign(spec, tmp_path / "out", serial=True, progress=False)
    rows = rows_of(tmp_path / "out" / "results.parquet")
    assert s["complete"] and [r["status"] for r in rows] == ["ok", "failed", "ok"], rows
    assert "no result within 2 s" in rows[1]["error"], rows[1]["error"]
    assert time.perf_counter() - t0 < 30
