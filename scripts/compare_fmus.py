"""Runs the same trips on two FMUs and says whether their outputs agree bit for bit: the check for an
engine change that should not change the results (a faster sum in the same order, buffers zeroed only
where they are written). Where they differ, it prints per output the largest difference and the first
communication point at which it appears.

Runs, at 10 us communication steps: the open-loop 1.2, 2 and 5 Ii trips (flexible and rigid), the
thermal 3 Ir trip (flexible), and the 20 kA short circuit of scenario (c).

    .venv/bin/python scripts/compare_fmus.py OLD.fmu NEW.fmu

Exits with 1 when any run differs (or fails in one FMU only).
"""
import argparse
import pathlib
import sys

import numpy as np

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from flextrip_tools import scenarios  # noqa: E402
from flextrip_tools.instance import Package  # noqa: E402

def progress(msg):
    print(f"[compare-fmus] {msg}", file=sys.stderr, flush=True)


def opening(multiple, flexible):
    def run(pkg):
        op = scenarios.instantaneous_opening(pkg, flexible, multiple=multiple, after_release=10e-3)
        return op.t, op.y

    return f"{multiple} Ii {'flexible' if flexible else 'rigid'}", run


def thermal(pkg):
    op = scenarios.thermal_opening(pkg, True)
    return op.t, op.y


def short_circuit(pkg):
    res, fin, _ = scenarios.short_circuit(pkg)
    y = {"current": np.array(res.current), "voltage": np.array(res.voltage)}
    y.update({k: np.array([v]) for k, v in fin.items() if isinstance(v, (int, float))})
    return np.array(res.t), y


RUNS = [opening(m, f) for f in (True, False) for m in (1.2, 2.0, 5.0)] + [
    ("3 Ir thermal flexible", thermal),
    ("20 kA short circuit flexible", short_circuit),
]


def compare(name, a, b):
    """Prints the comparison of one run; returns True when identical."""
    (ta, ya), (tb, yb) = a, b
    if len(ta) != len(tb):
        print(f"{name}: different communication points ({len(ta)} against {len(tb)})")
        return False
    same = True
    if not np.array_equal(ta, tb):
        # as many points, placed differently (a master that ends its steps at the current's zeros):
        # the values are still compared point by point
        same = False
        d = np.abs(ta - tb)
        first = int(np.argmax(d > 0))
        print(f"{name}: the communication points differ from t = {ta[first] * 1e3:.3f} ms on, "
              f"by at most {np.max(d) * 1e9:.1f} ns ({len(ta)} points)")
    for k in ya:
        x, y = np.asarray(ya[k], float), np.asarray(yb[k], float)
        if np.array_equal(x, y, equal_nan=True):
            continue
        same = False
        d = np.abs(x - y)
        first = int(np.argmax(d > 0))
        print(f"{name}: {k} differs from t = {ta[min(first, len(ta) - 1)] * 1e3:.3f} ms on, "
              f"largest difference {np.nanmax(d):.3e} (scale {np.nanmax(np.abs(x)):.3e})")
    if same:
        print(f"{name}: identical ({len(ta)} points, {len(ya)} outputs)")
    return same


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("old")
    ap.add_argument("new")
    args = ap.parse_args()
    pkgs = [Package(args.old), Package(args.new)]
    ok = True
    for name, run in RUNS:
        progress(name)
        out = []
        for pkg in pkgs:
            try:
                out.append(run(pkg))
            except Exception as e:  # a run that fails in one FMU is a difference, reported
                out.append(e)
        if any(isinstance(o, Exception) for o in out):
            print(f"{name}: old {'failed: ' + str(out[0]) if isinstance(out[0], Exception) else 'ran'}, "
                  f"new {'failed: ' + str(out[1]) if isinstance(out[1], Exception) else 'ran'}")
            ok = False
            continue
        ok &= compare(name, *out)
    print("all runs identical" if ok else "runs differ")
    sys.exit(0 if ok else 1)


if __name__ == "__main__":
    main()
