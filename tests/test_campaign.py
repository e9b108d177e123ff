"""flapping-campaign (cosim/campaign.py) on a small campaign of the SSP package: 2 throttles x
2 crank lengths (one of them, 5 cm, longer than the coupler: inside the published range
(0, 10] m, so the campaign takes it, but the vehicle FMU refuses the linkage), 0.7 s from rest.

- a local Dask cluster with 2 workers gives the serial result bit for bit;
- the failing runs are rows with status "failed" and the FMU's reason, not dropped;
- an interrupted campaign resumes: only the missing runs are computed, the result is the same;
- the spec's errors name what is wrong; the sampled designs are reproducible.
"""

import json
import math
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

from conftest import rows_of, same_rows
from cosim import campaign, ssp

pytestmark = pytest.mark.usefixtures("ssp_package")

SPEC = """
[system]
ssp = "target/ssp/FlappingVehicle.ssp"

[experiment]
stop_time = 0.7
step = 1e-3
scheme = "jacobi"
window = 0.7

[parameters]
"motor.throttle" = { values = [0.8, 0.9] }
"vehicle.crankLength" = { values = [0.006, 0.05] }
"""


@pytest.fixture(scope="module")
def spec_file(tmp_path_factory):
    p = tmp_path_factory.mktemp("spec") / "small.toml"
    p.write_text(SPEC)
    return p


@pytest.fixture(scope="module")
def serial(spec_file, tmp_path_factory):
    out = tmp_path_factory.mktemp("serial")
    summary = campaign.run_campaign(spec_file, out, serial=True, progress=False)
    return out, summary, rows_of(out / "results.parquet")


def test_serial_campaign_rows_metrics_and_failures(serial):
    out, summary, rows = serial
    assert summary["complete"] and summary["computed"] == 4 and summary["failed"] == 2
    assert [r["run_id"] for r in rows] == [0, 1, 2, 3]
    assert [(r["motor.throttle"], r["vehicle.crankLength"]) for r in rows] == [
        (0.8, 0.006), (0.8, 0.05), (0.9, 0.006), (0.9, 0.05)]
    for r in rows:
        if r["vehicle.crankLength"] > 0.01:
            assert r["status"] == "failed"
            assert "fmi2ExitInitializationMode" in r["error"] and "invalid linkage" in r["error"], r["error"]
            assert all(r[m] is None for m in campaign.METRICS)
        else:
            assert r["status"] == "ok" and r["error"] is None
            assert 2.5 < r["frequency_Hz"] < 4.5 and r["revolutions"] >= 1
            assert r["mean_lift_N"] > 0 and r["mean_battery_power_W"] > 0
            # The coupled run's energy balance closes to the Jacobi coupling error.
            assert abs(r["energy_residual_relative"]) < 5e-3
            # The 240 mAh battery does not reach its cutoff in 0.7 s: the column is there and null.
            assert r["time_to_cutoff_s"] is None
    ok = [r for r in rows if r["status"] == "ok"]
    assert ok[1]["frequency_Hz"] > ok[0]["frequency_Hz"]  # more throttle, faster
    assert (out / "report.md").exists() and (out / "metrics.svg").exists()


def test_time_to_cutoff_of_a_battery_that_empties(tmp_path):
    # 5e-5 A.h = 0.18 A.s: at the spin-up current (~1 A) the drive's battery protection
    # (driveCutOff) opens within the 0.7 s run; the battery then delivers nothing more.
    spec = tmp_path / "empty.toml"
    spec.write_text(SPEC.replace(
        '"vehicle.crankLength" = { values = [0.006, 0.05] }',
        '"motor.batteryCapacity" = { values = [5e-5] }').replace("[0.8, 0.9]", "[0.9]"))
    campaign.run_campaign(spec, tmp_path / "out", serial=True, progress=False)
    (r,) = rows_of(tmp_path / "out" / "results.parquet")
    assert r["status"] in ("ok", "unsettled"), r["error"]
    assert r["time_to_cutoff_s"] is not None and 0.0 < r["time_to_cutoff_s"] < 0.7
    assert r["final_state_of_charge"] == 0.0


