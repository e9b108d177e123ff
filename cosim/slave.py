"""One co-simulation slave through fmpy's FMU2Slave (FMI 2.0) or FMU3Slave (FMI 3.0, behind the
same calls), shared by the masters, the campaigns and the tests: name-based access and the
FMU's log messages kept per instance."""

from __future__ import annotations

import ctypes
import itertools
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

try:  # fmpy ships the proxy for linux64, win64, win32 and darwin64 only
    from fmpy.logging import addLoggerProxy
except OSError:
    addLoggerProxy = None

# Without the proxy (e.g. on aarch64 Linux): the six arguments of a call with the format "%s"
# (the project's FMUs') reach a six-argument callback exactly as passed on the System V ABIs;
# another format is kept as it is, unformatted (its sixth argument, which may be no pointer, is
# then never read).
_SixArgumentLoggerTYPE = ctypes.CFUNCTYPE(None, ctypes.c_void_p, ctypes.c_char_p, ctypes.c_int, ctypes.c_char_p,
                                          ctypes.c_char_p, ctypes.c_void_p)


def _log_six(env, instance_name, status, category, fmt, message):
    _log(env, instance_name, status, category, ctypes.string_at(message) if fmt == b"%s" and message else fmt)


_LOGGER_SIX = _SixArgumentLoggerTYPE(_log_six)

_descriptions: dict[Path, object] = {}


class _Fmi3:
    """An FMI 3.0 co-simulation instance (fmpy's FMU3Slave) behind the FMU2Slave calls the
    masters make: setupExperiment's times and tolerance go to fmi3EnterInitializationMode,
    getReal and setReal are fmi3GetFloat64 and fmi3SetFloat64 (scalars), doStep is fmi3DoStep
    (a request to terminate the simulation fails the step), as cosim-master/src/fmi.rs does."""

    def __init__(self, fmu):
        self.fmu = fmu
        self._experiment = (None, 0.0, None)

    def setupExperiment(self, tolerance=None, startTime=0.0, stopTime=None):
        self._experiment = (tolerance, startTime, stopTime)

    def enterInitializationMode(self):
        tolerance, start, stop = self._experiment
        self.fmu.enterInitializationMode(tolerance=tolerance, startTime=start, stopTime=stop)

    def exitInitializationMode(self):
        self.fmu.exitInitializationMode()

    def getReal(self, vr):
        return self.fmu.getFloat64(vr)

    def setReal(self, vr, values):
        self.fmu.setFloat64(vr, values)

    def getBoolean(self, vr):
        return self.fmu.getBoolean(vr)

    def doStep(self, currentCommunicationPoint, communicationStepSize):
        _, terminate, _, _ = self.fmu.doStep(currentCommunicationPoint, communicationStepSize)
        if terminate:
            raise RuntimeError(f"fmi3DoStep at t = {currentCommunicationPoint} asked to terminate the simulation")

    def terminate(self):
        self.fmu.terminate()

    def freeInstance(self):
        self.fmu.freeInstance()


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
        self.vr = {v.name: v.valueReference for v in md.modelVariables}
        if md.fmiVersion.startswith("3"):
            self._instantiate3(md, unzipped, name, logging_on)
            self._open = True
            return
        self._key = next(_keys)
        _messages[self._key] = self.messages
        cb = fmi2CallbackFunctions()
        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        cb.componentEnvironment = self._key
        if addLoggerProxy is not None:
            cb.logger = _LOGGER
            addLoggerProxy(ctypes.byref(cb))
        else:
            cb.logger = ctypes.cast(_LOGGER_SIX, fmi2CallbackLoggerTYPE)
        self._callbacks = cb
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

    def _instantiate3(self, md, unzipped, name: str, logging_on: bool):
        """fmi3InstantiateCoSimulation with logging on (FMI 3.0 logs nothing without it) and,
        unless `logging_on`, only the FMU's logStatus* categories, the status-OK messages of
        the instantiation dropped (as cosim-master does)."""
        from fmpy.fmi3 import FMU3Slave

        self._key = None

        def log(env, status, category, message):
            self.messages.append((status, (category or b"").decode(errors="replace"),
                                  (message or b"").decode(errors="replace")))

        self._log3 = log
        fmu = FMU3Slave(guid=md.instantiationToken, unzipDirectory=str(unzipped),
                        modelIdentifier=md.coSimulation.modelIdentifier, instanceName=name)
        try:
            fmu.instantiate(loggingOn=True, logMessage=log)
        except Exception as e:
            why = f" (FMU log: {name}: {self.text()})" if self.messages else ""
            raise RuntimeError(f"Failed to instantiate model{why}") from e
        categories = [c.name for c in md.logCategories if c.name.startswith("logStatus")]
        if categories and not logging_on:
            fmu.setDebugLogging(True, categories)
            self.messages[:] = [m for m in self.messages if m[0] != 0]
        self.fmu = _Fmi3(fmu)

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
            if self._key is not None:
                _messages.pop(self._key, None)
