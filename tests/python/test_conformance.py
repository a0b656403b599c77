"""The packaged FMU passes the standard's validators and exports all 44 FMI 2.0 functions."""
import subprocess
import sys
import pathlib

from fmpy.validation import validate_fmu

FUNCTIONS = """GetTypesPlatform GetVersion SetDebugLogging Instantiate FreeInstance SetupExperiment
EnterInitializationMode ExitInitializationMode Terminate Reset GetReal GetInteger GetBoolean GetString
SetReal SetInteger SetBoolean SetString GetFMUstate SetFMUstate FreeFMUstate SerializedFMUstateSize
SerializeFMUstate DeSerializeFMUstate GetDirectionalDerivative EnterEventMode NewDiscreteStates
EnterContinuousTimeMode CompletedIntegratorStep SetTime SetContinuousStates GetDerivatives
GetEventIndicators GetContinuousStates GetNominalsOfContinuousStates SetRealInputDerivatives
GetRealOutputDerivatives DoStep CancelStep GetStatus GetRealStatus GetIntegerStatus GetBooleanStatus
GetStringStatus""".split()


def test_fmpy_validate_reports_no_problems(fmu_path):
    assert validate_fmu(fmu_path) == []


def test_fmutool_check_passes(fmu_path):
    fmutool = pathlib.Path(sys.executable).with_name("fmutool")
    r = subprocess.run([str(fmutool), "-input", fmu_path, "-check"], capture_output=True, text=True)
    print(r.stdout, r.stderr)
    assert r.returncode == 0
    assert "compliant with FMI-2.0" in r.stdout + r.stderr


def test_all_44_functions_are_exported(unzipdir):
    so = pathlib.Path(unzipdir) / "binaries" / "linux64" / "FlexTrip.so"
    out = subprocess.run(["nm", "-D", "--defined-only", str(so)], capture_output=True, text=True, check=True).stdout
    exported = {line.split()[-1] for line in out.splitlines() if " T " in line}
    assert len(FUNCTIONS) == 44
    missing = [f"fmi2{f}" for f in FUNCTIONS if f"fmi2{f}" not in exported]
    assert missing == []


def test_model_description_declares_units_and_capabilities(model_description):
    md = model_description
    cs = md.coSimulation
    assert cs.canHandleVariableCommunicationStepSize and cs.canGetAndSetFMUstate and cs.canSerializeFMUstate
    assert cs.providesDirectionalDerivative and cs.canInterpolateInputs
    units = {u.name: u for u in md.unitDefinitions}
    assert {d.name for d in units["K"].displayUnits} == {"degC"}
    assert {d.name for d in units["m"].displayUnits} == {"mm"}
    assert {d.name for d in units["A"].displayUnits} == {"kA"}
    assert {d.name for d in units["s"].displayUnits} == {"ms"}
    for v in md.modelVariables:
        if v.type == "Real" and v.causality in ("output", "input"):
            assert v.description, v.name
    names = {v.name for v in md.modelVariables}
    for required in ["current", "voltage", "resistance", "force.holm", "force.electromagnet", "force.bimetal",
                     "temperature.bimetal", "temperature.conductor", "temperature.case", "temperature.handle",
                     "trip.latched", "trip.tripped", "trip.time", "trip.cause", "i2t",
                     "setting.thermal", "setting.instantaneous", "rated_current", "ambient_temperature"]:
        assert required in names, required
