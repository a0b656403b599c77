"""Documentation plots of the FMU: runs scenarios (b) flexible and rigid and (c) on the packaged FMU
through fmpy and writes the issue-5 plots as small deterministic PNGs (fixed size and dpi, no software
version in the metadata) into OUTDIR, with OUTDIR/plots.json = [{"file": ..., "caption": ...}] for
`flextrip package --plots OUTDIR`. An FMU without the mechanism gives an empty list and a note.

usage: doc_plots.py OUTDIR [--fmu fmu/FlexTrip.fmu]"""
import argparse
import json
import pathlib
import sys

sys.path.insert(0, str(pathlib.Path(__file__).resolve().parent))
from flextrip_tools import plots, scenarios  # noqa: E402
from flextrip_tools.instance import DEFAULT_FMU, Package  # noqa: E402

DPI = 100


def progress(msg):
    print(f"[doc_plots] {msg}", file=sys.stderr, flush=True)


def main():
    ap = argparse.ArgumentParser(description=__doc__, formatter_class=argparse.RawDescriptionHelpFormatter)
    ap.add_argument("outdir")
    ap.add_argument("--fmu", default=str(DEFAULT_FMU))
    args = ap.parse_args()
    out = pathlib.Path(args.outdir)
    out.mkdir(parents=True, exist_ok=True)
    runs, why = scenarios.issue5_runs(Package(args.fmu), progress)
    index = []
    if runs is None:
        progress(f"no plots: {why}")
    else:
        rigid, flex, sc, _ = runs
        for name, caption, fig in plots.figures(rigid, flex, sc, size=plots.DOC_SIZE):
            fig.savefig(out / name, dpi=DPI, metadata={"Software": None})
            plots.plt.close(fig)
            index.append({"file": name, "caption": caption})
            progress(f"wrote {out / name}")
    (out / "plots.json").write_text(json.dumps(index, indent=1) + "\n")
    progress(f"wrote {out / 'plots.json'} ({len(index)} plots)")


if __name__ == "__main__":
    main()
