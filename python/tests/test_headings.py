"""Closed-loop walks whose heading crosses +-pi, and backward walking, through the `dcmwalk walk` command line.

Before the planner published its heading (PlanSample::heading), the torso orientation reference was the
arithmetic mean of the feet yaws, each in (-pi, pi]: off by pi once the feet straddled +-pi, and every
architecture fell there (issue 9: `--goal -1 0 0` at about 14 s, the 10 deg/s circle at 21.5 s).
"""
import csv
import json
import math
import os
import subprocess
import sys

import pytest

DCMWALK = [sys.executable, "-m", "dcmwalk.cli"]
ARCHITECTURES = [("mpc", "position"), ("mpc", "velocity"), ("instantaneous", "position"),
                 ("instantaneous", "velocity")]
LONG = os.environ.get("DCMWALK_LONG_TESTS") == "1"


def walk(out, dcm, wb, *args):
    p = subprocess.run(DCMWALK + ["walk", "--dcm-controller", dcm, "--wholebody", wb, "--realism", "nominal",
                                  "--out", str(out), "--no-figures", "--quiet", *args],
                       capture_output=True, text=True, timeout=900)
    s = json.load(open(out / "summary.json"))
    assert p.returncode == 0 and s["fell"] is False, (p.stderr[-2000:], s.get("fall_reason"), s.get("fall_time_s"))
    with open(out / "footsteps.csv") as f:
        steps = list(csv.DictReader(f))
    return s, steps


def final_feet_true(out):
    """Ground-truth (simulator) feet positions at the end of the run [m]."""
    with open(out / "log.csv") as f:
        last = list(csv.DictReader(f))[-1]
    return [(float(last[f"{k}foot_x_true"]), float(last[f"{k}foot_y_true"])) for k in ("l", "r")]


@pytest.mark.parametrize("dcm,wb", ARCHITECTURES)
def test_a_200_degree_turn_through_pi_walks_in_every_architecture(tmp_path, dcm, wb):
    # 0.1 m/s at 20 deg/s for 10 s: a circle of radius 0.29 m through 200 deg, the heading crosses pi at 9 s of
    # the unicycle path (about 10 s into the walk); about 8 s of wall time per architecture.
    out = tmp_path / f"{dcm}_{wb}"
    # The planned anchor: this checks the planner's yaws through pi against the commanded 200 deg. With the default
    # re-anchoring the executed footsteps also carry the measured yaw slip (about -1.6 deg over this turn for the
    # velocity architectures), which is the estimator's correction, not the planner's continuity.
    s, steps = walk(out, dcm, wb, "--speed", "0.1", "--yaw-rate", "20", "--duration", "10",
                    "--set", "estimation.anchor=planned")
    yaws = [float(r["yaw"]) for r in steps]
    # The planned footstep yaws go continuously past pi (no jump by 2 pi between consecutive footsteps).
    assert max(yaws) > math.pi + 0.1 and abs(yaws[-1] - math.radians(200)) < 0.01, yaws
    assert max(abs(b - a) for a, b in zip(yaws, yaws[1:])) < 2 * math.radians(15) + 1e-6
    assert s["ik_warnings"] == 0 and s["dcm_error_max_m"] < 0.05 and s["com_error_max_m"] < 0.02, s
    # Where the simulated feet ended, against the last two planned footsteps.
    planned = {r["foot"]: (float(r["x"]), float(r["y"])) for r in steps[-2:]}
    for (x, y), foot in zip(final_feet_true(out), ("left", "right")):
        assert math.hypot(x - planned[foot][0], y - planned[foot][1]) < 0.05, (foot, x, y, planned[foot])


@pytest.mark.parametrize("dcm,wb", ARCHITECTURES if LONG else ARCHITECTURES[:1])
def test_a_goal_behind_the_start_turns_round_walks_and_turns_back(tmp_path, dcm, wb):
    # The command: turn round to +-pi, walk 1 m, turn back to yaw 0 (35 s simulated, about 20 s of wall
    # time); mpc + position in the default run, the four architectures with DCMWALK_LONG_TESTS=1.
    out = tmp_path / f"{dcm}_{wb}"
    s, steps = walk(out, dcm, wb, "--goal", "-1", "0", "0")
    assert s["ik_warnings"] == 0 and s["dcm_error_max_m"] < 0.05 and s["com_error_max_m"] < 0.02, s
    (lx, ly), (rx, ry) = final_feet_true(out)
    assert abs(0.5 * (lx + rx) + 1.0) < 0.05 and abs(0.5 * (ly + ry)) < 0.05, (lx, ly, rx, ry)
    assert ly > ry  # facing +x again: the left foot on the left


def test_walking_backward_0_5_m_at_0_1_mps(tmp_path):
    out = tmp_path / "back"
    s, steps = walk(out, "mpc", "position", "--speed", "-0.1", "--duration", "5")
    assert s["dcm_error_max_m"] < 0.05 and s["com_error_max_m"] < 0.02, s
    (lx, ly), (rx, ry) = final_feet_true(out)
    assert abs(0.5 * (lx + rx) + 0.5) < 0.05 and abs(0.5 * (ly + ry)) < 0.05, (lx, ly, rx, ry)
    xs = [float(r["x"]) for r in steps]
    assert all(b < a + 1e-3 for a, b in zip(xs, xs[1:]))  # each lands behind the last (the final one beside)


def test_walking_backward_faster_than_the_planner_allows_is_refused_naming_the_limit(tmp_path):
    p = subprocess.run(DCMWALK + ["walk", "--speed", "-0.3", "--duration", "2", "--out", str(tmp_path / "x")],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 2, p.stderr
    assert "scenario.speed" in p.stderr and "planner.backward_speed_max" in p.stderr, p.stderr