def test_parquet_metadata_has_the_spec_and_versions(serial):
    import pyarrow.parquet as pq

    out, _, _ = serial
    meta = pq.read_schema(out / "results.parquet").metadata
    assert meta[b"flapping.spec"].decode() == SPEC
    versions = json.loads(meta[b"flapping.versions"])
    assert {"fmpy", "dask", "distributed", "pyarrow", "numpy", "python"} <= set(versions)
    assert set(json.loads(meta[b"flapping.metrics"])) == set(campaign.METRICS)


def test_two_dask_workers_give_the_serial_rows_bit_for_bit(serial, spec_file, tmp_path):
    summary = campaign.run_campaign(spec_file, tmp_path, workers=2, progress=False)
    assert summary["engine"].startswith("dask LocalCluster") and summary["computed"] == 4
    same_rows(rows_of(tmp_path / "results.parquet"), serial[2])


def test_an_interrupted_campaign_resumes_without_recomputing(serial, spec_file, tmp_path):
    first = campaign.run_campaign(spec_file, tmp_path, serial=True, progress=False, limit=2)
    assert first["computed"] == 2 and not first["complete"]
    assert not (tmp_path / "results.parquet").exists()
    # A part cut off by the interruption is recomputed, not trusted.
    (tmp_path / "runs" / "000003.json").write_text('{"row": {"run_id": 3, "motor.thr')
    stamp = {p.name: p.stat().st_mtime_ns for p in (tmp_path / "runs").glob("00000[01].json")}
    second = campaign.run_campaign(spec_file, tmp_path, serial=True, progress=False)
    assert second["already_done"] == 2 and second["computed"] == 2 and second["complete"]
    assert {p.name: p.stat().st_mtime_ns for p in (tmp_path / "runs").glob("00000[01].json")} == stamp
    same_rows(rows_of(tmp_path / "results.parquet"), serial[2])
    # Another spec in the same directory is refused.
    other = tmp_path / "other.toml"
    other.write_text(SPEC.replace("0.9]", "0.95]"))
    with pytest.raises(campaign.SpecError, match="another campaign"):
        campaign.run_campaign(other, tmp_path, serial=True, progress=False)


@pytest.mark.parametrize("change, message", [
    (('"motor.throttle" = { values = [0.8, 0.9] }', '"motor.throtle" = { values = [0.8, 0.9] }'),
     "unknown parameter 'motor.throtle'"),
    (('"motor.throttle" = { values = [0.8, 0.9] }', '"wing.throttle" = { values = [0.8] }'),
     "unknown parameter 'wing.throttle'"),
    (('"motor.throttle" = { values = [0.8, 0.9] }', '"motor.throttle" = { values = [] }'),
     "'motor.throttle': empty grid"),
    (('"motor.throttle" = { values = [0.8, 0.9] }', '"motor.throttle" = { linspace = [0.8, 0.9, 0] }'),
     "'motor.throttle': empty grid"),
    (('"motor.throttle" = { values = [0.8, 0.9] }', '"motor.throttle" = { linspace = [0.9, 0.8, 3] }'),
     "'motor.throttle': bad bounds"),
    (('"motor.throttle" = { values = [0.8, 0.9] }', '"motor.throttle" = { uniform = [0.9, 0.8] }\n[sampling]\nsamples = 2\nseed = 1'),
     "'motor.throttle': bad bounds"),
    (('"motor.throttle" = { values = [0.8, 0.9] }', '"motor.throttle" = { uniform = [0.8, 0.9] }'),
     "need a [sampling] table"),
    (('"motor.throttle" = { values = [0.8, 0.9] }', '"motor.batteryCells" = { values = [1.0, 2.0] }'),
     "only Real variables can be varied, batteryCells is Integer"),
    (('scheme = "jacobi"', 'scheme = "newton"'), "scheme must be one of"),
    (('window = 0.7', 'window = 2.0'), "window must be in"),
    (('window = 0.7', 'window = 0.7\ntolerance = 0.0'), "tolerance must be a relative tolerance in (0, 1), got 0.0"),
    (('window = 0.7', 'window = 0.7\ntolerance = "1e-6"'), "tolerance must be a relative tolerance in (0, 1), got '1e-6'"),
    (('window = 0.7', 'window = 0.7\ntolerance = true'), "tolerance must be a relative tolerance"),
])
def test_spec_errors_name_what_is_wrong(change, message):
    text = SPEC.replace(*change)
    assert text != SPEC
    with pytest.raises(campaign.SpecError) as e:
        campaign.parse_spec(text)
    assert message in str(e.value), str(e.value)


