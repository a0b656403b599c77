"""The circuit master of scripts/flextrip_tools against the analytic prospective short-circuit current,
and the resistance-coupled master with the pole in the loop (the full scenario (c) with the
voltage-coupled master is test_short_circuit.py)."""
import math
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parents[2] / "scripts"))
from flextrip_tools.circuit import Source, rl_step, run  # noqa: E402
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
