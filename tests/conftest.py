"""Shared fixtures for the FMU tests: the packaged FMUs and SSP package (each test that needs
one fails, never skips, when it is missing), the library's cycle means and an fmpy slave whose
logger messages are captured (cosim.slave.Slave, the masters' wrapper)."""

import json
import os
import pathlib
import shutil
import subprocess

import numpy as np
import pytest
from fmpy import extract, read_model_description

from cosim import ssp
from cosim.slave import Slave

ROOT = pathlib.Path(__file__).resolve().parent.parent


def packaged(path):
    """A file `cargo run --release -p packaging` builds: a failed test, never a skip, when it
    is missing (scripts/test.sh builds it first)."""
    path = pathlib.Path(path)
    assert path.is_file(), f"{path} is missing: run `cargo run --release -p packaging`"
    return str(path)


def same_bits(a, b) -> bool:
    """Whether two numbers or arrays are the same doubles, bit for bit."""
    return np.asarray(a, dtype=np.float64).tobytes() == np.asarray(b, dtype=np.float64).tobytes()


def same_rows(a, b):
    """Asserts two campaigns' rows are the same: as many, the same keys, every float the
    same double bit for bit and every other value equal."""
    assert len(a) == len(b)
    for ra, rb in zip(a, b):
        assert ra.keys() == rb.keys()
        for k in ra:
            x, y = ra[k], rb[k]
            if isinstance(x, float) and isinstance(y, float):
                assert same_bits(x, y), (ra["run_id"], k, x, y)
            else:
                assert x == y, (ra["run_id"], k, x, y)


def rows_of(path):
    """The rows of a campaign's Parquet table, as dicts."""
    import pyarrow.parquet as pq

    return pq.read_table(path).to_pylist()


def binaries_in(names, identifier, fmi2=True):
    """The binaries of an archive's `names`, checked: the host's (linux64 or x86_64-linux)
    always, the Windows and aarch64 ones both or neither (`--platforms all`; both when
    PLATFORMS_REQUIRED=1, as in scripts/test.sh), nothing else under binaries/."""
    host = f"binaries/{'linux64' if fmi2 else 'x86_64-linux'}/{identifier}.so"
    others = {f"binaries/{'win64' if fmi2 else 'x86_64-windows'}/{identifier}.dll",
              f"binaries/aarch64-linux/{identifier}.so"}
    found = {n for n in names if n.startswith("binaries/")}
    assert host in found, f"{host} is missing"
    rest = found - {host}
    assert rest in (set(), others), f"unexpected binaries {sorted(rest)}"
    if os.environ.get("PLATFORMS_REQUIRED") == "1":
        assert rest == others, "built without --platforms all"
    return found


@pytest.fixture(scope="session")
def fmu_path():
    """target/fmu/FlappingWing.fmu."""
    return packaged(ROOT / "target" / "fmu" / "FlappingWing.fmu")


@pytest.fixture(scope="session")
def motor_fmu():
    """target/fmu/DcMotorDrive.fmu."""
    return packaged(ROOT / "target" / "fmu" / "DcMotorDrive.fmu")


@pytest.fixture(scope="session")
def ssp_package():
    """target/ssp/FlappingVehicle.ssp (both FMUs coupled)."""
    return packaged(ssp.SSP)


@pytest.fixture(scope="session")
def model_description(fmu_path):
    return read_model_description(fmu_path)


@pytest.fixture(scope="session")
def unzipped(fmu_path, tmp_path_factory):
    d = tmp_path_factory.mktemp("fmu")
    extract(fmu_path, str(d))
    return str(d)


@pytest.fixture(scope="session")
def cycle_means():
    """The library's constant-speed cycle means (model::cycle), printed by the packaging crate."""
    cargo = os.environ.get("CARGO", shutil.which("cargo") or "cargo")
    out = subprocess.run(
        [cargo, "run", "-q", "--release", "-p", "packaging", "--", "--print-cycle-means"],
        cwd=ROOT, check=True, capture_output=True, text=True,
    ).stdout
    return json.loads(out)


class LoggedSlave(Slave):
    """The shared fmpy slave (cosim.slave.Slave, which keeps the logger messages in `messages`
    as (status, category, text)) with the vehicle tests' helpers."""

    def init(self, reals=None, prescribed=False, start=0.0):
        f = self.fmu
        f.setupExperiment(startTime=start)
        f.setBoolean([self.vr["prescribedSpeed"]], [prescribed])
        for name, value in (reals or {}).items():
            f.setReal([self.vr[name]], [value])
        f.enterInitializationMode()
        f.exitInitializationMode()

    def get(self, *names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def run(self, t0, n, h, torque):
        """n steps of h from t0 with crankTorque = torque(t) set at each communication point."""
        rows = []
        for k in range(n):
            t = t0 + k * h
            self.fmu.setReal([self.vr["crankTorque"]], [torque(t)])
            self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
            rows.append(self.get("crankAngle", "crankSpeed", "lift", "thrust", "loadTorque", "kineticEnergy"))
        return rows

    def close(self):
        super().close(terminate=False)


@pytest.fixture
def slave(model_description, unzipped):
    made = []

    def make(**kw):
        s = LoggedSlave(model_description, unzipped, **kw)
        made.append(s)
        return s

    yield make
    for s in made:
        s.close()
