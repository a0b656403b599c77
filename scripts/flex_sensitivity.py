"""Which part's flexibility changes the opening: the trip through fmpy with the mechanism rigid, fully
flexible, and with one body at a time flexible (the model file's per-body switch; the bimetal is
flexible in every variant), on both release paths:

- magnetic: 1.2 Ii at 50 Hz from a current zero, 10 us steps (scenario (b) of issue 5);
- thermal: 3 Ir DC from cold, found at 10 ms steps and re-run at 10 us steps around the release.

Prints, per variant, the time from latch release to contact separation and to the arm's first
arrival at its open stop, and the largest contact speed; writes the table to out/flex_sensitivity.txt
and a bar chart to out/flex_sensitivity.png.

    .venv/bin/python scripts/flex_sensitivity.py [--fmu fmu/FlexTrip.fmu] [--out out]
"""
import argparse
import math
import pathlib
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from flextrip_tools import scenarios  # noqa: E402
from flextrip_tools.instance import DEFAULT_FMU, Package  # noqa: E402
from flextrip_tools.variants import ALWAYS_FLEXIBLE, discard, flexible_bodies, only_flexible  # noqa: E402

RELEASES = (
    ("magnetic", "1.2 Ii, 50 Hz", lambda pkg, flex: scenarios.instantaneous_opening(pkg, flex)),
    ("thermal", "3 Ir DC from cold", lambda pkg, flex: scenarios.thermal_opening(pkg, flex)),
)


def progress(msg):
    print(f"[flex-sensitivity] {msg}", file=sys.stderr, flush=True)


def row(op):
    rel = op.trip_time
    return {
        "release": rel,
        "separation": (op.separation - rel) * 1e3,
        "open": (op.reached_open - rel) * 1e3,
        "speed": op.max_speed,
    }


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--fmu", default=str(DEFAULT_FMU))
    ap.add_argument("--out", default=str(pathlib.Path(__file__).resolve().parents[1] / "out"))
    args = ap.parse_args()
    out = pathlib.Path(args.out)
    out.mkdir(parents=True, exist_ok=True)
    base = Package(args.fmu)
    bodies = [b for b in flexible_bodies(base) if b != ALWAYS_FLEXIBLE]
    # (label, package, the FMI parameter `flexible`)
    variants = [("rigid", base, False), ("all flexible", base, True)]
    made = []
    for b in bodies:
        pkg = only_flexible(args.fmu, {b})
        made.append(pkg)
        variants.append((f"only {b}", pkg, True))
    results = {}
    start = time.perf_counter()
    try:
        for key, what, run in RELEASES:
            for label, pkg, flex in variants:
                progress(f"{key} release ({what}): {label} ({time.perf_counter() - start:.0f} s)")
                results[(key, label)] = row(run(pkg, flex))
    finally:
        for pkg in made:
            discard(pkg)
    lines = []
    for key, what, _ in RELEASES:
        ref = results[(key, "rigid")]
        lines.append(f"{key} release, {what} (times from the latch release, at "
                     f"{ref['release']:.6f} s for the rigid mechanism):")
        lines.append(f"  {'variant':<18}{'separation ms':>14}{'vs rigid':>10}{'open stop ms':>14}"
                     f"{'vs rigid':>10}{'max v_K m/s':>13}")
        for label, _, _ in variants:
            r = results[(key, label)]
            ds, do = r["separation"] - ref["separation"], r["open"] - ref["open"]
            lines.append(f"  {label:<18}{r['separation']:14.3f}{ds:+10.3f}{r['open']:14.3f}{do:+10.3f}"
                         f"{r['speed']:13.3f}")
        lines.append("")
    text = "\n".join(lines)
    print(text)
    (out / "flex_sensitivity.txt").write_text(text + "\n")
    plot(results, [v[0] for v in variants], out / "flex_sensitivity.png")
    progress(f"wrote {out / 'flex_sensitivity.txt'} and {out / 'flex_sensitivity.png'}")


def plot(results, labels, path):
    import matplotlib

    matplotlib.use("Agg")
    import matplotlib.pyplot as plt

    fig, axes = plt.subplots(1, 2, figsize=(11, 4.2), sharey=True)
    y = range(len(labels))
    for ax, (key, what, _) in zip(axes, RELEASES):
        sep = [results[(key, lab)]["separation"] for lab in labels]
        opn = [results[(key, lab)]["open"] for lab in labels]
        ax.barh([k + 0.2 for k in y], sep, height=0.4, label="separation")
        ax.barh([k - 0.2 for k in y], opn, height=0.4, label="open stop reached")
        ax.set_title(f"{key} release ({what})")
        ax.set_xlabel("time after latch release (ms)")
        ax.grid(axis="x", alpha=0.3)
        for k, (s, o) in enumerate(zip(sep, opn)):
            if not math.isnan(s):
                ax.text(s, k + 0.2, f" {s:.2f}", va="center", fontsize=7)
            if not math.isnan(o):
                ax.text(o, k - 0.2, f" {o:.2f}", va="center", fontsize=7)
    axes[0].set_yticks(list(y), labels)
    axes[0].invert_yaxis()
    handles, names = axes[0].get_legend_handles_labels()
    fig.legend(handles, names, loc="lower center", ncol=2, fontsize=8)
    fig.suptitle("FlexTrip: which part's flexibility changes the opening (10 us steps)")
    fig.tight_layout(rect=(0, 0.06, 1, 1))
    fig.savefig(path, dpi=120)
    plt.close(fig)


if __name__ == "__main__":
    main()
