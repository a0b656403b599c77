"""The circuit master of scripts/flextrip_tools against the analytic prospective short-circuit current,
and the resistance-coupled master with the pole in the loop (the full scenario (c) with the
voltage-coupled master is test_short_circuit.py), and the voltage-coupled master against the closed form
with a constant-voltage arc."""
import math
import pathlib
import sys

import pytest

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "scripts"))
from flextrip_tools.circuit import Source, rl_step, rl_step_held, run, run_voltage_coupled  # noqa: E402
from flextrip_tools.instance import Package  # noqa: E402


def test_exact_rl_step_matches_the_analytic_prospective_current():
    src = Source()
    i, t, h = 0.0, 0.0, 1e-4
    worst = 0.0
    for _ in range(400):
        i = rl_step(src, src.r, i, t, h)
        t += h
        worst = max(worst, abs(i - src.prospective(t)))
    assert worst < 1e-6 * 42e3


def test_20_ka_prospective_peak_is_about_42_ka_and_the_pole_limits_it(fmu_path):
    src = Source()  # 400 V, 20 kA, pf 0.25, closing at voltage zero
    peak = max(abs(src.prospective(k * 1e-6)) for k in range(20000))
    print(f"prospective peak {peak / 1e3:.2f} kA (IEC 60947-2 peak factor 2.1 -> 42 kA)")
    assert 41e3 < peak < 43e3
    b = Package(fmu_path).instance("sc")
    res = run(b, src, 0.02, 1e-5)
    got = max(abs(x) for x in res.current)
    r_pole = b.get("resistance")[0]
    print(f"resistance-coupled: peak {got / 1e3:.2f} kA; latch release at {b.trip_time() * 1e3:.3f} ms; "
          f"final pole resistance {r_pole:.3g} Ohm")
    # the contacts part and the arc limits the current well below the prospective peak
    assert got < 0.85 * peak
    # the armature starts to move where |i| first reaches sqrt(2) Ii; the latch releases after it
    threshold = b.get("calibration.magnetic_threshold")[0]
    k = next(k for k, x in enumerate(res.current) if abs(x) >= threshold)
    assert b.tripped() and b.trip_time() >= res.t[k] - 1e-5
    b.close()


class ConstantArcPole:
    """A pole with a known answer for the voltage-coupled master: closed (resistance r_closed) until
    t_sep, then an arc of constant voltage u_arc against the current, extinguished at the first current
    zero, then open (1e6 Ohm). The current a step ends with is the pole's current (as in the FMU)."""

    def __init__(self, t_sep, u_arc, r_closed=1.5e-3):
        self.t, self.t_sep, self.u_arc, self.r_closed = 0.0, t_sep, u_arc, r_closed
        self.phase, self.i = "closed", 0.0

    def step(self, i0, h, slope):
        i1 = i0 + slope * h
        if self.phase == "arcing" and (i1 == 0.0 or i0 * i1 < 0.0):
            self.phase = "open"
        self.t += h
        if self.phase == "closed" and self.t >= self.t_sep - 1e-15:
            self.phase = "arcing"
        self.i = i1

    def get(self, *names):
        r = {"closed": self.r_closed, "open": 1e6}.get(self.phase)
        u = self.i * r if r is not None else (math.copysign(self.u_arc, self.i) if self.i else 0.0)
        vals = {"voltage": u, "resistance": r if r is not None else abs(u / self.i) if self.i else 0.0}
        return [vals[n] for n in names]

    def get_bool(self, name):
        assert name == "arc.active"
        return self.phase == "arcing"

    def tripped(self):
        return False


def test_voltage_coupled_master_cuts_the_step_at_the_analytic_current_zero():
    src, h, t_sep, u_arc = Source(), 1e-5, 2e-3, 400.0
    pole = ConstantArcPole(t_sep, u_arc)
    res = run_voltage_coupled(pole, src, 0.03, h, after_interruption=2e-3)
    # reference: closed R-L up to t_sep, then the constant counter-voltage, exact closed forms
    i_sep = rl_step(src, src.r + pole.r_closed, 0.0, 0.0, t_sep)
    assert res.current[res.t.index(pytest.approx(t_sep, abs=1e-12))] == pytest.approx(i_sep, rel=1e-9)
    lo, hi = 0.0, 0.03 - t_sep
    for _ in range(200):  # first zero of the arcing current: bisection after a fine bracket
        mid = (lo + hi) / 2
        fine = [rl_step_held(src, u_arc, i_sep, t_sep, k * mid / 64) for k in range(1, 65)]
        lo, hi = (mid, hi) if all(x > 0 for x in fine) else (lo, mid)
    t_zero = t_sep + hi
    # the arc's energy: u_arc times the charge, Simpson on the closed form
    n = 20000
    q = sum((1 if 0 < k < n else 0) * (4 if k % 2 else 2) * rl_step_held(src, u_arc, i_sep, t_sep, k * hi / n)
            for k in range(n + 1)) + i_sep
    energy = u_arc * q * hi / n / 3
    leak = max(abs(x) for x, t in zip(res.current, res.t) if t >= res.interruption)
    print(f"\nconstant 400 V arc from {t_sep * 1e3} ms: zero at {t_zero * 1e3:.6f} ms (master "
          f"{res.interruption * 1e3:.6f} ms), peak {res.peak / 1e3:.3f} kA, energy {energy:.3f} J (master's "
          f"trapezoid {res.energy_master:.3f} J), then |i| <= {leak * 1e3:.3f} mA")
    assert res.interruption == pytest.approx(t_zero, abs=1e-10)
    assert res.arcing_time == pytest.approx(t_zero - t_sep, abs=h)
    assert res.energy_master == pytest.approx(energy, rel=2e-3)
    assert leak < 1e-3 and res.t[-1] == pytest.approx(res.interruption + 2e-3, abs=h)
