"""Bad input and illegal call sequences: an error status (fmpy raises), a log message, and the
process lives on; fmi2Reset recovers."""
import math

import pytest
from fmpy.fmi1 import FMICallException
from fmpy.fmi2 import fmi2OK, fmi2Warning

from conftest import initialized


def expect_error(slave, call, *words):
    n = len(slave.messages)
    with pytest.raises(FMICallException):
        call()
    new = " ".join(m for _, _, m in slave.messages[n:])
    for w in words:
        assert w in new, f"{w!r} not in log {new!r}"
    return new


def enter_initialization(f, vrs, reals=None, booleans=None):
    """setupExperiment at t = 0, the given Real and Boolean parameters, enterInitializationMode."""
    f.setupExperiment(startTime=0.0)
    for name, value in (reals or {}).items():
        f.setReal([vrs[name]], [value])
    for name, value in (booleans or {}).items():
        f.setBoolean([vrs[name]], [value])
    f.enterInitializationMode()


def refused_at_initialization(slave, vrs, reals, *words, booleans=None):
    """These parameters are refused by fmi2ExitInitializationMode with a log line that has all `words`;
    afterwards fmi2Reset recovers (the defaults initialize and step). Returns the logged text."""
    f = slave.fmu
    enter_initialization(f, vrs, reals, booleans)
    text = expect_error(slave, f.exitInitializationMode, *words)
    f.reset()
    initialized(slave, vrs).doStep(0.0, 1.0)
    return text


def test_do_step_before_initialization_is_an_illegal_call(make_slave):
    s = make_slave()
    expect_error(s, lambda: s.fmu.doStep(0.0, 1.0), "fmi2DoStep", "illegal call sequence", "instantiated")


def test_exit_initialization_twice_is_illegal_and_reset_recovers(make_slave, vrs):
    s = make_slave()
    f = initialized(s, vrs)
    expect_error(s, f.exitInitializationMode, "illegal call sequence")
    f.reset()
    f = initialized(s, vrs)
    f.doStep(0.0, 1.0)


def test_unknown_value_reference(make_slave, vrs):
    s = make_slave()
    f = initialized(s, vrs)
    expect_error(s, lambda: f.getReal([424242]), "unknown value reference 424242")
    expect_error(s, lambda: f.getReal([vrs["trip.tripped"]]), "unknown value reference")


def test_nan_current_is_rejected_and_the_value_is_kept(make_slave, vrs):
    s = make_slave()
    f = initialized(s, vrs)
    f.setReal([vrs["current"]], [100.0])
    expect_error(s, lambda: f.setReal([vrs["current"]], [math.nan]), "current", "NaN")
    assert f.getReal([vrs["current"]]) == [100.0]
    f.reset()
    f = initialized(s, vrs)
    f.doStep(0.0, 1.0)


def test_a_bad_input_derivative_sets_none_of_the_call(make_slave, vrs):
    # all or nothing: the good first entry is not applied either (the serialized state, which holds
    # the input derivative, is the same bytes before and after the refused call); reset recovers
    s = make_slave()
    cur = vrs["current"]
    for orders, values, words in (([1, 2], [5e6, 0.0], "order 2"), ([1, 1], [5e6, math.inf], "finite derivative")):
        f = initialized(s, vrs)
        f.setRealInputDerivatives([cur], [1], [1e6])
        before = f.serializeFMUstate(f.getFMUstate())
        expect_error(s, lambda: f.setRealInputDerivatives([cur, cur], orders, values), words)
        assert f.serializeFMUstate(f.getFMUstate()) == before
        f.reset()
    f = initialized(s, vrs)
    f.setReal([cur], [0.0])
    f.setRealInputDerivatives([cur, cur], [1, 1], [5e6, 2e6])  # the last one wins, as set in turn
    f.doStep(0.0, 1e-3)
    assert f.getReal([vrs["i2t"]])[0] == pytest.approx(2e6**2 * 1e-9 / 3, rel=1e-12)


