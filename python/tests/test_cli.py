"""The `dcmwalk` command as a user runs it: outputs, exit statuses and error messages."""
import csv
import json
import os
import subprocess
import sys

import pytest

DCMWALK = [sys.executable, "-m", "dcmwalk.cli"]


def run(*args, check=None):
    p = subprocess.run(DCMWALK + list(args), capture_output=True, text=True, timeout=600)
    if check is not None:
        assert p.returncode == check, f"exit {p.returncode}\nstdout:\n{p.stdout}\nstderr:\n{p.stderr}"
    return p


def test_help_explains_every_command():
    p = run("--help", check=0)
    for cmd in ("config", "plan", "sim", "walk", "bench", "benchmark"):
        assert cmd in p.stdout


def test_config_dump_lists_every_section_with_units_and_ranges():
    p = run("config", "--dump", check=0)
    for section in ("planner:", "dcm_controller:", "zmp_com:", "wholebody:", "sim:", "scenario:"):
        assert section in p.stdout
    assert "step_length_max: 0.2" in p.stdout and "[m]" in p.stdout and "(> 0)" in p.stdout


def test_config_dump_reads_back_as_a_valid_config(tmp_path):
    dump = run("config", "--dump", check=0).stdout
    f = tmp_path / "c.yaml"
    f.write_text(dump)
    run("config", "--config", str(f), check=0)


def test_out_of_range_field_is_refused_with_field_range_and_value():
    p = run("config", "--set", "planner.step_length_max=-0.1", check=2)
    assert "planner.step_length_max: expected in (0, 1) m, got -0.1" in p.stderr


def test_unknown_field_and_unknown_robot_are_refused():
    p = run("config", "--set", "planner.step_lenght_max=0.1", check=2)
    assert "planner.step_lenght_max: unknown field" in p.stderr
    p = run("config", "--set", "robot=nosuchrobot", check=2)
    assert "unknown robot 'nosuchrobot'" in p.stderr


def test_nan_goal_is_refused(tmp_path):
    p = run("plan", "--goal", "nan", "0", "0", "--out", str(tmp_path), check=2)
    assert "goal" in p.stderr


def test_incompatible_step_durations_are_refused(tmp_path):
    p = run("plan", "--speed", "0.2", "--duration", "5", "--out", str(tmp_path),
            "--set", "planner.step_duration_min=0.9", "--set", "planner.step_duration_max=0.7", check=2)
    assert "step_duration" in p.stderr


def test_plan_writes_footsteps_trajectory_and_figure(tmp_path):
    run("plan", "--goal", "1.0", "0", "0", "--out", str(tmp_path), check=0)
    with open(tmp_path / "footsteps.csv") as f:
        rows = list(csv.DictReader(f))
    assert rows and set(rows[0]) == {"foot", "x", "y", "yaw", "t_touchdown"}
    assert {r["foot"] for r in rows} <= {"left", "right"}
    with open(tmp_path / "trajectory.csv") as f:
        header = f.readline().strip().split(",")
    assert header == ["t", "dcm_x", "dcm_y", "zmp_x", "zmp_y", "com_x", "com_y", "com_z", "lfoot_x", "lfoot_y",
                      "lfoot_z", "rfoot_x", "rfoot_y", "rfoot_z"]
    assert (tmp_path / "plan.png").stat().st_size > 10000


def test_unreachable_speed_is_refused_before_anything_runs(tmp_path):
    p = run("walk", "--speed", "5.0", "--distance", "2", "--out", str(tmp_path / "w"), check=2)
    assert "speed" in p.stderr
    assert not (tmp_path / "w" / "log.csv").exists()


def test_sim_stand_writes_log_and_summary(tmp_path):
    run("sim", "--stand", "2", "--out", str(tmp_path), check=0)
    s = json.load(open(tmp_path / "summary.json"))
    assert s["fell"] is False and s["duration_s"] == pytest.approx(2.0, abs=0.02)
    assert s["real_time_factor"] > 1
    assert os.path.getsize(tmp_path / "log.csv") > 1000
