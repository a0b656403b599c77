"""Shared fixtures for the fmpy tests of the packaged FMU (built by scripts/build-fmu before pytest)."""
from __future__ import annotations

import os
import pathlib
import sys
from ctypes import byref

import pytest
from fmpy import extract, read_model_description
from fmpy.fmi2 import (
    FMU2Slave,
    fmi2CallbackAllocateMemoryTYPE,
    fmi2CallbackFreeMemoryTYPE,
    fmi2CallbackFunctions,
    fmi2CallbackLoggerTYPE,
)
from fmpy.logging import addLoggerProxy

ROOT = pathlib.Path(__file__).resolve().parents[2]
# FLEXTRIP_FMU runs the tests against another FMU (an older build, for a comparison)
FMU = pathlib.Path(os.environ.get("FLEXTRIP_FMU", ROOT / "fmu" / "FlexTrip.fmu"))


@pytest.fixture(scope="session")
def fmu_path() -> str:
    assert FMU.exists(), f"{FMU} is missing: run scripts/build-fmu first"
    return str(FMU)


@pytest.fixture(scope="session")
def model_description(fmu_path):
    return read_model_description(fmu_path)


@pytest.fixture(scope="session")
def unzipdir(fmu_path, tmp_path_factory):
    return extract(fmu_path, unzipdir=str(tmp_path_factory.mktemp("fmu")))


@pytest.fixture(scope="session")
def vrs(model_description):
    return {v.name: v.valueReference for v in model_description.modelVariables}


class Slave:
    """An FMU2Slave with a logger that records every message (formatted by fmpy's C proxy)."""

    def __init__(self, md, unzipdir, name="flextrip", guid=None):
        self.messages: list[tuple[int, str, str]] = []

        def logger(env, instance, status, category, message):
            self.messages.append((status, category.decode(), message.decode()))

        self._logger = fmi2CallbackLoggerTYPE(logger)  # keep a reference: ctypes does not
        self.callbacks = fmi2CallbackFunctions()
        self.callbacks.logger = self._logger
        from fmpy.fmi2 import calloc, free

        self.callbacks.allocateMemory = fmi2CallbackAllocateMemoryTYPE(calloc)
        self.callbacks.freeMemory = fmi2CallbackFreeMemoryTYPE(free)
        addLoggerProxy(byref(self.callbacks))
        self.fmu = FMU2Slave(
            guid=guid or md.guid,
            unzipDirectory=unzipdir,
            modelIdentifier=md.coSimulation.modelIdentifier,
            instanceName=name,
        )

    def instantiate(self):
        self.fmu.instantiate(callbacks=self.callbacks, loggingOn=True)
        return self

    def text(self) -> str:
        return "\n".join(m for _, _, m in self.messages)


@pytest.fixture
def make_slave(model_description, unzipdir):
    made = []

    def make(name="flextrip", guid=None, instantiate=True):
        s = Slave(model_description, unzipdir, name, guid)
        if instantiate:
            s.instantiate()
        made.append(s)
        return s

    yield make
    for s in made:
        if s.fmu.component is not None:
            try:
                s.fmu.freeInstance()
            except Exception:
                pass


def initialized(slave, vrs, params=None, stop=None, start=0.0):
    """Sets parameters and initializes; returns the FMU2Slave."""
    f = slave.fmu
    f.setupExperiment(startTime=start, stopTime=stop)
    for name, value in (params or {}).items():
        f.setReal([vrs[name]], [value])
    f.enterInitializationMode()
    f.exitInitializationMode()
    return f


def require(vrs, *names):
    """Skips the test when the FMU lacks one of these variables (an FMU from before the mechanism was
    coupled, issue 5), naming the first missing one."""
    missing = [n for n in names if n not in vrs]
    if missing:
        pytest.skip(f"the FMU has no variable '{missing[0]}' (missing: {', '.join(missing)}): "
                    f"the mechanism is not coupled into this FMU yet")


sys.path.insert(0, str(ROOT / "scripts"))
from flextrip_tools.instance import Package  # noqa: E402
from flextrip_tools import scenarios  # noqa: E402


@pytest.fixture(scope="session")
def package(fmu_path, unzipdir):
    """The FMU as a flextrip_tools Package (instances with names, typed parameters, log capture)."""
    return Package(fmu_path, unzipdir)


@pytest.fixture(scope="session")
def openings(package):
    """Scenario (b), 1.2 Ii at 10 us steps, run once per session and per variant: openings("flexible"),
    openings("rigid"), with the log messages recorded."""
    cache = {}

    def get(variant):
        if variant not in cache:
            require(package.vr, *scenarios.NEEDS_OPENING)
            # 19 ms past the release: beyond the 20 ms current zero, so that the open pole re-strikes
            # twice under the imposed sine (the log must name only the first)
            cache[variant] = scenarios.instantaneous_opening(package, flexible=(variant == "flexible"),
                                                             after_release=19e-3, log=True)
        return cache[variant]

    return get
