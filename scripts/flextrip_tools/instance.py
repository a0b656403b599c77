"""A FlexTrip instance through fmpy's FMU2Slave, addressed by variable names."""
from __future__ import annotations

import pathlib

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = pathlib.Path(__file__).resolve().parents[2]
DEFAULT_FMU = ROOT / "fmu" / "FlexTrip.fmu"


class Package:
    """The FMU read and unpacked once; instances are made from it."""

    def __init__(self, fmu: str | pathlib.Path = DEFAULT_FMU):
        self.path = str(fmu)
        self.md = read_model_description(self.path)
        self.unzipdir = extract(self.path)
        self.vr = {v.name: v.valueReference for v in self.md.modelVariables}

    def instance(self, name="flextrip", params: dict | None = None, start=0.0, stop=None) -> "Breaker":
        return Breaker(self, name, params or {}, start, stop)


class Breaker:
    """One initialized instance: `step` sets the current (and optionally its slope) and advances."""

    def __init__(self, pkg: Package, name: str, params: dict, start: float, stop: float | None):
        self.vr = pkg.vr
        self.f = FMU2Slave(guid=pkg.md.guid, unzipDirectory=pkg.unzipdir,
                           modelIdentifier=pkg.md.coSimulation.modelIdentifier, instanceName=name)
        self.f.instantiate()
        self.f.setupExperiment(startTime=start, stopTime=stop)
        for k, v in params.items():
            self.f.setReal([self.vr[k]], [v])
        self.f.enterInitializationMode()
        self.f.exitInitializationMode()
        self.t = start

    def step(self, current: float, h: float, slope: float = 0.0) -> None:
        self.f.setReal([self.vr["current"]], [current])
        if slope:
            self.f.setRealInputDerivatives([self.vr["current"]], [1], [slope])
        self.f.doStep(self.t, h)
        self.t += h

    def get(self, *names: str) -> list[float]:
        return self.f.getReal([self.vr[n] for n in names])

    def tripped(self) -> bool:
        return bool(self.f.getBoolean([self.vr["trip.tripped"]])[0])

    def trip_time(self) -> float:
        return self.get("trip.time")[0]

    def close(self) -> None:
        self.f.terminate()
        self.f.freeInstance()