def test_fixed_parameter_after_initialization_and_outputs_are_not_settable(make_slave, vrs):
    s = make_slave()
    f = initialized(s, vrs)
    expect_error(s, lambda: f.setReal([vrs["setting.thermal"]], [0.8]), "setting.thermal", "fixed parameter")
    f.reset()
    f = initialized(s, vrs)
    expect_error(s, lambda: f.setReal([vrs["voltage"]], [1.0]), "voltage", "cannot be set")


def test_out_of_range_parameter(make_slave, vrs):
    s = make_slave()
    expect_error(s, lambda: s.fmu.setReal([vrs["setting.thermal"]], [1.5]), "setting.thermal", "[0.7, 1]")


def test_integer_parameters_declare_the_range_they_enforce(make_slave, model_description):
    ints = [v for v in model_description.modelVariables if v.type == "Integer" and v.causality == "parameter"]
    assert {v.name for v in ints} == {"flex.modes", "arc.plates", "arc.law"}
    s = make_slave()
    for v in ints:
        lo, hi = int(v.min), int(v.max)
        assert lo <= int(v.start) <= hi, v.name
        s.fmu.setInteger([v.valueReference], [hi])
        s.fmu.setInteger([v.valueReference], [lo])
        for bad in (lo - 1, hi + 1):
            expect_error(s, lambda: s.fmu.setInteger([v.valueReference], [bad]), v.name, f"[{lo}, {hi}]")
            s.fmu.reset()  # an error leaves the instance in the error state


def test_extreme_values_are_shown_in_exponent_notation(make_slave, vrs):
    s = make_slave()
    expect_error(s, lambda: s.fmu.setReal([vrs["bimetal.youngs_modulus"]], [-1e300]), "value -1e300 rejected")


def test_a_bimetal_bent_beyond_its_model_is_refused_at_initialization_and_reset_recovers(make_slave, vrs):
    # 1000 x the specific deflection of the default strip: found by a parameter fuzz, where it kept
    # fmi2ExitInitializationMode busy for minutes in the static creep path; refused at the calibration
    refused_at_initialization(make_slave(), vrs, {"bimetal.specific_deflection": 0.02}, "free tip deflection",
                              "2074.7", "small-deflection", "bimetal.specific_deflection")


@pytest.mark.parametrize("flexible, words", [
    # rigid: released, the shaft's equilibrium lies 12.9 um inside the stop, so the active set switched
    # the stop back and forth until it gave up ("do not settle into a consistent set" before)
    (False, ["inside the stop", "no equilibrium off it"]),
    # flexible: released, the static solve finds nothing ("no static equilibrium found" alone before)
    (True, ["no static equilibrium was found off it"]),
])
def test_a_main_spring_too_weak_to_hold_the_toggle_is_refused_with_the_stops_pull(make_slave, vrs, flexible,
                                                                                 words):
    # 5000 N/m instead of 14400 (found by a DOE sweep of spring.main.stiffness): the closed spring pulls
    # 21.4 N instead of 61.5 N, and the default closed stop carries 28.4 N, so a stop force that follows
    # the spring force one to one would turn into a pull of 11.7 N; the FMU reports 13.0 N flexible and
    # 13.3 N rigid. The model file with this spring, run in time from the default closed state
    # (`flextrip simulate`), opens fully by itself: the arm is at 40.0 deg 25 ms later (the default file
    # stays closed)
    text = refused_at_initialization(make_slave(), vrs, {"spring.main.stiffness": 5000.0},
                                     "not in static equilibrium on its stops", "`shaft_closed`",
                                     "would have to pull with", *words, booleans={"flexible": flexible})
    pull = float(text.split("would have to pull with ")[1].split(" N")[0])
    assert 10.0 < pull < 15.0, text


