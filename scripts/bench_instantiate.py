"""fmpy-level benchmark of making an instance ready to step: fmi2Instantiate, then fmi2SetupExperiment,
the parameters, fmi2EnterInitializationMode and fmi2ExitInitializationMode, as
flextrip_tools.instance.Package.instance does it, and fmi2FreeInstance after it.

Each pass starts a fresh Python process per FMU (the FMUs alternately, so that the machine's load
falls on both alike), which makes, one after the other:

- the first instance of the process, at the default parameters, then
- --repeats instances per parameter set: the defaults, `flexible = false`, and `setting.thermal`
  0.8 with `rated_current` 125 A (a set as a design-of-experiments point would be).

An instance with parameters the process has built before copies that build (the FMU keeps the last
few builds of the process); an instance with other parameters builds them at the end of its
initialization. Reported per FMU and parameter set: the first instance at the set and the median of
the later ones, each the median over the passes, split into fmi2Instantiate and the rest (setup,
parameters, initialization); and the process's resident memory at the end. Progress goes to stderr,
the results to stdout.

    .venv/bin/python scripts/bench_instantiate.py [--passes 3] [--repeats 5] [--fmu A --fmu B ...]
"""
import argparse
import json
import pathlib
import shutil
import statistics
import subprocess
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from flextrip_tools.instance import DEFAULT_FMU, Package  # noqa: E402

SETS = {
    "defaults": {},
    "flexible = false": {"flexible": False},
    "setting.thermal 0.8, rated_current 125 A": {"setting.thermal": 0.8, "rated_current": 125.0},
}


def resident_mib() -> float:
    with open("/proc/self/statm") as f:
        return int(f.read().split()[1]) * 4096 / 2**20


def child(fmu: str, repeats: int) -> dict:
    """One process's measurements: {label: [(instantiate s, rest s), ...]} and the memory."""
    from fmpy.fmi2 import FMU2Slave

    pkg = Package(fmu)

    def timed(params):
        f = FMU2Slave(guid=pkg.md.guid, unzipDirectory=pkg.unzipdir,
                      modelIdentifier=pkg.md.coSimulation.modelIdentifier, instanceName="bench")
        t0 = time.perf_counter()
        f.instantiate()
        t1 = time.perf_counter()
        f.setupExperiment(startTime=0.0)
        for name, value in params.items():
            vr = [pkg.vr[name]]
            if isinstance(value, bool):
                f.setBoolean(vr, [value])
            else:
                f.setReal(vr, [value])
        f.enterInitializationMode()
        f.exitInitializationMode()
        t2 = time.perf_counter()
        f.terminate()
        f.freeInstance()
        return t1 - t0, t2 - t1

    times = {"first of the process (defaults)": [timed({})]}
    for label, params in SETS.items():
        runs = [timed(params) for _ in range(repeats)]
        times[f"{label}: first"] = runs[:1]
        times[f"{label}: later"] = runs[1:]
    out = {"times": times, "resident MiB": resident_mib()}
    shutil.rmtree(pkg.unzipdir, ignore_errors=True)
    return out


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--passes", type=int, default=3, help="fresh processes per FMU (default 3)")
    ap.add_argument("--repeats", type=int, default=5, help="instances per parameter set, at least 2 (default 5)")
    ap.add_argument("--fmu", action="append", help=f"FMU to measure (repeatable; default {DEFAULT_FMU})")
    ap.add_argument("--child", help=argparse.SUPPRESS)
    args = ap.parse_args()
    if args.child:
        print(json.dumps(child(args.child, args.repeats)))
        return
    if args.passes < 1 or args.repeats < 2:
        ap.error("--passes must be at least 1 and --repeats at least 2")
    fmus = args.fmu or [str(DEFAULT_FMU)]
    for f in fmus:
        if not pathlib.Path(f).is_file():
            ap.error(f"--fmu {f}: no such file")
    runs = {f: [] for f in fmus}
    for k in range(args.passes):
        for f in fmus:
            t0 = time.perf_counter()
            p = subprocess.run([sys.executable, __file__, "--child", f, "--repeats", str(args.repeats)],
                               capture_output=True, text=True)
            if p.returncode != 0:
                sys.exit(f"the measuring process for {f} failed:\n{p.stderr}")
            runs[f].append(json.loads(p.stdout))
            print(f"[bench] pass {k + 1}/{args.passes}, {f}: {time.perf_counter() - t0:.1f} s",
                  file=sys.stderr, flush=True)
    print(f"making an instance ready to step: medians over {args.passes} process(es); \"later\" is each "
          f"process's median of {args.repeats - 1} instances")
    for f in fmus:
        print(f"\n{f}")
        print(f"  {'instance':54} {'fmi2Instantiate':>16} {'setup to exit':>14} {'total':>10}")
        for label in runs[f][0]["times"]:
            inst = statistics.median(statistics.median(t[0] for t in r["times"][label]) for r in runs[f])
            rest = statistics.median(statistics.median(t[1] for t in r["times"][label]) for r in runs[f])
            total = statistics.median(statistics.median(sum(t) for t in r["times"][label]) for r in runs[f])
            print(f"  {label:54} {inst * 1e3:13.1f} ms {rest * 1e3:11.1f} ms {total * 1e3:7.1f} ms")
        mem = statistics.median(r["resident MiB"] for r in runs[f])
        print(f"  resident memory of the process at the end: {mem:.1f} MiB")


if __name__ == "__main__":
    main()
