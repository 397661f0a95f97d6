"""`dcmwalk report RUN_DIR...`: several runs side by side (overlaid tracking figures, one metrics table)."""
import json
import subprocess
import sys

DCMWALK = [sys.executable, "-m", "dcmwalk.cli"]


def test_report_overlays_runs_and_tabulates_every_summary_key(tmp_path):
    runs = []
    for dcm, wb in (("mpc", "position"), ("instantaneous", "velocity")):
        out = tmp_path / f"{dcm}-{wb}"
        subprocess.run(DCMWALK + ["walk", "--dcm-controller", dcm, "--wholebody", wb, "--speed", "0.2",
                                  "--distance", "0.3", "--no-figures", "--quiet", "--out", str(out)],
                       check=True, timeout=300)
        runs.append(out)
    cmp_dir = tmp_path / "cmp"
    p = subprocess.run(DCMWALK + ["report"] + [str(r) for r in runs] + ["--label", "MPC+pos", "--label", "inst+vel",
                                                                        "--out", str(cmp_dir)],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    md = (cmp_dir / "report.md").read_text()
    for fig in ("dcm.png", "zmp.png", "com.png"):
        assert (cmp_dir / fig).stat().st_size > 10_000 and f"]({fig})" in md
    assert "| metric | MPC+pos | inst+vel |" in md
    table = md.split("## Summary metrics")[1]
    rows = {ln.split(" | ")[0].lstrip("| "): ln for ln in table.splitlines() if ln.startswith("| ")}
    summaries = [json.load(open(r / "summary.json")) for r in runs]
    # every top-level key (nested ones flattened with dots) is a row, with each run's own value
    for k, v in summaries[0].items():
        assert (k in rows) or any(key.startswith(k + ".") for key in rows), k
    cells = [c.strip() for c in rows["dcm_error_max_m"].strip("| ").split("|")]
    assert cells[1:] == [f"{s['dcm_error_max_m']:.4g}" for s in summaries]
    cells = [c.strip() for c in rows["architecture.wholebody"].strip("| ").split("|")]
    assert cells[1:] == ["position", "velocity"]
    assert "cycle_time_us.total.median" in rows  # from timing.json
    assert (cmp_dir / "metrics.csv").read_text().count("\n") == len(rows)  # a header and the same metrics


def test_report_of_a_folder_that_is_no_run_is_refused(tmp_path):
    p = subprocess.run(DCMWALK + ["report", str(tmp_path)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 2 and "expected a run folder" in p.stderr