@pytest.mark.parametrize("flexible, stiffness", [(True, 90000.0), (False, 160000.0)])
def test_a_main_spring_whose_latch_the_bimetal_cannot_push_off_is_refused_with_both_pushes(make_slave, vrs,
                                                                                       flexible, stiffness):
    # found by a parameter sweep: the push that releases the latch grows with the main spring (5.4 N at
    # the default; 35.5 N flexible at 90000 N/m, 43.4 N rigid at 160000 N/m), and at its trip temperature
    # the bimetal, touching the trip bar without a gap, reaches about 35 N. The calibration said only
    # that the gap came out negative; now it gives both pushes
    text = refused_at_initialization(make_slave(), vrs, {"spring.main.stiffness": stiffness},
                                     "trip-bar gap comes out as", "latch.release_force", "latch.release_travel",
                                     "calibration.bimetal_trip_temperature", booleans={"flexible": flexible})
    need = float(text.split("needs a push of ")[1].split(" N")[0])
    reach = float(text.split("without a gap, pushes ")[1].split(" N")[0])
    assert 30.0 < reach < need, text


def test_a_main_spring_that_snaps_the_flexible_toggle_through_is_refused_with_the_links_mode(make_slave, vrs):
    # 100000 N/m instead of 14400 (found by a parameter sweep): the closed spring's 427 N compress the
    # flexible links so far that the toggle (a shallow von Mises truss) is past its limit point, about
    # 97600 N/m (97500 settles, 98000 does not: `flextrip settle` of the model file). The static solver
    # stalls where the static stiffness has a negative eigenvalue in the knee mode, shared by both links,
    # and says so ("no static equilibrium found" and the residuals alone before). The rigid links cannot
    # shorten: the rigid mechanism settles with the same spring (and trips at 1.2 Ii 4.067 ms into scenario
    # (b): `scripts/doe_sweep.py --param spring.main.stiffness=100000 --variant rigid`, session 27)
    s = make_slave()
    text = refused_at_initialization(s, vrs, {"spring.main.stiffness": 100000.0}, "no static equilibrium found",
                                     "negative eigenvalue", "`upper_link`", "`lower_link`", "snaps through")
    omega2 = float(text.split("omega^2 = ")[1].split(" 1/s^2")[0])
    assert omega2 < 0.0, text
    f = s.fmu
    f.reset()
    enter_initialization(f, vrs, {"spring.main.stiffness": 100000.0}, {"flexible": False})
    f.exitInitializationMode()
    f.doStep(0.0, 1e-3)


@pytest.mark.parametrize("flexible", [True, False])
def test_a_magnet_without_iron_initializes_with_a_warning_that_the_instantaneous_release_does_not_operate(
        make_slave, vrs, flexible):
    # magnet.mu_r = 1 (found by a parameter sweep): the calibrated armature preload is 0.18 N instead of
    # 30.1 N, and the breaker does not trip at 1.2 Ii (nor at 2 Ii). fmi2ExitInitializationMode runs the
    # 1.2 Ii release on a copy of the breaker for IEC 60947-2's 0.2 s and says so, with fmi2Warning; the
    # instance itself is initialized and steps. With the default magnet it logs the release time instead,
    # and with a magnet that saturates at 0.3 T (found by the sweep) the release 67 ms after the current
    # zero, inside the 0.2 s but after the first cycle, logged as late with fmi2OK
    s = make_slave()
    f = s.fmu
    enter_initialization(f, vrs, {"magnet.mu_r": 1.0}, {"flexible": flexible})
    n = len(s.messages)
    assert f.exitInitializationMode() == fmi2Warning
    warnings = [m for status, _, m in s.messages[n:] if status == fmi2Warning]
    assert len(warnings) == 1, s.messages[n:]
    for w in ["the instantaneous release does not operate", "1.2 Ii = 1920 A rms", "for 200 ms",
              "calibration.armature_preload", "magnet.mu_r = 1"]:
        assert w in warnings[0], warnings[0]
    f.doStep(0.0, 1e-3)
    f.reset()
    enter_initialization(f, vrs, booleans={"flexible": flexible})
    n = len(s.messages)
    assert f.exitInitializationMode() == fmi2OK
    text = " ".join(m for _, _, m in s.messages[n:])
    released = float(text.split("the latch releases ")[1].split(" ms after the current zero")[0])
    assert 3.5 < released < 4.5, text  # 4.069 ms, scenario (b)
    assert not [m for status, _, m in s.messages[n:] if status != fmi2OK]
    assert "first 20 ms cycle" not in text, text
    f.reset()
    enter_initialization(f, vrs, {"magnet.saturation": 0.3}, {"flexible": flexible})
    n = len(s.messages)
    assert f.exitInitializationMode() == fmi2OK
    assert not [m for status, _, m in s.messages[n:] if status != fmi2OK]
    text = " ".join(m for _, _, m in s.messages[n:])
    released = float(text.split("the latch releases ")[1].split(" ms after the current zero")[0])
    assert 60.0 < released < 75.0, text  # 67.26 ms flexible, 67.24 ms rigid
    assert "not within the first 20 ms cycle" in text, text


