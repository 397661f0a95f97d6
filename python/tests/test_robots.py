"""Robot files through the command line: `dcmwalk robots`, `dcmwalk robot check`, `--robot`, and PAL Talos walking."""
import json
import os
import subprocess
import sys

import pytest

from dcmwalk import _core

DCMWALK = [sys.executable, "-m", "dcmwalk.cli"]
ROBOTS = _core.bundled_robots()


def _run(*args, timeout=600):
    return subprocess.run(DCMWALK + list(args), capture_output=True, text=True, timeout=timeout)


def test_robots_lists_every_bundled_robot_file():
    p = _run("robots")
    assert p.returncode == 0, p.stderr
    assert "icub_v2_5" in ROBOTS and "talos" in ROBOTS
    for name in ROBOTS:
        assert name in p.stdout


@pytest.mark.parametrize("robot", ROBOTS)
def test_every_bundled_robot_has_the_same_mass_and_com_in_pinocchio_and_mujoco_and_stands(robot):
    p = _run("robot", "check", robot, "--json", "--stand", "5")
    assert p.returncode == 0, p.stdout + p.stderr
    r = json.loads(p.stdout)
    assert r["mass_rel_diff"] < 1e-6, r
    assert r["com_diff_m"] < 1e-6 and r["sole_diff_m"] < 1e-6, r
    assert r["stand"]["fell"] is False and r["stand"]["duration_s"] == pytest.approx(5.0)
    assert r["stand"]["base_drift_m"] < 0.01, r["stand"]
    assert len(r["joints"]) >= 12


def test_robot_check_prints_masses_joints_feet_and_the_stand():
    p = _run("robot", "check", "talos", "--stand", "1")
    assert p.returncode == 0, p.stdout + p.stderr
    for text in ("Pinocchio 90.272192 kg, MuJoCo 90.272192 kg", "leg_left_4_joint", "0.220 x 0.130 m", "stood 1.0 s"):
        assert text in p.stdout, p.stdout


def test_a_robot_file_lacking_a_field_exits_2_naming_it(tmp_path):
    src = open(os.path.join(os.environ["DCMWALK_DATA_DIR"], "robots", "talos.yaml")).read()
    bad = tmp_path / "talos_no_feet.yaml"
    bad.write_text("\n".join(ln for ln in src.splitlines() if not ln.startswith("foot_width:")))
    p = _run("robot", "check", str(bad), "--stand", "0")
    assert p.returncode == 2
    assert "robot.foot_width" in p.stderr and str(bad) in p.stderr, p.stderr
    # The same file through --robot on another command.
    p = _run("plan", "--robot", str(bad), "--out", str(tmp_path / "plan"))
    assert p.returncode == 2 and "robot.foot_width" in p.stderr, p.stderr


def test_robot_option_selects_the_robot_files_gait_below_the_users_config(tmp_path):
    # talos.yaml sets planner.com_height 0.877 (iCub 0.53); --set still wins over it.
    p = _run("config", "--robot", "talos")
    assert p.returncode == 0, p.stderr
    assert "com_height: 0.877" in p.stdout
    p = _run("config", "--robot", os.path.join(os.environ["DCMWALK_DATA_DIR"], "robots", "talos.yaml"),
             "--set", "planner.com_height=0.85")
    assert p.returncode == 0, p.stderr
    assert "com_height: 0.85" in p.stdout


def _walk(tmp_path, name, *args):
    out = tmp_path / name
    p = _run("walk", "--robot", "talos", "--out", str(out), "--no-figures", "--quiet", *args, timeout=900)
    assert os.path.exists(out / "summary.json"), p.stderr
    return p.returncode, json.load(open(out / "summary.json"))


def test_talos_walks_six_steps_at_0_2_mps_under_nominal_within_the_papers_bounds(tmp_path):
    # The bounds of the paper (Sec. IV-A): DCM 5 cm, CoM 2 cm, in the estimator's frame (the controller's own).
    rc, s = _walk(tmp_path, "six", "--dcm-controller", "mpc", "--wholebody", "position", "--speed", "0.2",
                  "--distance", "1.0", "--realism", "nominal", "--seed", "0")
    assert rc == 0 and s["fell"] is False, s.get("fall_reason")
    assert s["n_steps"] >= 6, s["n_steps"]
    assert s["dcm_error_max_m"] < 0.05 and s["com_error_max_m"] < 0.02, s
    # And in ground truth (measured, seed 0: true DCM 2.1 cm, true CoM 1.1 cm, feet land within 1.2 cm).
    assert s["dcm_error_true_max_m"] < 0.05 and s["com_error_true_max_m"] < 0.02, s
    assert s["foot_placement_error_true_max_m"] < 0.02, s
    assert s["distance_m"] > 0.9


ARCHS = [("mpc", "position")]
if os.environ.get("DCMWALK_LONG_TESTS") == "1":
    ARCHS += [("mpc", "velocity"), ("instantaneous", "position"), ("instantaneous", "velocity")]


@pytest.mark.parametrize("dcm,wb", ARCHS)
def test_talos_walks_a_quarter_arc_of_radius_1_5_m_within_the_papers_bounds(tmp_path, dcm, wb):
    yaw_rate_deg = 0.2 / 1.5 * 180 / 3.141592653589793
    rc, s = _walk(tmp_path, f"arc-{dcm}-{wb}", "--dcm-controller", dcm, "--wholebody", wb, "--speed", "0.2",
                  "--yaw-rate", f"{yaw_rate_deg:.4f}", "--distance", f"{1.5 * 3.141592653589793 / 2:.4f}",
                  "--realism", "nominal", "--seed", "0")
    assert rc == 0 and s["fell"] is False, s.get("fall_reason")
    assert s["dcm_error_max_m"] < 0.05 and s["com_error_max_m"] < 0.02, s
