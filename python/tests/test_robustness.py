"""`dcmwalk robustness`: one parameter at a time over its useful range, every architecture, walked / fell table.

Default run: three single walks (mpc+position, one seed; about 20 s): a CoM height 2 cm above the home posture's
with and without the CoM height transition, and a 5 cm swing. DCMWALK_LONG_TESTS=1: the full
sweep (7 parameters x 6 values x 4 architectures x 2 seeds, 2 jobs), which must find every value inside the
documented ranges walked by every architecture and seed, and every value outside them refused by the config
check (exit status 0, no cell marked `!`)."""
import csv
import os
import subprocess
import sys

import pytest

DCMWALK = [sys.executable, "-m", "dcmwalk.cli"]
LONG = os.environ.get("DCMWALK_LONG_TESTS") == "1"


def _run(out, *args, timeout=600):
    return subprocess.run(DCMWALK + ["robustness", "--out", str(out)] + list(args), capture_output=True, text=True,
                          timeout=timeout)


def _rows(out):
    with open(os.path.join(out, "robustness.csv")) as f:
        return list(csv.DictReader(f))


def test_a_changed_com_height_and_a_higher_swing_walk_and_the_table_says_so(tmp_path):
    # planner.com_height 0.55 (2 cm above the home posture's) fell before the first step without the CoM height
    # transition (its off switch, planner.com_height_speed = 0, is the cross-check); planner.swing_height 0.05 fell
    # at lift-off with a flat swing foot (the ankle at its pitch limit) and walks with the toe-down pitch.
    for name, v, extra, expect in (("planner.com_height", 0.55, [], "walked"),
                                   ("planner.com_height", 0.55, ["--set", "planner.com_height_speed=0"], "fell"),
                                   ("planner.swing_height", 0.05, [], "walked")):
        out = tmp_path / f"{name}-{v}-{len(extra)}"
        p = _run(out, "--param", name, "--values", str(v), "--arch", "mpc+position", "--seeds", "1", *extra)
        assert p.returncode == (0 if expect == "walked" else 1), p.stdout + p.stderr
        assert f"[robustness] 1/1 walks, {0 if expect == 'walked' else 1} not as expected" in p.stderr
        (r,) = _rows(out)
        assert (r["param"], float(r["value"]), r["architecture"], r["status"]) == (name, v, "mpc+position", expect)
        assert float(r["speed_mps"]) == 0.2
        if expect == "walked":  # 2 m at 0.2 m/s (ground-truth base travel)
            assert float(r["distance_m"]) > 1.9
        md = (out / "robustness.md").read_text()
        assert f"| {name} | {v:g} | 0.2 | walks | {'walked' if expect == 'walked' else '! fell'}" in md
    # Below the robot's walkable CoM heights (robot file: planner.com_height_min = 0.52 m) the config check refuses
    # the value naming the field: as expected, so the command succeeds.
    p = _run(tmp_path / "refused", "--param", "planner.com_height", "--values", "0.50", "--arch", "mpc+position",
             "--seeds", "1")
    assert p.returncode == 0, p.stdout + p.stderr
    (r,) = _rows(tmp_path / "refused")
    assert (r["expect"], r["status"], r["ok"]) == ("refused", "refused", "True")
    assert r["error"].startswith("planner.com_height: expected in [planner.com_height_min, planner.com_height_max]")


def test_values_without_their_parameter_are_refused_naming_the_option(tmp_path):
    p = _run(tmp_path, "--values", "0.5")
    assert p.returncode == 2 and "--values: expected exactly one --param" in p.stderr


@pytest.mark.skipif(not LONG, reason="the full sweep (336 walks, about 15 min on 2 cores): DCMWALK_LONG_TESTS=1")
def test_the_defaults_walk_across_the_documented_ranges_of_every_swept_parameter(tmp_path):
    p = _run(tmp_path, "--jobs", "2", timeout=3 * 3600)
    rows = _rows(tmp_path)
    bad = [(r["param"], r["value"], r["architecture"], r["seed"], r["status"], r["distance_m"], r["error"])
           for r in rows if r["ok"] != "True"]
    assert p.returncode == 0 and not bad, bad
    assert len(rows) == 7 * 6 * 4 * 2
