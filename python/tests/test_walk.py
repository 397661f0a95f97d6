"""Closed-loop runs as a user sees them: falls and interrupts keep the log, the figures and the summary."""
import json
import os
import signal
import subprocess
import sys
import time

DCMWALK = [sys.executable, "-m", "dcmwalk.cli"]


def test_a_fall_ends_the_run_with_status_1_and_keeps_log_figures_and_summary(tmp_path):
    out = tmp_path / "fall"
    # A 400 N shove on the standing robot's torso knocks it over (the plant's fall detection reports it).
    p = subprocess.run(DCMWALK + ["walk", "--speed", "0.2", "--distance", "1", "--out", str(out),
                                  "--set", "scenario.push_time=0.5", "--set", "scenario.push_force=[0,400,0]",
                                  "--set", "scenario.push_duration=0.2", "--quiet"],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 1, p.stderr
    s = json.load(open(out / "summary.json"))
    assert s["fell"] is True and s["fall_reason"] and 0.5 < s["fall_time_s"] < 3.0
    assert (out / "log.csv").stat().st_size > 1000
    for fig in ("dcm.png", "zmp.png", "com.png", "left_foot.png", "topview.png", "report.md"):
        assert (out / fig).exists(), fig


def test_ctrl_c_keeps_the_log_and_summary_and_exits_130(tmp_path):
    # Deterministic: the signal is sent once the walk reports progress (its first progress line, printed when the
    # closed loop runs), on a walk of 30 m at 0.1 m/s (300 s simulated, far more than the wall time it takes the
    # loop to notice the signal at its next tick), so the walk cannot finish first.
    out = tmp_path / "int"
    from test_signals import sigint_as_in_a_terminal  # a background test run inherits SIGINT ignored
    proc = subprocess.Popen(DCMWALK + ["walk", "--speed", "0.1", "--distance", "30", "--out", str(out),
                                       "--no-figures"], stdout=subprocess.PIPE, stderr=subprocess.PIPE, text=True,
                            preexec_fn=sigint_as_in_a_terminal)
    seen = []
    for line in proc.stderr:  # blocks until the run prints; EOF if it exits first
        seen.append(line)
        if line.startswith("[walk]"):
            break
    assert seen and seen[-1].startswith("[walk]"), "".join(seen)
    time.sleep(0.5)  # some ticks into the loop (300 s simulated take far longer than that)
    proc.send_signal(signal.SIGINT)
    _, err = proc.communicate(timeout=120)
    assert proc.returncode == 130, "".join(seen) + err
    s = json.load(open(out / "summary.json"))
    assert s["interrupted"] is True
    with open(out / "log.csv") as f:
        rows = f.read().strip().splitlines()
    assert len(rows) > 10


def test_standing_in_closed_loop_holds_the_dcm_within_a_centimetre(tmp_path):
    # The full stack (estimation, layer 2, layer 3, plant) balancing the robot, velocity-controlled variant.
    for dcm in ("mpc", "instantaneous"):
        out = tmp_path / dcm
        subprocess.run(DCMWALK + ["walk", "--dcm-controller", dcm, "--wholebody", "velocity", "--goal", "0", "0", "0",
                                  "--out", str(out), "--no-figures", "--quiet",
                                  "--set", "scenario.stand_before=3"], check=True, timeout=600)
        s = json.load(open(out / "summary.json"))
        assert s["fell"] is False and s["n_steps"] == 0
        assert s["dcm_error_max_m"] < 0.01 and s["com_error_max_m"] < 0.01, s


import pytest  # noqa: E402

ARCHS = [("mpc", "velocity"), ("mpc", "position"), ("instantaneous", "velocity"), ("instantaneous", "position")]


def _walk(tmp_path, name, *args):
    out = tmp_path / name
    p = subprocess.run(DCMWALK + ["walk", "--out", str(out), "--no-figures", "--quiet"] + list(args),
                       capture_output=True, text=True, timeout=900)
    s = json.load(open(out / "summary.json"))
    return p.returncode, s


@pytest.mark.parametrize("dcm,wb", ARCHS)
def test_six_steps_at_0_2_mps_under_nominal_realism_within_the_papers_error_bounds(tmp_path, dcm, wb):
    # The paper's bounds (Sec. IV-A): DCM error below 5 cm and CoM error below 2 cm, at every tick.
    rc, s = _walk(tmp_path, f"{dcm}-{wb}", "--dcm-controller", dcm, "--wholebody", wb, "--speed", "0.2",
                  "--distance", "0.65", "--realism", "nominal", "--seed", "0")
    assert rc == 0 and s["fell"] is False, s.get("fall_reason")
    assert s["n_steps"] >= 6
    assert s["dcm_error_max_m"] < 0.05 and s["com_error_max_m"] < 0.02, s
    # The same bounds hold against the simulator's ground truth (world frame) on this short walk; on 10 m walks
    # they did not with estimation.anchor = planned (the true robot drifted from the plan by 3-19 cm: see
    # docs/history.md, "Closed-loop walking"); test_drift.py checks them with the re-anchoring (DCMWALK_LONG_TESTS=1).
    assert s["dcm_error_true_max_m"] < 0.05 and s["com_error_true_max_m"] < 0.02, s
    assert s["foot_placement_error_true_max_m"] < 0.02, s
    assert s["distance_m"] > 0.55


@pytest.mark.parametrize("dcm,wb", ARCHS)
def test_arc_of_radius_1_5_m_through_90_degrees_ends_at_rest(tmp_path, dcm, wb):
    # 0.2 m/s with a yaw rate of 0.2 / 1.5 rad/s for a quarter circle.
    yaw_rate_deg = 0.2 / 1.5 * 180 / 3.141592653589793
    rc, s = _walk(tmp_path, f"arc-{dcm}-{wb}", "--dcm-controller", dcm, "--wholebody", wb, "--speed", "0.2",
                  "--yaw-rate", f"{yaw_rate_deg:.4f}", "--distance", f"{1.5 * 3.141592653589793 / 2:.4f}")
    assert rc == 0 and s["fell"] is False, s.get("fall_reason")
    assert s["dcm_error_max_m"] < 0.05 and s["com_error_max_m"] < 0.02, s
    with open(tmp_path / f"arc-{dcm}-{wb}" / "log.csv") as f:
        header = f.readline().strip().split(",")
        last = f.readlines()[-1].strip().split(",")
    row = dict(zip(header, map(float, last)))
    # At rest at the end: the measured DCM on the planned one within 1 cm.
    assert abs(row["dcm_x_meas"] - row["dcm_x_des"]) < 0.01 and abs(row["dcm_y_meas"] - row["dcm_y_des"]) < 0.01


def test_a_new_command_is_merged_while_walking_by_replanning(tmp_path):
    # 0.1 m/s for 1 m, then at 5 s a new command, 0.2 m/s for 5 s: merged at the next double support.
    rc, s = _walk(tmp_path, "change", "--speed", "0.1", "--distance", "1.0", "--realism", "nominal",
                  "--set", "scenario.change_time=5", "--set", "scenario.change_speed=0.2",
                  "--set", "scenario.change_duration=5")
    assert rc == 0 and s["fell"] is False and s["replanned"] is True, s.get("fall_reason")
    assert s["dcm_error_max_m"] < 0.05 and s["com_error_max_m"] < 0.02
    assert 1.2 < s["distance_m"] < 1.7  # about 0.4 m in the first 5 s, then 1.0 m
