"""Scenario (c) of issue 5 through fmpy: a 20 kA prospective short circuit at 400 V, 50 Hz, power factor
0.25, closing at a voltage zero (IEC 60947-2 test circuit), the R-L source integrated by the
voltage-coupled master of scripts/flextrip_tools/circuit.py with the FMU's pole voltage fed back each
10 us step. The arc limits the current and interrupts it at a current zero (DESIGN 5.6)."""
import math

import pytest

from conftest import require
from flextrip_tools import scenarios
from flextrip_tools.circuit import Source, rl_step, rl_step_held


@pytest.fixture(scope="module")
def sc(package):
    require(package.vr, *scenarios.NEEDS_SHORT_CIRCUIT)
    return scenarios.short_circuit(package, h=1e-5, log=True)


def test_held_voltage_rl_step_matches_a_fine_runge_kutta_integration():
    # L di/dt = u_s(t) - R i - U over one 10 us step with the pole voltage U held: the closed form
    # against classical RK4 with 1000 sub-steps (error ~ (h/1000)^4, far below the tolerance)
    src = Source()
    w = 2 * math.pi * src.f

    def f(t, i, u):
        return (math.sqrt(2) * src.u_rms * math.sin(w * t + src.alpha) - src.r * i - u) / src.l

    for i0, t0, u in [(0.0, 0.0, 0.0), (12e3, 3e-3, 350.0), (-30e3, 7.5e-3, -420.0), (5.0, 9e-3, 400.0)]:
        h, n = 1e-5, 1000
        i, t, d = i0, t0, h / n
        for _ in range(n):
            k1 = f(t, i, u)
            k2 = f(t + d / 2, i + d / 2 * k1, u)
            k3 = f(t + d / 2, i + d / 2 * k2, u)
            k4 = f(t + d, i + d * k3, u)
            i += d / 6 * (k1 + 2 * k2 + 2 * k3 + k4)
            t += d
        assert rl_step_held(src, u, i0, t0, h) == pytest.approx(i, rel=1e-10, abs=1e-7)
    # and without pole voltage it is the resistive closed form with the source R alone
    assert rl_step_held(src, 0.0, 1e3, 1e-3, 1e-5) == pytest.approx(rl_step(src, src.r, 1e3, 1e-3, 1e-5),
                                                                   rel=1e-12)


def test_short_circuit_is_limited_and_interrupted_at_a_current_zero(sc):
    res, fin, _ = sc
    src = Source()
    prospective_peak = max(abs(src.prospective(k * 1e-6)) for k in range(20000))
    print(f"\n20 kA prospective (peak {prospective_peak / 1e3:.2f} kA), 400 V, pf 0.25, 10 us steps: "
          f"latch release {res.trip_time * 1e3:.3f} ms (cause {fin['trip.cause']}), "
          f"arc ignition {res.ignition * 1e3:.3f} ms, peak current {res.peak / 1e3:.2f} kA "
          f"({res.peak / prospective_peak:.3f} x prospective), I2t {fin['i2t'] / 1e3:.1f} kA2s "
          f"(master {res.i2t_master / 1e3:.1f} kA2s), arcing time {res.arcing_time * 1e3:.3f} ms "
          f"(ignition to extinction, {res.reclosures} reclosures of bouncing contacts in it), "
          f"break time {res.break_time * 1e3:.3f} ms, peak arc voltage {res.u_arc_peak:.1f} V, "
          f"arc energy {fin['arc.energy'] / 1e3:.3f} kJ")
    assert fin["trip.cause"] == 1
    assert res.peak < 0.85 * prospective_peak
    assert not math.isnan(res.interruption), "the arc was never extinguished"
    # interrupted at a current zero: the step before the extinction ended on the zero
    k = res.t.index(res.interruption)
    assert res.current[k] == 0.0 and res.arc[k - 1] and not res.arc[k]
    # and it stays interrupted: no arc, no current beyond the open pole's leakage
    after = range(k, len(res.t))
    assert len(after) > 100
    leak = max(abs(res.current[j]) for j in after)
    print(f"after the interruption ({(res.t[-1] - res.interruption) * 1e3:.1f} ms): |i| <= {leak * 1e3:.3f} mA, "
          f"arc.active {any(res.arc[j] for j in after)}")
    assert not any(res.arc[j] for j in after) and not fin["arc.active"]
    assert leak < 0.1
    # DESIGN 5.6: ~300-450 V (paper: 447.7 V measured)
    assert 150.0 <= res.u_arc_peak <= 700.0


