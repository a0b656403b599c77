"""fmpy-level benchmark of the FMU state functions, as a master with rollback uses them (an iterative
coupling that may retake a step): per 10 us communication step of a 20 kA (peak) 50 Hz sine from a
current zero, through the magnetic trip and the opening,

    getFMUstate, doStep, setFMUstate (back to the step's start), doStep again, freeFMUstate,

and, every 20th step, serializeFMUstate and deSerializeFMUstate of the saved state. Reports the
median and the worst time of each call (measured around fmpy's call, so fmpy's own Python wrapper is
included), and checks on the way that the retaken step ends with the same outputs, bit for bit, as the
first one (it exits with 1 when not). Progress goes to stderr, the results to stdout.

    .venv/bin/python scripts/bench_fmu_state.py [--steps 800] [--fmu F]
"""
import argparse
import math
import pathlib
import statistics
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from flextrip_tools.instance import DEFAULT_FMU, Package  # noqa: E402


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--steps", type=int, default=800, help="communication steps of 10 us (default 800)")
    ap.add_argument("--fmu", default=str(DEFAULT_FMU))
    args = ap.parse_args()
    if args.steps < 1:
        ap.error(f"--steps {args.steps}: at least one step")
    pkg = Package(args.fmu)
    b = pkg.instance("state-bench")
    f = b.f
    h, amp, w = 1e-5, 20e3, 2 * math.pi * 50
    times = {k: [] for k in ("getFMUstate", "setFMUstate", "freeFMUstate", "doStep (first)",
                             "doStep (retaken)", "serializeFMUstate", "deSerializeFMUstate")}
    size = 0
    t = 0.0
    mismatches = 0

    def timed(name, call):
        a = time.perf_counter()
        r = call()
        times[name].append(time.perf_counter() - a)
        return r

    for k in range(args.steps):
        i0, i1 = amp * math.sin(w * t), amp * math.sin(w * (t + h))
        s = timed("getFMUstate", f.getFMUstate)
        timed("doStep (first)", lambda: b.step(i0, h, (i1 - i0) / h))
        first = b.output_bits()
        timed("setFMUstate", lambda: f.setFMUstate(s))
        b.t = t
        timed("doStep (retaken)", lambda: b.step(i0, h, (i1 - i0) / h))
        if b.output_bits() != first:
            mismatches += 1
        if k % 20 == 0:
            raw = timed("serializeFMUstate", lambda: f.serializeFMUstate(s))
            size = len(raw)
            s2 = timed("deSerializeFMUstate", lambda: f.deSerializeFMUstate(raw))
            f.freeFMUstate(s2)
        timed("freeFMUstate", lambda: f.freeFMUstate(s))
        t += h
        if (k + 1) % max(1, args.steps // 4) == 0:
            print(f"[bench-state] {k + 1}/{args.steps} steps, t = {t * 1e3:.2f} ms", file=sys.stderr, flush=True)
    tripped = b.tripped()
    b.close()
    print(f"FMU state functions, {args.steps} steps of 10 us of a 20 kA sine "
          f"({'tripped' if tripped else 'not tripped'}; serialized state {size} bytes)")
    print(f"  {'call':<22} {'median':>10} {'worst':>10} {'calls':>6}")
    for name, d in times.items():
        if d:
            print(f"  {name:<22} {statistics.median(d) * 1e6:7.1f} us {max(d) * 1e6:7.1f} us {len(d):6d}")
    if mismatches:
        print(f"  the retaken step differed from the first in {mismatches} of {args.steps} steps")
        sys.exit(1)
    print(f"  the retaken step ended with the first one's outputs, bit for bit, in all {args.steps} steps")


if __name__ == "__main__":
    main()
