"""The circuit master of scripts/flextrip_tools against the analytic prospective short-circuit current,
with the closed pole in the loop (DESIGN 5.6 scenario c, before the arc exists), and the voltage-coupled
master against the closed form with a constant-voltage arc."""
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


def test_20_ka_prospective_peak_is_about_42_ka_and_the_closed_pole_barely_changes_it(fmu_path):
    src = Source()  # 400 V, 20 kA, pf 0.25, closing at voltage zero
    peak = max(abs(src.prospective(k * 1e-6)) for k in range(20000))
    print(f"\nprospective peak {peak / 1e3:.2f} kA (IEC 60947-2 peak factor 2.1 -> 42 kA)")
    assert 41e3 < peak < 43e3
    # the resistance-coupled master while the pole is closed: from the closing to the contact separation
    pkg = Package(fmu_path)
    b = pkg.instance("sc", log=True)
    closed = "contact.gap" not in pkg.vr  # an FMU without the mechanism never opens
    res = run(b, src, 0.02, 1e-5, record=("resistance",),
              until=None if closed else lambda b: b.get("contact.gap")[0] > 0)
    # the resistance each step used is the one at its start: the last step's end (apart) is not one
    r_max = max(res.extra["resistance"][:-1])
    # bracket: between the prospective current (pole a short) and the exact R-L current with the largest
    # pole resistance of the run in series all along
    i_max_r, lo_hi = 0.0, []
    for t in res.t:
        i_max_r = rl_step(src, src.r + r_max, i_max_r, t - 1e-5, 1e-5)
        lo_hi.append(sorted((i_max_r, src.prospective(t))))
    outside = max(max(lo - i, i - hi, 0.0) for i, (lo, hi) in zip(res.current, lo_hi))
    dev = max(abs(i - src.prospective(t)) for t, i in zip(res.t, res.current))
    print(f"closed pole (up to {r_max * 1e3:.3f} mOhm) until {res.t[-1] * 1e3:.3f} ms: current "
          f"{res.current[-1] / 1e3:.3f} kA, prospective {src.prospective(res.t[-1]) / 1e3:.3f} kA, largest "
          f"difference {dev:.1f} A, outside the bracket by {outside:.3f} A; magnetic release at "
          f"{b.trip_time() * 1e3:.3f} ms")
    # the pole's resistance is of the order of the source's 1.25 mOhm: over 2 ms it takes a few % off
    assert outside < 1e-3 * max(abs(x) for x in res.current)
    assert dev < 0.1 * max(abs(x) for x in res.current)
    # the armature starts where |i| first reaches sqrt(2) Ii, inside the step that crosses it
    threshold = b.get("calibration.magnetic_threshold")[0]
    k = next(k for k, x in enumerate(res.current) if abs(x) >= threshold)
    logged = [float(m.split()[2]) for _, c, m in b.messages
              if c == "logEvents" and ("mechanism moving" in m or "latch released" in m)]
    assert b.tripped() and res.t[k] - 1e-5 <= logged[0] <= res.t[k]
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
