"""fmpy-level benchmark: a 2 h overload at 1 s communication steps. Reports the wall time of the loop
and the time spent inside the fmpy calls (setReal + doStep + getReal: Python wrapper, ctypes and the
FMU itself), as medians over repeats. The FMU's own time per doStep is measured natively by the
criterion bench `cargo bench --bench dostep`."""
import argparse
import pathlib
import shutil
import statistics
import sys
import time

from fmpy import extract, read_model_description
from fmpy.fmi2 import FMU2Slave

ROOT = pathlib.Path(__file__).resolve().parents[1]


def once(md, unzipdir):
    vr = {v.name: v.valueReference for v in md.modelVariables}
    f = FMU2Slave(guid=md.guid, unzipDirectory=unzipdir, modelIdentifier="FlexTrip", instanceName="bench")
    f.instantiate()
    f.setupExperiment(startTime=0.0, stopTime=7200.0)
    f.enterInitializationMode()
    f.exitInitializationMode()
    inside = 0.0
    start = time.perf_counter()
    t = 0.0
    for _ in range(7200):
        a = time.perf_counter()
        f.setReal([vr["current"]], [1.05 * 160.0])
        f.doStep(t, 1.0)
        y = f.getReal([vr["temperature.bimetal"], vr["voltage"]])
        inside += time.perf_counter() - a
        t += 1.0
    wall = time.perf_counter() - start
    f.terminate()
    f.freeInstance()
    return wall, inside, y


def main():
    ap = argparse.ArgumentParser(description=__doc__)
    ap.add_argument("--repeats", type=int, default=5)
    ap.add_argument("--fmu", default=str(ROOT / "fmu" / "FlexTrip.fmu"), help="the FMU (default fmu/FlexTrip.fmu)")
    args = ap.parse_args()
    fmu = args.fmu
    if not pathlib.Path(fmu).is_file():
        sys.exit(f"bench_overload: no FMU at {fmu} (build it with scripts/build-fmu)")
    md = read_model_description(fmu)
    unzipdir = extract(fmu)
    walls, insides = [], []
    try:
        for k in range(args.repeats):
            wall, inside, y = once(md, unzipdir)
            walls.append(wall)
            insides.append(inside)
            print(f"[bench] run {k + 1}/{args.repeats}: {wall * 1e3:.1f} ms wall, {inside * 1e3:.1f} ms in fmpy calls")
    finally:
        shutil.rmtree(unzipdir, ignore_errors=True)
    w, i = statistics.median(walls), statistics.median(insides)
    print(f"2 h at 1 s steps (7200 doSteps), median of {args.repeats}: wall {w * 1e3:.1f} ms "
          f"({7200 / w:.0f} doSteps/s, {7200 / w:.0f}x faster than real time); "
          f"in fmpy calls (Python wrapper + ctypes + FMU) {i * 1e3:.1f} ms = {100 * i / w:.1f} % of the loop; "
          f"the FMU's own share is the criterion doStep median x 7200 over this wall time")
    print(f"final bimetal temperature {y[0] - 273.15:.2f} degC, pole voltage {y[1] * 1e3:.2f} mV")


if __name__ == "__main__":
    main()
