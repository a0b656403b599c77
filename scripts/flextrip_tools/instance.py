"""A FlexTrip instance through fmpy's FMU2Slave, addressed by variable names.

`Breaker.step` calls fmi2SetReal, fmi2SetRealInputDerivatives and fmi2DoStep, and `Breaker.get` and
`Breaker.get_bool` call fmi2GetReal and fmi2GetBoolean, through the raw ctypes functions (fmpy's status
check is repeated here), so that the time inside the FMU can be measured around exactly those calls
(`timing=True`)."""
from __future__ import annotations

import pathlib
import struct
import time
from ctypes import byref

from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2Boolean,
    fmi2CallbackLoggerTYPE,
    fmi2Integer,
    fmi2Real,
    fmi2True,
    fmi2ValueReference,
    fmi2Warning,
)
from fmpy.fmi1 import FMICallException
from fmpy.logging import addLoggerProxy

ROOT = pathlib.Path(__file__).resolve().parents[2]
DEFAULT_FMU = ROOT / "fmu" / "FlexTrip.fmu"


class MissingVariable(KeyError):
    """The FMU has no variable of this name (an older FMU than the scenario needs)."""


class Package:
    """The FMU read and unpacked once; instances are made from it."""

    def __init__(self, fmu: str | pathlib.Path = DEFAULT_FMU, unzipdir: str | None = None):
        self.path = str(fmu)
        self.md = read_model_description(self.path)
        self.unzipdir = unzipdir or extract(self.path)
        self.vars = {v.name: v for v in self.md.modelVariables}
        self.vr = {n: v.valueReference for n, v in self.vars.items()}

    def has(self, *names: str) -> bool:
        return all(n in self.vr for n in names)

    def missing(self, *names: str) -> list[str]:
        return [n for n in names if n not in self.vr]

    def outputs(self) -> list[tuple[str, str]]:
        """(name, type) of every output, in model-description order."""
        return [(v.name, v.type) for v in self.md.modelVariables if v.causality == "output"]

    def instance(self, name="flextrip", params: dict | None = None, start=0.0, stop=None, log=False,
                 timing=False) -> "Breaker":
        return Breaker(self, name, params or {}, start, stop, log=log, timing=timing)


