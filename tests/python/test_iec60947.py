"""IEC 60947-2 checks of the release through fmpy, at the 40 degC calibration temperature (DESIGN 7.3).
Ir and Ii are rms values; the thermal tests use DC of the same value (it heats the same). After every
trip the mechanism must really open the contacts, for the expected cause (issue 5)."""
import math

from conftest import initialized, require

IN = 160.0
IR = IN  # setting.thermal = 1.0
II = 10 * IN


def run_dc(f, vrs, t0, current, duration, h=1.0):
    """Constant current for `duration` s; returns (end time, trip time or None)."""
    t = t0
    while t < t0 + duration - 1e-9:
        f.setReal([vrs["current"]], [current])
        f.doStep(t, h)
        t += h
        if f.getBoolean([vrs["trip.tripped"]])[0]:
            return t, f.getReal([vrs["trip.time"]])[0] - t0
    return t, None


def sine(rms):
    """50 Hz sine of `rms` A from a zero, A as a function of t (s)."""
    w, amp = 2 * math.pi * 50, math.sqrt(2) * rms
    return lambda t: amp * math.sin(w * t)


def run_ac(f, vrs, rms, duration, h=1e-4):
    """50 Hz sine of `rms` A from a current zero, sampled every h, linear inside the step via the input
    derivative; returns (end time, trip time or None)."""
    i = sine(rms)
    t = 0.0
    for k in range(round(duration / h)):
        t = k * h
        i0, i1 = i(t), i(t + h)
        f.setReal([vrs["current"]], [i0])
        f.setRealInputDerivatives([vrs["current"]], [1], [(i1 - i0) / h])
        f.doStep(t, h)
        if f.getBoolean([vrs["trip.tripped"]])[0]:
            return t + h, f.getReal([vrs["trip.time"]])[0]
    return t + h, None


def check_opened(f, vrs, t, current, cause, h=1e-4):
    """After a trip found at the step ending at t: trip.cause is `cause`, and contact.angle > 30 deg and
    contact.gap > 8 mm 20 ms after trip.time. When the trip step ended later than that, the contacts are
    checked at its end (the step does not allow more); otherwise the run goes on at steps h with the
    current `current(t)` (A, linear inside the step) until trip.time + 20 ms. An FMU without the
    mechanism's outputs is only checked for the cause here; the test then ends with `opening_checked`."""
    got = f.getInteger([vrs["trip.cause"]])[0]
    assert got == cause, f"trip.cause {got}, expected {cause}"
    if any(n not in vrs for n in OPENING):
        return t
    t_check = f.getReal([vrs["trip.time"]])[0] + 0.02
    while t < t_check - 1e-12:
        hs = min(h, t_check - t)
        i0, i1 = current(t), current(t + hs)
        f.setReal([vrs["current"]], [i0])
        f.setRealInputDerivatives([vrs["current"]], [1], [(i1 - i0) / hs])
        f.doStep(t, hs)
        t += hs
    angle, gap = f.getReal([vrs["contact.angle"], vrs["contact.gap"]])
    trip = f.getReal([vrs["trip.time"]])[0]
    print(f"  opened {1e3 * (t - trip):.1f} ms after the release (cause {got}): "
          f"{math.degrees(angle):.2f} deg, gap {gap * 1e3:.2f} mm")
    assert math.degrees(angle) > 30.0 and gap > 8e-3
    return t


OPENING = ("contact.angle", "contact.gap")


def opening_checked(vrs):
    """Ends a test whose opening checks could not run: a skip naming the missing output."""
    require(vrs, *OPENING)


def test_conventional_non_tripping_then_tripping_current(make_slave, vrs):
    f = initialized(make_slave(), vrs)
    t, trip = run_dc(f, vrs, 0.0, 1.05 * IR, 7200.0)
    tb = f.getReal([vrs["temperature.bimetal"]])[0]
    print(f"1.05 Ir for 2 h from cold: no trip, bimetal at {tb - 273.15:.1f} degC")
    assert trip is None
    t, trip = run_dc(f, vrs, t, 1.30 * IR, 7200.0)
    print(f"then 1.30 Ir (hot): trip after {trip:.1f} s")
    assert trip is not None and trip < 7200.0
    check_opened(f, vrs, t, lambda _: 1.30 * IR, cause=2)
    opening_checked(vrs)


def test_instantaneous_release_0_8_ii_does_not_trip_1_2_ii_does(make_slave, vrs):
    f = initialized(make_slave("low"), vrs)
    assert run_ac(f, vrs, 0.8 * II, 0.2)[1] is None
    high = make_slave("high")
    g = initialized(high, vrs)
    t, trip = run_ac(g, vrs, 1.2 * II, 0.2)
    assert trip is not None and trip < 0.2
    assert g.getInteger([vrs["trip.cause"]])[0] == 1
    # the armature starts on the first rise of the first half-wave, where |i| = sqrt(2) Ii (logged as
    # "mechanism moving"; an FMU without the mechanism releases the latch right there); the input is the
    # sine's chord over 0.1 ms steps, which puts the crossing within about 1 us of the sine's
    moving = [float(m.split()[2]) for _, c, m in high.messages if c == "logEvents" and "mechanism moving" in m]
    start = moving[0] if moving else trip
    print(f"1.2 Ii: armature moving at {start * 1e3:.3f} ms, latch released at {trip * 1e3:.3f} ms")
    expect = math.asin(1 / 1.2) / (2 * math.pi * 50)
    assert abs(start - expect) < 2e-6
    # then it travels and lifts the latch (measured 10.9 ms on the default mechanism: the pull at 1.2 Ii
    # is only a little above the preload; one period is the bound, see test_mechanism.py)
    assert 0 <= trip - start < 20e-3
    check_opened(g, vrs, t, sine(1.2 * II), cause=1)
    opening_checked(vrs)


def test_trip_times_at_2_3_6_ir_lie_in_manufacturer_like_bands(make_slave, vrs):
    bands = {2: (60, 200), 3: (25, 110), 6: (5, 20)}
    for x, (lo, hi) in bands.items():
        f = initialized(make_slave(f"x{x}"), vrs)
        t, trip = run_dc(f, vrs, 0.0, x * IR, 600.0, h=0.5)
        print(f"{x} Ir from cold: trip after {trip:.2f} s (band {lo}-{hi} s)")
        assert trip is not None and lo < trip < hi
        check_opened(f, vrs, t, lambda _, x=x: x * IR, cause=2)
    opening_checked(vrs)


def test_hotter_ambient_trips_sooner(make_slave, vrs):
    times = {}
    for amb in (313.15, 323.15):
        f = initialized(make_slave(f"amb{amb}"), vrs, {"ambient_temperature": amb})
        t, times[amb] = run_dc(f, vrs, 0.0, 1.30 * IR, 7200.0)
        check_opened(f, vrs, t, lambda _: 1.30 * IR, cause=2)
    print(f"1.30 Ir from cold: {times[313.15]:.1f} s at 40 degC, {times[323.15]:.1f} s at 50 degC")
    assert times[323.15] < times[313.15]
    opening_checked(vrs)