def test_step_past_stop_time_and_wrong_communication_point(make_slave, vrs):
    s = make_slave()
    f = initialized(s, vrs, stop=1.0)
    expect_error(s, lambda: f.doStep(0.0, 2.0), "past the stop time")
    f.reset()
    f = initialized(s, vrs, stop=1.0)
    expect_error(s, lambda: f.doStep(0.5, 0.1), "does not match")
    f.reset()
    f = initialized(s, vrs, stop=1.0)
    expect_error(s, lambda: f.doStep(0.0, -0.1), "must be finite and > 0")


def test_wrong_guid_is_refused_with_a_log_line(make_slave):
    s = make_slave(guid="{00000000-0000-0000-0000-000000000000}", instantiate=False)
    with pytest.raises(Exception):
        s.instantiate()
    assert "does not match" in s.text()


def test_truncated_and_corrupted_state_bytes_are_rejected(make_slave, vrs):
    s = make_slave()
    f = initialized(s, vrs)
    f.doStep(0.0, 1.0)
    raw = f.serializeFMUstate(f.getFMUstate())
    expect_error(s, lambda: f.deSerializeFMUstate(raw[:-9]), "serialized state")
    f.reset()
    f = initialized(s, vrs)
    bad = bytearray(raw)
    bad[60] ^= 0xFF
    expect_error(s, lambda: f.deSerializeFMUstate(bytes(bad)), "checksum")
    f.reset()
    f = initialized(s, vrs)
    expect_error(s, lambda: f.deSerializeFMUstate(b"garbage"), "serialized state")


def test_unknown_log_category_and_percent_arrive_intact(make_slave):
    s = make_slave()
    msg = expect_error(s, lambda: s.fmu.setDebugLogging(True, ["100%sure %s %d"]), "unknown log category")
    assert "100%sure %s %d" in msg
    s.fmu.reset()
    s.fmu.setDebugLogging(True, ["logEvents"])


def test_model_exchange_functions_report_an_error(make_slave):
    s = make_slave()
    expect_error(s, lambda: _call_enter_event_mode(s), "Co-Simulation only")


def _call_enter_event_mode(s):
    """FMU2Slave has no wrapper for this Model Exchange function: call the export directly."""
    import ctypes

    fn = getattr(s.fmu.dll, "fmi2EnterEventMode")
    fn.argtypes = [ctypes.c_void_p]
    fn.restype = ctypes.c_int
    status = fn(s.fmu.component)
    if status > 1:
        raise FMICallException("fmi2EnterEventMode", status)


def test_melting_conductor_is_a_discard_with_terminated_status(make_slave, vrs):
    s = make_slave()
    f = initialized(s, vrs)
    f.setReal([vrs["current"]], [30e3])
    t = 0.0
    with pytest.raises(FMICallException) as e:
        for _ in range(100):
            f.doStep(t, 0.5)
            t += 0.5
    assert "discard" in str(e.value)
    assert f.getBooleanStatus(3)  # fmi2Terminated
    last = f.getRealStatus(2)  # fmi2LastSuccessfulTime
    # the state is that of the start of the failed step, consistent in every part: the Joule
    # integral of the constant 30 kA up to that time, the conductor below its melting point
    assert last == t
    assert "melting point" in s.text() and f"kept at t = {t:g} s" in s.text()
    assert f.getReal([vrs["i2t"]])[0] == pytest.approx(30e3**2 * last, rel=1e-12)
    assert f.getReal([vrs["temperature.conductor"]])[0] < 1357.77
    f.reset()
    f = initialized(s, vrs)
    f.doStep(0.0, 1.0)
