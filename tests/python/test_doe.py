"""scripts/doe_sweep.py (DESIGN 1 and 2: design-of-experiments sweeps over spring stiffness and
flexibility on a dask cluster): a small grid on a local cluster of two worker processes, one point
refused by the FMU, the CSV and the plot written."""
import csv
import pathlib
import subprocess
import sys

ROOT = pathlib.Path(__file__).resolve().parents[2]


def test_doe_sweep_runs_the_grid_on_a_dask_cluster_and_keeps_refused_points(fmu_path, tmp_path):
    out = tmp_path / "doe.csv"
    cmd = [sys.executable, str(ROOT / "scripts" / "doe_sweep.py"), "--fmu", fmu_path, "--workers", "2",
           "--variant", "flexible", "--after", "6e-3", "--out", str(out),
           "--param", "spring.main.stiffness=12000:18000:2", "--param", "spring.contact.preload=0.31448,20"]
    r = subprocess.run(cmd, capture_output=True, text=True, timeout=600)
    print(r.stdout)
    assert r.returncode == 0, r.stderr[-3000:]
    rows = list(csv.DictReader(open(out)))
    assert len(rows) == 4 and out.with_suffix(".png").exists()
    ok = sorted((float(x["spring.main.stiffness"]), x) for x in rows if not x["error"])
    refused = [x for x in rows if x["error"]]
    assert len(ok) == 2 and len(refused) == 2
    # the FMU's own reason, per point
    assert all("spring.contact.preload" in x["error"] and "[0, 10]" in x["error"] for x in refused)
    (k0, soft), (k1, stiff) = ok
    assert (k0, k1) == (12000.0, 18000.0)
    # a stiffer main spring parts the contacts sooner and swings the arm faster; F_K is the contact
    # spring's, the same for both
    assert float(stiff["separation_ms"]) < float(soft["separation_ms"])
    assert float(stiff["max_speed_m_s"]) > float(soft["max_speed_m_s"])
    assert abs(float(soft["contact_force_n"]) - 19.0) < 0.01
    assert abs(float(stiff["contact_force_n"]) - 19.0) < 0.01
    assert "refused by the FMU" in r.stdout and "4 runs" in r.stdout


def test_doe_sweep_refuses_a_bad_parameter_spec(fmu_path, tmp_path):
    base = [sys.executable, str(ROOT / "scripts" / "doe_sweep.py"), "--fmu", fmu_path, "--out",
            str(tmp_path / "x.csv")]
    for spec, words in (("nonsense=1,2", "not a parameter"), ("spring.main.stiffness=1:2", "LO:HI:N"),
                        ("spring.main.stiffness", "expected NAME=")):
        r = subprocess.run(base + ["--param", spec], capture_output=True, text=True, timeout=120)
        assert r.returncode == 2 and words in r.stderr, (spec, r.stderr)
