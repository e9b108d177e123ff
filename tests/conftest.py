"""Shared fixtures for the FMU tests: the packaged FMU, the library's cycle means and an
fmpy slave whose logger messages are captured."""

import ctypes
import json
import os
import pathlib
import shutil
import subprocess
from ctypes import CFUNCTYPE, c_char_p, c_int, c_void_p

import pytest
from fmpy import extract, read_model_description
from fmpy import calloc, free
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

# The FMU always calls the logger as (env, name, status, category, "%s", message). On the
# x86-64 and aarch64 System V ABIs those six integer arguments reach a six-argument callback
# exactly as passed, so each instance gets its own logger without fmpy's process-wide
# formatting proxy (addLoggerProxy keeps one global logger: a freed instance's callback
# would be called by the next instance).
LoggerWithMessageTYPE = CFUNCTYPE(None, c_void_p, c_char_p, c_int, c_char_p, c_char_p, c_char_p)

ROOT = pathlib.Path(__file__).resolve().parent.parent
FMU = ROOT / "target" / "fmu" / "FlappingWing.fmu"


@pytest.fixture(scope="session")
def fmu_path():
    assert FMU.is_file(), f"{FMU} is missing: run `cargo run --release -p packaging`"
    return str(FMU)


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


class LoggedSlave:
    """An fmpy FMU2Slave whose logger messages are kept in `messages` as (status, category, text)."""

    def __init__(self, md, unzipped, name="instance", logging_on=False):
        self.md = md
        self.messages = []

        def logger(env, instance_name, status, category, fmt, message):
            text = message.decode() if fmt == b"%s" else fmt.decode()
            self.messages.append((status, category.decode(), text))

        self._logger = LoggerWithMessageTYPE(logger)
        cb = fmi2CallbackFunctions()
        cb.logger = ctypes.cast(self._logger, fmi2CallbackLoggerTYPE)
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        self._callbacks = cb
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=unzipped,
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate(callbacks=cb, loggingOn=logging_on)

    def text(self):
        return "\n".join(m for _, _, m in self.messages)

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
        self.fmu.freeInstance()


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
