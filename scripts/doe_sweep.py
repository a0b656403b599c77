"""Design-of-experiments sweep of the breaker's opening (DESIGN 1 and 2: breaker designers sweep spring
stiffness, contact force and flexibility over hundreds of runs, on one machine or a cluster).

A full-factorial grid over FMU parameters; at every point the instantaneous trip at --multiple x Ii
(50 Hz from a current zero, 10 us steps, scenario (b)) with the flexible mechanism, the rigid one or both.
The runs are independent FMU instances, evaluated in parallel with dask: a local cluster of --workers
processes by default, or the cluster whose scheduler runs at --scheduler (every worker needs the FMU at
the same path and this repository's scripts/ on its Python path).

Per run: the latch release time, the contact separation, the first arrival at the open stop and the
full opening (all after the release, ms), the maximum contact speed (m/s), the angle at the end (deg)
and the closed contact force F_K (calculated parameter calibration.contact_force, N). A point whose
parameters the FMU refuses is a row with the FMU's message, a point without a latch release a row
that says so: neither ends the sweep.

    .venv/bin/python scripts/doe_sweep.py --param spring.main.stiffness=12000:18000:4 \\
        --param spring.contact.preload=0.28,0.31448,0.35 --variant both

--param NAME=LO:HI:N gives N points from LO to HI, NAME=V1,V2,... the listed values. Results go to
--out (CSV, default out/doe.csv) and a plot beside it (maximum contact speed and separation against
each swept parameter); the table to stdout, progress to stderr."""
import argparse
import csv
import itertools
import math
import pathlib
import sys
import time

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from flextrip_tools.instance import DEFAULT_FMU, Package  # noqa: E402

COLUMNS = ["variant", "release_ms", "separation_ms", "open_stop_ms", "full_open_ms", "max_speed_m_s",
           "final_angle_deg", "contact_force_n", "error"]

_PACKAGES = {}


def progress(msg):
    print(f"[doe] {msg}", file=sys.stderr, flush=True)


def parse_param(item, pkg):
    """NAME=LO:HI:N or NAME=V1,V2,...: (name, [values]); raises ValueError with the reason."""
    name, sep, spec = item.partition("=")
    if not sep:
        raise ValueError(f"{item!r}: expected NAME=LO:HI:N or NAME=V1,V2,...")
    var = pkg.vars.get(name)
    if var is None or var.causality != "parameter":
        raise ValueError(f"{name!r} is not a parameter of the FMU")
    if ":" in spec:
        parts = spec.split(":")
        if len(parts) != 3:
            raise ValueError(f"{item!r}: a range is LO:HI:N")
        lo, hi, n = float(parts[0]), float(parts[1]), int(parts[2])
        if n < 1:
            raise ValueError(f"{item!r}: N must be at least 1")
        values = [lo] if n == 1 else [lo + (hi - lo) * k / (n - 1) for k in range(n)]
    else:
        values = [float(v) for v in spec.split(",") if v.strip()]
        if not values:
            raise ValueError(f"{item!r}: no values")
    return name, values


def run_point(fmu, params, flexible, multiple, after):
    """One opening (runs on a dask worker): a dict of COLUMNS plus the parameters."""
    from flextrip_tools import scenarios  # imported on the worker
    from fmpy.fmi1 import FMICallException
    pkg = _PACKAGES.get(fmu)
    if pkg is None:
        pkg = _PACKAGES[fmu] = Package(fmu)
    row = dict(params)
    row["variant"] = "flexible" if flexible else "rigid"
    try:
        op = scenarios.instantaneous_opening(pkg, flexible, multiple=multiple, after_release=after,
                                             params=params, log=True)
        b = pkg.instance("doe-fk", {**params, "flexible": flexible})
        fk = b.get("calibration.contact_force")[0]
        b.close()
    except FMICallException as e:
        # the FMU's own message (the last error it logged) says which parameter and why
        row["error"] = "refused by the FMU: " + (getattr(e, "fmu_message", None) or str(e))
        return row
    if math.isnan(op.trip_time):
        row["error"] = f"no latch release within 0.2 s at {multiple:g} x Ii"
        return row
    ms = 1e3
    row.update({
        "release_ms": op.trip_time * ms,
        "separation_ms": (op.separation - op.trip_time) * ms,
        "open_stop_ms": (op.reached_open - op.trip_time) * ms,
        "full_open_ms": (op.full_open - op.trip_time) * ms,
        "max_speed_m_s": op.max_speed,
        "final_angle_deg": math.degrees(op.final_angle),
        "contact_force_n": fk,
        "error": "",
    })
    return row


