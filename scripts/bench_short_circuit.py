"""fmpy-level benchmark of scenario (c): the 20 kA prospective short circuit at 400 V, 50 Hz, pf 0.25,
closing at a voltage zero, through the voltage-coupled master of flextrip_tools.circuit, at 1 us and
10 us communication steps. Each run goes from the fault inception to 1 ms after the final interruption
(or t_end). Reported as medians over --repeats runs:

- doSteps per second and the wall time of the master loop (Python master + fmpy + FMU),
- the FMU's share of that loop: the time inside fmi2DoStep, measured around the ctypes call itself
  (flextrip_tools.instance.Breaker.step), over the loop's wall time,
- the mean, the median and the worst single fmi2DoStep, and the share of the time inside fmi2DoStep
  that the slowest 1 % of the doSteps take (a few slow doSteps, at impacts, weigh heavily in the mean),
- "x real time": the time inside fmi2DoStep over the simulated time (1 would be real time for the FMU
  alone; the Python master's own time comes on top). Compare it across --steps: once the integrator's
  own steps are shorter than the communication step, a longer communication step does not help.

An FMU without the arc (before issue 5's coupling) is run with the resistance-coupled master instead, and
the report says so. Progress goes to stderr, the results to stdout."""
import argparse
import math
import pathlib
import statistics
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from flextrip_tools.circuit import Source, run, run_voltage_coupled  # noqa: E402
from flextrip_tools.instance import DEFAULT_FMU, Package  # noqa: E402
from fmpy.fmi1 import FMICallException  # noqa: E402


def progress(msg):
    print(f"[bench] {msg}", file=sys.stderr, flush=True)


def once(pkg, h, t_end, after, params=None):
    """One run; a doStep that fails ends it and is reported (time and the FMU's last log message)."""
    coupled = pkg.has("arc.active")
    b = pkg.instance("bench", params, timing=True, log=True)
    start = time.perf_counter()
    failed = None
    try:
        if coupled:
            res = run_voltage_coupled(b, Source(), t_end, h, after_interruption=after)
        else:
            res = run(b, Source(), t_end, h, record=())
    except FMICallException as e:
        failed = f"{e} at t = {b.t:.9f} s: {b.messages[-1][2] if b.messages else 'no message'}"
        res = None
    wall = time.perf_counter() - start
    steps = b.get_int("solver.steps") if pkg.has("solver.steps") and failed is None else -1
    if failed is None:
        b.close()
    else:
        b.f.freeInstance()
    d = b.dostep_times
    slowest = sorted(d, reverse=True)[:max(1, math.ceil(0.01 * len(d)))]
    if failed:
        return {"failed": failed, "n": len(d), "wall": wall, "coupled": coupled}
    return {
        "n": len(d),
        "wall": wall,
        "rate": len(d) / wall,
        "share": sum(d) / wall,
        "mean": sum(d) / len(d),
        "median": statistics.median(d),
        "worst": max(d),
        "tail": sum(slowest) / sum(d),
        "rt": sum(d) / res.t[-1],  # the runs start at t = 0
        "end": res.t[-1],
        "interruption": getattr(res, "interruption", math.nan),
        "internal": steps,
        "coupled": coupled,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--repeats", type=int, default=3)
    ap.add_argument("--steps", default="1e-6,1e-5", help="communication steps, s, comma-separated")
    ap.add_argument("--t-end", type=float, default=0.03, help="longest run, s (default 0.03)")
    ap.add_argument("--after", type=float, default=1e-3, help="run on after the interruption, s")
    ap.add_argument("--fmu", default=str(DEFAULT_FMU))
    ap.add_argument("--param", action="append", default=[], metavar="NAME=VALUE",
                    help="set a parameter of the FMU, e.g. --param flex.modes=2 (repeatable)")
    args = ap.parse_args()
    pkg = Package(args.fmu)
    params = {}
    for item in args.param:
        name, sep, value = item.partition("=")
        if not sep or not pkg.has(name):
            ap.error(f"--param {item!r}: expected NAME=VALUE with a variable of the FMU")
        try:
            params[name] = float(value)
        except ValueError:
            ap.error(f"--param {item!r}: {value!r} is not a number")
    rows = []
    for h in (float(x) for x in args.steps.split(",")):
        runs = []
        for k in range(args.repeats):
            r = once(pkg, h, args.t_end, args.after, params)
            if "failed" in r:
                progress(f"h = {h * 1e6:g} us, run {k + 1}/{args.repeats}: {r['failed']}")
                runs = [r]
                break
            runs.append(r)
            progress(f"h = {h * 1e6:g} us, run {k + 1}/{args.repeats}: {r['n']} doSteps in {r['wall']:.3f} s, "
                     f"{100 * r['share']:.1f} % inside fmi2DoStep")
        if "failed" in runs[0]:
            rows.append((h, None, runs[0]))
            continue
        med = {key: statistics.median(r[key] for r in runs)
               for key in ("n", "wall", "rate", "share", "mean", "median", "worst", "tail", "rt")}
        rows.append((h, med, runs[0]))
    print(f"scenario (c), 20 kA prospective at 400 V, pf 0.25, medians of {args.repeats} run(s)"
          + "".join(f", {k} = {v:g}" for k, v in params.items())
          + ("" if rows[0][2]["coupled"] else " -- this FMU has no arc: resistance-coupled master, no interruption"))
    print(f"  {'step':>6} {'doSteps':>8} {'doSteps/s':>10} {'wall (s)':>9} {'FMU share':>10} "
          f"{'mean doStep':>12} {'median':>10} {'worst doStep':>13} {'slowest 1 %':>12} {'x real time':>12} "
          f"{'interrupted':>12} {'internal steps':>15}")
    for h, m, first in rows:
        if m is None:
            print(f"  {h * 1e6:4g} us  FAILED after {first['n']} doSteps: {first['failed']}")
            continue
        intr = first["interruption"]
        print(f"  {h * 1e6:4g} us {m['n']:8.0f} {m['rate']:10.0f} {m['wall']:9.3f} {100 * m['share']:9.1f} % "
              f"{m['mean'] * 1e6:9.2f} us {m['median'] * 1e6:7.2f} us {m['worst'] * 1e6:10.1f} us "
              f"{100 * m['tail']:10.1f} % {m['rt']:12.2f} "
              f"{(f'{intr * 1e3:.3f} ms' if not math.isnan(intr) else '-'):>12} {first['internal']:15d}")


if __name__ == "__main__":
    main()
