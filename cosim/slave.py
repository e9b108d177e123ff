"""One FMI 2.0 co-simulation slave through fmpy's FMU2Slave, shared by the masters, the
campaigns and the tests: name-based access and the FMU's log messages kept per instance."""

from __future__ import annotations

import ctypes
import itertools
from pathlib import Path

from fmpy import calloc, free, read_model_description
from fmpy.logging import addLoggerProxy
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)

from . import ssp

# The FMU's variadic logger call (env, name, status, category, format, ...) is formatted by
# fmpy's native proxy (addLoggerProxy, vsnprintf), as the FMU wrote it: "%s" for the project's
# FMUs, "%g", "%d" ... for others (tests/third_party). The proxy keeps one process-wide Python
# logger, so every instance shares this one callback, created once and never freed; it finds
# the instance's message list by the component environment (a key per instance). The proxy
# formats into 2048 bytes: a longer message keeps its first 2047 (cosim-master keeps it whole).
_messages: dict[int, list[tuple[int, str, str]]] = {}
_keys = itertools.count(1)


def _log(env, instance_name, status, category, message):
    target = _messages.get(env or 0)
    if target is not None:
        target.append((status, (category or b"").decode(errors="replace"), (message or b"").decode(errors="replace")))


_LOGGER = fmi2CallbackLoggerTYPE(_log)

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
        self._key = next(_keys)
        _messages[self._key] = self.messages
        cb = fmi2CallbackFunctions()
        cb.logger = _LOGGER
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        cb.componentEnvironment = self._key
        addLoggerProxy(ctypes.byref(cb))
        self._callbacks = cb
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        self.fmu = FMU2Slave(guid=md.guid, unzipDirectory=str(unzipped),
                             modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        try:
            self.fmu.instantiate(callbacks=cb, loggingOn=logging_on)
        except Exception as e:
            _messages.pop(self._key, None)
            if self.messages:  # why, in cosim-master's wording (cosim-master/src/fmi.rs)
                raise RuntimeError(f"{e} (FMU log: {name}: {self.text()})") from e
            raise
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
            _messages.pop(self._key, None)