class Breaker:
    """One initialized instance: `step` sets the current (and its slope, when given) and advances.

    `log=True` records every log message as (status, category, text) in `messages` (all categories on);
    `timing=True` appends the wall time of each fmi2DoStep call, s, to `dostep_times`, that of the input
    calls of each `step` (fmi2SetReal and fmi2SetRealInputDerivatives) to `input_times`, and that of each
    fmi2GetReal or fmi2GetBoolean of `get` and `get_bool` to `output_times`."""

    def __init__(self, pkg: Package, name: str, params: dict, start: float, stop: float | None,
                 log: bool = False, timing: bool = False):
        self.pkg = pkg
        self.vr = pkg.vr
        self.messages: list[tuple[int, str, str]] = []
        self.f = FMU2Slave(guid=pkg.md.guid, unzipDirectory=pkg.unzipdir,
                           modelIdentifier=pkg.md.coSimulation.modelIdentifier, instanceName=name)
        if log:
            self._callbacks = self._recording_callbacks()
            self.f.instantiate(callbacks=self._callbacks, loggingOn=True)
        else:
            self.f.instantiate()
        try:
            self.f.setupExperiment(startTime=start, stopTime=stop)
            for k, v in params.items():
                self.set(k, v)
            self.f.enterInitializationMode()
            self.f.exitInitializationMode()
        except FMICallException as e:
            # the FMU's own reason (with log=True) travels with the exception; the instance is freed
            errors = [m for status, _, m in self.messages if status >= 2]
            e.fmu_message = errors[-1] if errors else None
            self.f.freeInstance()
            raise
        self.t = start
        self.timing = timing
        self.dostep_times: list[float] = []
        self.input_times: list[float] = []
        self.output_times: list[float] = []
        fn = self.f._functions
        self._do_step = fn["fmi2DoStep"]
        self._set_real = fn["fmi2SetReal"]
        self._set_derivatives = fn["fmi2SetRealInputDerivatives"]
        self._get_real = fn["fmi2GetReal"]
        self._get_boolean = fn["fmi2GetBoolean"]
        self._vr_current = self.vr["current"]
        self._current_ref = (fmi2ValueReference * 1)(self._vr_current)
        self._order_one = (fmi2Integer * 1)(1)
        self._value = (fmi2Real * 1)()
        self._slope = (fmi2Real * 1)()

    def _recording_callbacks(self):
        def logger(env, instance, status, category, message):
            self.messages.append((status, category.decode(), message.decode()))

        self._logger = fmi2CallbackLoggerTYPE(logger)  # keep a reference: ctypes does not
        cb = fmi2CallbackFunctions()
        cb.logger = self._logger
        from fmpy.fmi2 import calloc, free

        cb.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        cb.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(cb))
        return cb

    def _ref(self, name: str) -> int:
        try:
            return self.vr[name]
        except KeyError:
            raise MissingVariable(name) from None

    def set(self, name: str, value) -> None:
        """Sets a parameter by its declared type (Real, Integer, Boolean)."""
        kind = self.pkg.vars[name].type if name in self.pkg.vars else None
        vr = [self._ref(name)]
        if kind == "Boolean":
            self.f.setBoolean(vr, [bool(value)])
        elif kind in ("Integer", "Enumeration"):
            self.f.setInteger(vr, [int(value)])
        else:
            self.f.setReal(vr, [float(value)])

    def step(self, current: float, h: float, slope: float | None = None) -> None:
        """Current `current` A at the step start, `slope` A/s inside the step (None: not set), step h s."""
        c = self.f.component
        self._value[0] = current
        a = time.perf_counter()
        status = self._set_real(c, self._current_ref, 1, self._value)
        if status <= fmi2Warning and slope is not None:
            self._slope[0] = slope
            status2 = self._set_derivatives(c, self._current_ref, 1, self._order_one, self._slope)
        else:
            status2 = 0
        b = time.perf_counter()
        if status > fmi2Warning:
            raise FMICallException(function="fmi2SetReal", status=status)
        if status2 > fmi2Warning:
            raise FMICallException(function="fmi2SetRealInputDerivatives", status=status2)
        a2 = time.perf_counter()
        status = self._do_step(c, self.t, h, fmi2True)
        b2 = time.perf_counter()
        if status > fmi2Warning:
            raise FMICallException(function="fmi2DoStep", status=status)
        if self.timing:
            self.input_times.append(b - a)
            self.dostep_times.append(b2 - a2)
        self.t += h

    def get(self, *names: str) -> list[float]:
        refs = (fmi2ValueReference * len(names))(*(self._ref(n) for n in names))
        out = (fmi2Real * len(names))()
        a = time.perf_counter()
        status = self._get_real(self.f.component, refs, len(names), out)
        b = time.perf_counter()
        if status > fmi2Warning:
            raise FMICallException(function="fmi2GetReal", status=status)
        if self.timing:
            self.output_times.append(b - a)
        return list(out)

    def get_bool(self, name: str) -> bool:
        refs = (fmi2ValueReference * 1)(self._ref(name))
        out = (fmi2Boolean * 1)()
        a = time.perf_counter()
        status = self._get_boolean(self.f.component, refs, 1, out)
        b = time.perf_counter()
        if status > fmi2Warning:
            raise FMICallException(function="fmi2GetBoolean", status=status)
        if self.timing:
            self.output_times.append(b - a)
        return bool(out[0])

    def get_int(self, name: str) -> int:
        return int(self.f.getInteger([self._ref(name)])[0])

    def tripped(self) -> bool:
        return self.get_bool("trip.tripped")

    def trip_time(self) -> float:
        return self.get("trip.time")[0]

    def output_bits(self) -> tuple:
        """Every output as exact bits: Reals as their IEEE-754 64-bit patterns, Integers and Booleans as
        ints, in model-description order."""
        reals, ints, bools = [], [], []
        for name, kind in self.pkg.outputs():
            (reals if kind == "Real" else bools if kind == "Boolean" else ints).append(self.vr[name])
        r = self.f.getReal(reals) if reals else []
        bits = struct.unpack(f"<{len(r)}Q", struct.pack(f"<{len(r)}d", *r))
        return (bits, tuple(self.f.getInteger(ints)) if ints else (),
                tuple(bool(x) for x in self.f.getBoolean(bools)) if bools else ())

    def log_text(self) -> str:
        return "\n".join(m for _, _, m in self.messages)

    def close(self) -> None:
        self.f.terminate()
        self.f.freeInstance()