def test_the_command_reports_a_bad_spec(tmp_path):
    bad = tmp_path / "bad.toml"
    bad.write_text(SPEC.replace('"motor.throttle"', '"motor.nosuch"'))
    exe = Path(sys.executable).parent / "flapping-campaign"
    cmd = [str(exe)] if exe.exists() else [sys.executable, "-m", "cosim.campaign"]
    r = subprocess.run(cmd + [str(bad), "--out", str(tmp_path / "o")], capture_output=True, text=True)
    assert r.returncode != 0
    assert "unknown parameter 'motor.nosuch'" in r.stderr, r.stderr


def test_sampled_designs_are_reproducible_latin_hypercubes():
    text = SPEC.replace('"vehicle.crankLength" = { values = [0.006, 0.05] }',
                        '"motor.batteryCapacity" = { uniform = [0.2, 0.3] }\n'
                        '"vehicle.twistRate" = { uniform = [0.6, 1.2] }\n'
                        '[sampling]\nmethod = "lhs"\nsamples = 5\nseed = 7')
    spec = campaign.parse_spec(text)
    design = spec.design()
    assert design == campaign.parse_spec(text).design()
    assert len(design) == 2 * 5
    assert [r["motor.throttle"] for r in design] == [0.8] * 5 + [0.9] * 5
    for name, (lo, hi) in (("motor.batteryCapacity", (0.2, 0.3)), ("vehicle.twistRate", (0.6, 1.2))):
        x = np.array([r[name] for r in design[:5]])
        # One sample in each of the 5 strata of the range.
        assert sorted(np.floor((x - lo) / (hi - lo) * 5).astype(int)) == [0, 1, 2, 3, 4]
    other = campaign.parse_spec(text.replace("seed = 7", "seed = 8")).design()
    assert other != design
    rnd = campaign.parse_spec(text.replace('method = "lhs"', 'method = "random"')).design()
    assert all(0.2 <= r["motor.batteryCapacity"] < 0.3 and not math.isnan(r["vehicle.twistRate"]) for r in rnd)


def test_a_campaign_of_the_vehicle_fmu_alone(tmp_path):
    """[system] fmu = ...: the vehicle alone, torque-driven by its crankTorque start value, from
    its default start speed; the battery metrics are null, the residual is the vehicle's own."""
    spec = tmp_path / "alone.toml"
    spec.write_text('[system]\nfmu = "target/fmu/FlappingWing.fmu"\n'
                    '[experiment]\nstop_time = 0.7\nwindow = 0.6\n'
                    '[parameters]\n"vehicle.crankTorque" = { values = [0.06, 0.07] }\n')
    s = campaign.run_campaign(spec, tmp_path / "out", serial=True, progress=False)
    rows = rows_of(tmp_path / "out" / "results.parquet")
    assert s["complete"] and [r["status"] for r in rows] == ["ok", "ok"]
    assert rows[1]["frequency_Hz"] > rows[0]["frequency_Hz"] > 2.0
    assert all(r["battery_energy_J"] is None and r["mean_battery_power_W"] is None for r in rows)
    assert all(abs(r["energy_residual_relative"]) < 1e-6 for r in rows)