def test_arc_energy_and_duration_agree_with_the_masters_integrals(sc):
    res, fin, _ = sc
    e, d = fin["arc.energy"], fin["arc.duration"]
    assert res.arc_time_master > 0
    # the arcing pole's voltage is the arc's plus the ohmic drop of the path (src/breaker/model.rs); the
    # master leaves out that i^2 R (scenarios.path_resistance) to compare with the arc's own energy
    print(f"\narc energy: FMU {e:.2f} J, master's integral of u i {res.energy_master:.2f} J (whole pole "
          f"{res.energy_pole:.2f} J) "
          f"({(e / res.energy_master - 1) * 100:+.3f} %); time with an arc: FMU {d * 1e3:.4f} ms, master "
          f"{res.arc_time_master * 1e3:.4f} ms ({(d / res.arc_time_master - 1) * 100:+.3f} %); i2t: FMU "
          f"{fin['i2t']:.1f} A2s, master {res.i2t_master:.1f} A2s")
    assert e == pytest.approx(res.energy_master, rel=0.02)
    assert d == pytest.approx(res.arc_time_master, rel=0.02)
    assert fin["i2t"] == pytest.approx(res.i2t_master, rel=0.02)


def test_the_interruption_is_logged(sc):
    _, fin, _ = sc
    ev = [m for _, c, m in fin["messages"] if c == "logEvents"]
    print("\nlogEvents:\n  " + "\n  ".join(ev))
    assert any("ignit" in m.lower() for m in ev)
    assert any("extinct" in m.lower() or "extinguish" in m.lower() for m in ev)
    assert not any("strike" in m.lower() for m in ev), "the interrupted pole re-struck"


def test_the_modelica_opener_with_arc_law_can_replace_the_lagged_arc(package):
    """DESIGN 5.6: a mode with the Modelica OpenerWithArc law (V0, dVdt, Vmax) for comparison with
    that model: u = min(Vmax, V0 + dVdt (t - t_separation)) sign(i) until the current zero. The 1.2 Ii
    trip, open loop (a current source): the pole voltage follows that law up to the resistive drop of the
    current path, against the 300 V and more of the default law's splitter plates."""
    require(package.vr, "arc.law", "arc.opener.v0", "voltage", *scenarios.NEEDS_OPENING)
    default = scenarios.instantaneous_opening(package, True, after_release=6e-3)
    opener = scenarios.instantaneous_opening(package, True, after_release=6e-3, params={"arc.law": 1})
    v, t = opener.y["voltage"], opener.t
    i = opener.y["current"]
    ts = opener.separation
    law = [min(60.0, 30.0 + 10e3 * (tk - ts)) for tk in t]
    arcing = [(k, abs(v[k])) for k in range(len(t)) if t[k] > ts + 20e-6 and abs(i[k]) > 100.0]
    assert arcing, "no arcing points"
    worst = max(abs(u - law[k]) for k, u in arcing)
    td, vd, idf = default.t, default.y["voltage"], default.y["current"]
    lagged = max(abs(vd[k]) for k in range(len(td))
                 if default.separation < td[k] < default.separation + 3e-3 and abs(idf[k]) > 100.0)
    print(f"\nOpenerWithArc: max |u| {max(u for _, u in arcing):.2f} V (Vmax 60 V), largest departure from "
          f"min(Vmax, V0 + dVdt t) {worst:.3f} V; default law: max |u| {lagged:.1f} V in the 3 ms after "
          f"the separation")
    # the pole voltage adds the path's resistive drop (about 0.2 mOhm x 3 kA) to the arc's
    assert worst < 1.5
    assert lagged > 300.0


def test_an_opener_vmax_below_v0_is_refused(make_slave, vrs):
    s = make_slave()
    f = s.fmu
    f.setupExperiment(startTime=0.0)
    f.setInteger([vrs["arc.law"]], [1])
    f.setReal([vrs["arc.opener.vmax"]], [20.0])
    f.enterInitializationMode()
    with pytest.raises(Exception):
        f.exitInitializationMode()
    assert "arc.opener.vmax = 20 V is below arc.opener.v0 = 30 V" in s.text()
