"""FlexTrip demo through fmpy: an overload (thermal release), an instantaneous case (magnetic release)
and the time-current characteristic (out/demo.png); then the mechanism (issue 5): the instantaneous trip
at 1.2 Ii opening the contacts, flexible against rigid with the paper's Table 1 quantities, and the 20 kA
prospective short circuit limited and interrupted by the arc (out/opening_angle.png, short_circuit.png,
forces.png, velocity_flexible_rigid.png)."""
import math
import sys

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

from flextrip_tools import plots, scenarios  # noqa: E402
from flextrip_tools.instance import ROOT, Package  # noqa: E402
from flextrip_tools.trip_curve import curve as trip_curve  # noqa: E402

OUT = ROOT / "out"
IN = 160.0


def progress(msg):
    print(f"[demo] {msg}", file=sys.stderr, flush=True)


def main():
    pkg = Package()
    OUT.mkdir(exist_ok=True)

    progress("overload: 3 Ir DC from cold at 40 degC, 1 s steps")
    b = pkg.instance("overload")
    ov = {"t": [], "Tc": [], "Tb": [], "Fb": []}
    while b.t < 300.0:
        b.step(3 * IN, 1.0)
        tc, tb, fb = b.get("temperature.conductor", "temperature.bimetal", "force.bimetal")
        ov["t"].append(b.t), ov["Tc"].append(tc - 273.15), ov["Tb"].append(tb - 273.15), ov["Fb"].append(fb)
    t_overload = b.get("trip.time")[0]
    release = b.get("latch.release_force")[0]
    b.close()

    progress("instantaneous: 1.2 Ii at 50 Hz from a voltage zero, 0.1 ms steps")
    b = pkg.instance("instantaneous")
    w, amp, h = 2 * math.pi * 50, math.sqrt(2) * 1.2 * 10 * IN, 1e-4
    ins = {"t": [], "i": [], "Fem": [], "u": []}
    t_inst = None
    while b.t < 0.02 - 1e-12:
        i0, i1 = amp * math.sin(w * b.t), amp * math.sin(w * (b.t + h))
        b.step(i0, h, (i1 - i0) / h)
        i, fem, u = b.get("current", "force.electromagnet", "voltage")
        ins["t"].append(b.t * 1e3), ins["i"].append(i / 1e3), ins["Fem"].append(fem), ins["u"].append(u)
        if t_inst is None and b.tripped():
            t_inst = b.get("trip.time")[0]
    preload = b.get("calibration.armature_preload")[0]
    b.close()

    progress("time-current characteristic: 1.2 ... 9 Ir from cold")
    curve = trip_curve(pkg, [1.2, 1.3, 1.5, 2, 3, 4, 6, 8, 9])

    print("FlexTrip demo (160 A thermal-magnetic MCCB, Ir = In, Ii = 10 In, 40 degC)")
    print(f"  overload 3 Ir:      thermal release after {t_overload:8.2f} s (bimetal push reached {release:.2f} N)")
    print(f"  instantaneous 1.2 Ii: magnetic release at {t_inst * 1e3:8.3f} ms (armature preload {preload:.1f} N)")
    print("  time-current points (DC from cold):")
    for x, t in curve:
        print(f"    {x:4.1f} Ir: {t:9.2f} s")

    fig, ax = plt.subplots(2, 2, figsize=(12, 8))
    a = ax[0, 0]
    a.plot(ov["t"], ov["Tc"], label="conductor")
    a.plot(ov["t"], ov["Tb"], label="bimetal")
    a.axvline(t_overload, color="k", ls="--", label=f"release {t_overload:.1f} s")
    a.set(xlabel="time (s)", ylabel="temperature (degC)", title="Overload 3 Ir: temperatures")
    a.legend()
    a = ax[0, 1]
    a.plot(ov["t"], ov["Fb"], label="bimetal push on trip bar")
    a.axhline(release, color="r", ls=":", label="latch release load")
    a.set(xlabel="time (s)", ylabel="force (N)", title="Overload 3 Ir: bimetal force, Eq. (11)")
    a.legend()
    a = ax[1, 0]
    a.plot(ins["t"], ins["Fem"], label="armature pull")
    a.axhline(preload, color="r", ls=":", label="calibrated preload")
    a.axvline(t_inst * 1e3, color="k", ls="--", label=f"release {t_inst * 1e3:.2f} ms")
    a2 = a.twinx()
    a2.plot(ins["t"], ins["i"], color="gray", alpha=0.6)
    a2.set_ylabel("current (kA)")
    a.set(xlabel="time (ms)", ylabel="force (N)", title="1.2 Ii at 50 Hz: magnetic release, Eq. (10)")
    a.legend(loc="lower left")
    a = ax[1, 1]
    xs, ts = zip(*curve)
    a.loglog(xs, ts, "o-", label="FlexTrip")
    for x, lo, hi in [(2, 60, 200), (3, 25, 110), (6, 5, 20)]:
        a.plot([x, x], [lo, hi], color="g", lw=6, alpha=0.3)
    a.set(xlabel="current / Ir", ylabel="trip time (s)", title="Time-current characteristic (bands: catalogue-like)")
    a.grid(True, which="both", alpha=0.3)
    a.legend()
    fig.tight_layout()
    png = OUT / "demo.png"
    fig.savefig(png, dpi=110)
    print(f"  plot: {png.relative_to(ROOT)}")
    mechanism(pkg)


def mechanism(pkg):
    runs, why = scenarios.issue5_runs(pkg, progress)
    if runs is None:
        print(f"  mechanism scenarios skipped: {why}")
        return
    rigid, flex, sc, fin = runs
    print("Mechanism (issue 5):")
    print("  instantaneous trip at 1.2 Ii (50 Hz from a current zero, 10 us steps):")
    for op in (flex, rigid):
        print("  " + scenarios.describe_opening(op))
    print("  " + scenarios.format_table1(rigid, flex).replace("\n", "\n  "))
    print(f"  max contact speed flexible / rigid = {flex.max_speed / rigid.max_speed:.4f} "
          f"(paper Table 1: {2.59 / 2.97:.4f})")
    if not scenarios.flexible_arm(pkg):
        print("  note: the packaged model's contact arm is a rigid body: `flexible` does not change it")
    print("  20 kA prospective short circuit at 400 V, pf 0.25, closing at a voltage zero (10 us steps):")
    print("    " + scenarios.describe_short_circuit(sc, fin))
    for name, _, fig in plots.figures(rigid, flex, sc):
        fig.savefig(OUT / name, dpi=110)
        plots.plt.close(fig)
        print(f"  plot: {(OUT / name).relative_to(ROOT)}")


if __name__ == "__main__":
    main()
