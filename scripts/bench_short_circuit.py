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
- the time inside the other FMU calls a master makes per communication step, measured around the raw
  calls as well: fmi2SetReal and fmi2SetRealInputDerivatives for the current and its slope, fmi2GetReal
  and fmi2GetBoolean for the pole voltage, resistance and arc.active ("set/get per doStep"), and
  "x real time, all calls": the time inside all of them over the simulated time.

`--phases MS` adds, per communication step, a table of where the time inside fmi2DoStep goes: per window
of MS ms of simulated time the doSteps' time (median over the repeats) and its share of the run's, the
internal steps (`solver.steps`: the mechanism's and the thermal network's, which takes one per doStep),
rejected steps and Newton iterations (deterministic: read from the FMU's `solver.*` counters after each
doStep, outside the timed call), and the FMU's event messages (mechanism moving, latch release,
separation, arc, open stop) in the window where they fall.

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


COUNTERS = ("solver.steps", "solver.rejected", "solver.newton_iterations")


def once(pkg, h, t_end, after, params=None, counters=False):
    """One run; a doStep that fails ends it and is reported (time and the FMU's last log message).
    `counters`: the integrator's counters after every doStep (read outside the timed call) go to
    "counts", the doSteps' end times to "times" and the log messages to "messages"."""
    coupled = pkg.has("arc.active")
    b = pkg.instance("bench", params, timing=True, log=True)
    counts = []
    if counters:
        step = b.step

        def counted(*args):
            step(*args)
            counts.append(tuple(b.get_int(c) for c in COUNTERS))

        b.step = counted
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
        "times": list(res.t),
        "counts": counts,
        "messages": [m[2] for m in b.messages],
        "dostep_times": d,
        "n": len(d),
        "wall": wall,
        "rate": len(d) / wall,
        "share": sum(d) / wall,
        "mean": sum(d) / len(d),
        "median": statistics.median(d),
        "worst": max(d),
        "tail": sum(slowest) / sum(d),
        "rt": sum(d) / res.t[-1],  # the runs start at t = 0
        "io": (sum(b.input_times) + sum(b.output_times)) / len(d),
        "rt_all": (sum(d) + sum(b.input_times) + sum(b.output_times)) / res.t[-1],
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
    ap.add_argument("--phases", type=float, default=None, metavar="MS",
                    help="add a table per MS ms of simulated time: doStep time, internal steps, rejected "
                         "steps, Newton iterations, events")
    args = ap.parse_args()
    if args.phases is not None and not args.phases > 0.0:
        ap.error(f"--phases {args.phases:g}: the window must be a positive number of ms")
    pkg = Package(args.fmu)
    counters = args.phases is not None
    if counters and not all(pkg.has(c) for c in COUNTERS):
        ap.error(f"--phases: this FMU has not all of the counters {', '.join(COUNTERS)}")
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
    phase_rows = []
    for h in (float(x) for x in args.steps.split(",")):
        runs = []
        for k in range(args.repeats):
            r = once(pkg, h, args.t_end, args.after, params, counters)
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
               for key in ("n", "wall", "rate", "share", "mean", "median", "worst", "tail", "rt", "io",
                           "rt_all")}
        rows.append((h, med, runs[0]))
        if counters:
            phase_rows.append((h, runs))
    print(f"scenario (c), 20 kA prospective at 400 V, pf 0.25, medians of {args.repeats} run(s)"
          + "".join(f", {k} = {v:g}" for k, v in params.items())
          + ("" if rows[0][2]["coupled"] else " -- this FMU has no arc: resistance-coupled master, no interruption"))
    print(f"  {'step':>6} {'doSteps':>8} {'doSteps/s':>10} {'wall (s)':>9} {'FMU share':>10} "
          f"{'mean doStep':>12} {'median':>10} {'worst doStep':>13} {'slowest 1 %':>12} {'x real time':>12} "
          f"{'interrupted':>12} {'internal steps':>15} {'set/get per doStep':>19} {'x real time, all calls':>23}")
    for h, m, first in rows:
        if m is None:
            print(f"  {h * 1e6:4g} us  FAILED after {first['n']} doSteps: {first['failed']}")
            continue
        intr = first["interruption"]
        print(f"  {h * 1e6:4g} us {m['n']:8.0f} {m['rate']:10.0f} {m['wall']:9.3f} {100 * m['share']:9.1f} % "
              f"{m['mean'] * 1e6:9.2f} us {m['median'] * 1e6:7.2f} us {m['worst'] * 1e6:10.1f} us "
              f"{100 * m['tail']:10.1f} % {m['rt']:12.2f} "
              f"{(f'{intr * 1e3:.3f} ms' if not math.isnan(intr) else '-'):>12} {first['internal']:15d} "
              f"{m['io'] * 1e6:16.2f} us {m['rt_all']:23.2f}")
    for h, runs in phase_rows:
        print_phases(h, runs, args.phases * 1e-3)


def print_phases(h, runs, window):
    """The table of --phases for the runs at communication step h (s), windows of `window` s."""
    first = runs[0]
    times = first["times"]
    nwin = max(1, math.ceil(times[-1] / window - 1e-9))
    # per window: doStep time of each run (the runs take the same steps: the counts are the first's)
    walls = [[0.0] * nwin for _ in runs]
    for r, run_walls in zip(runs, walls):
        for t, d in zip(r["times"], r["dostep_times"]):
            run_walls[min(nwin - 1, int((t - 0.5 * h) / window))] += d
    med = [statistics.median(w[k] for w in walls) for k in range(nwin)]
    total = sum(med)
    counts = [[0, 0, 0] for _ in range(nwin)]
    last = (0, 0, 0)
    for t, c in zip(times, first["counts"]):
        k = min(nwin - 1, int((t - 0.5 * h) / window))
        for i in range(3):
            counts[k][i] += c[i] - last[i]
        last = c
    events = [[] for _ in range(nwin)]
    for m in first["messages"]:
        if not m.startswith("t = "):  # the FMU's event messages: "t = <s> s: what ..."
            continue
        try:
            t = float(m[4:].split(" s", 1)[0])
        except ValueError:
            continue
        k = min(nwin - 1, max(0, int(t / window)))
        what = m.split(": ", 1)[1].split(" (", 1)[0].split(" at i", 1)[0]
        events[k].append(f"{what} {t * 1e3:.3f}")
    n_per = round(window / h)
    print(f"\nwhere the time inside fmi2DoStep goes at {h * 1e6:g} us steps (windows of {window * 1e3:g} ms, "
          f"{n_per} doSteps; doStep time the median of {len(runs)} run(s), the counts of the first)")
    print(f"  {'from (ms)':>9} {'doSteps (ms)':>12} {'share':>7} {'per doStep':>11} {'steps':>6} {'rejected':>8} "
          f"{'Newton its':>10}  events (ms)")
    for k in range(nwin):
        n = sum(1 for t in times if min(nwin - 1, int((t - 0.5 * h) / window)) == k)
        print(f"  {k * window * 1e3:9.2f} {med[k] * 1e3:12.3f} {100 * med[k] / total:6.1f} % "
              f"{med[k] / max(n, 1) * 1e6:8.1f} us {counts[k][0]:6d} {counts[k][1]:8d} {counts[k][2]:10d}  "
              + "; ".join(events[k]))


if __name__ == "__main__":
    main()
