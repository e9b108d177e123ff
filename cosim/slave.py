"""One FMI 2.0 co-simulation slave through fmpy's FMU2Slave, shared by the masters, the
campaigns and the tests: name-based access and the FMU's log messages kept per instance."""

from __future__ import annotations

import ctypes
from ctypes import CFUNCTYPE, c_char_p, c_int, c_void_p
from pathlib import Path

from fmpy import calloc, free, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

from . import ssp

# The project's FMUs always call the logger as (env, name, status, category, "%s", message).
# On the x86-64 and aarch64 System V ABIs those six integer arguments reach a six-argument
# callback exactly as passed, so each instance gets its own logger without fmpy's
# process-wide formatting proxy (addLoggerProxy keeps one global logger: a freed instance's
# callback would be called by the next instance).
LoggerWithMessageTYPE = CFUNCTYPE(None, c_void_p, c_char_p, c_int, c_char_p, c_char_p, c_char_p)

_descriptions: dict[Path, object] = {}


def model_description(fmu: Path):
    """fmpy's model description of an FMU file (cached per process)."""
    fmu = Path(fmu).resolve()
    if fmu not in _descriptions:
        _descriptions[fmu] = read_model_description(str(fmu))
    return _descriptions[fmu]


class Slave:
    """An instantiated FMU2Slave. `messages` keeps the FMU's log as (status, category, text)."""

    def __init__(self, md, unzipped: str | Path, name: str = "instance", logging_on: bool = False):
        self.md = md
        self.name = name
        self.messages: list[tuple[int, str, str]] = []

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
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=str(unzipped),
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        self.fmu.instantiate(callbacks=cb, loggingOn=logging_on)
        self._open = True

    @classmethod
    def from_fmu(cls, fmu: Path, name: str, logging_on: bool = False) -> "Slave":
        """Instantiates an FMU file (extracted once per content, see ssp.extract)."""
        return cls(model_description(fmu), ssp.extract(Path(fmu)), name, logging_on)

    def has(self, name: str) -> bool:
        return name in self.vr

    def text(self) -> str:
        return "\n".join(m for _, _, m in self.messages)

    def set_real(self, names, values):
        self.fmu.setReal([self.vr[n] for n in names], [float(v) for v in values])

    def get_real(self, names):
        return self.fmu.getReal([self.vr[n] for n in names])

    def do_step(self, t: float, h: float):
        status = self.fmu.doStep(currentCommunicationPoint=t, communicationStepSize=h)
        if status not in (0, None):
            raise RuntimeError(f"{self.name}: doStep returned status {status} at t = {t}: {self.text()}")

    def close(self, terminate: bool = True):
        if self._open:
            if terminate:
                self.fmu.terminate()
            self.fmu.freeInstance()
            self._open = False