def plot(rows, names, path):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    ok = [r for r in rows if not r["error"]]
    fig, axes = plt.subplots(2, len(names), figsize=(4.5 * len(names), 6.5), squeeze=False)
    for j, name in enumerate(names):
        for variant, marker in (("flexible", "o"), ("rigid", "s")):
            pts = sorted((r[name], r["max_speed_m_s"], r["separation_ms"]) for r in ok if r["variant"] == variant)
            if not pts:
                continue
            x = [p[0] for p in pts]
            axes[0][j].plot(x, [p[1] for p in pts], marker, label=variant, alpha=0.7)
            axes[1][j].plot(x, [p[2] for p in pts], marker, label=variant, alpha=0.7)
        unit = rows[0].get("_units", {}).get(name, "")
        axes[0][j].set_ylabel("max contact speed (m/s)")
        axes[1][j].set_ylabel("separation after release (ms)")
        axes[1][j].set_xlabel(f"{name} ({unit})" if unit else name)
        for ax in axes[:, j]:
            ax.grid(True, alpha=0.3)
            ax.legend()
    fig.suptitle("DOE sweep: instantaneous trip, every point of the grid")
    fig.tight_layout()
    fig.savefig(path, dpi=110)
    plt.close(fig)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("--param", action="append", default=[], metavar="NAME=LO:HI:N|NAME=V1,V2",
                    help="a swept parameter (repeatable; the grid is their full factorial)")
    ap.add_argument("--variant", choices=["flexible", "rigid", "both"], default="both")
    ap.add_argument("--multiple", type=float, default=1.2, help="current as a multiple of Ii (default 1.2)")
    ap.add_argument("--after", type=float, default=10e-3, help="run on after the latch release, s")
    ap.add_argument("--workers", type=int, default=0, help="local dask worker processes (default: CPU count)")
    ap.add_argument("--scheduler", default=None, help="address of a running dask scheduler (a cluster)")
    ap.add_argument("--out", default="out/doe.csv")
    ap.add_argument("--fmu", default=str(DEFAULT_FMU))
    args = ap.parse_args()
    fmu = pathlib.Path(args.fmu).resolve()
    if not fmu.exists():
        ap.error(f"{fmu} does not exist: run scripts/build-fmu first")
    pkg = Package(fmu)
    if not args.param:
        ap.error("give at least one --param to sweep")
    try:
        grid = [parse_param(p, pkg) for p in args.param]
    except ValueError as e:
        ap.error(f"--param {e}")
    names = [n for n, _ in grid]
    if len(set(names)) != len(names):
        ap.error("a parameter is swept twice")
    variants = {"flexible": [True], "rigid": [False], "both": [True, False]}[args.variant]
    points = [dict(zip(names, combo)) for combo in itertools.product(*(v for _, v in grid))]
    tasks = [(p, flex) for p in points for flex in variants]
    progress(f"{len(points)} grid points x {len(variants)} variant(s) = {len(tasks)} runs")

    from dask.distributed import Client, LocalCluster, as_completed
    cluster = None
    if args.scheduler:
        client = Client(args.scheduler)
    else:
        import os
        n = args.workers or os.cpu_count() or 1
        cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, dashboard_address=None)
        client = Client(cluster)
    progress(f"dask: {len(client.scheduler_info()['workers'])} worker(s)")
    start = time.perf_counter()
    futures = [client.submit(run_point, str(fmu), p, flex, args.multiple, args.after, pure=False)
               for p, flex in tasks]
    rows = []
    try:
        for k, fut in enumerate(as_completed(futures), 1):
            row = fut.result()
            rows.append(row)
            what = row["error"] or f"max speed {row['max_speed_m_s']:.3f} m/s"
            progress(f"{k}/{len(tasks)} ({time.perf_counter() - start:.0f} s): "
                     f"{row['variant']} {', '.join(f'{n}={row[n]:g}' for n in names)}: {what}")
    finally:
        client.close()
        if cluster is not None:
            cluster.close()
    rows.sort(key=lambda r: ([r[n] for n in names], r["variant"]))
    out = pathlib.Path(args.out)
    out.parent.mkdir(parents=True, exist_ok=True)
    with open(out, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=names + COLUMNS)
        w.writeheader()
        w.writerows(rows)
    units = {n: pkg.vars[n].unit or "" for n in names}
    if rows:
        rows[0]["_units"] = units
        plot(rows, names, out.with_suffix(".png"))
        del rows[0]["_units"]
    head = "".join(f"{n:>28}" for n in names)
    print(f"DOE sweep, {args.multiple:g} x Ii, {len(tasks)} runs in {time.perf_counter() - start:.1f} s "
          f"(times after the latch release)")
    print(f"{head} {'variant':>9} {'release':>9} {'separation':>11} {'open stop':>10} {'max speed':>10} "
          f"{'F_K':>8}")
    for r in rows:
        vals = "".join(f"{r[n]:>28g}" for n in names)
        if r["error"]:
            print(f"{vals} {r['variant']:>9}  {r['error']}")
        else:
            print(f"{vals} {r['variant']:>9} {r['release_ms']:7.3f} ms {r['separation_ms']:8.3f} ms "
                  f"{r['open_stop_ms']:7.3f} ms {r['max_speed_m_s']:6.3f} m/s {r['contact_force_n']:6.2f} N")
    print(f"CSV: {out}; plot: {out.with_suffix('.png')}")


if __name__ == "__main__":
    main()
