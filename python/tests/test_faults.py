"""Injected faults (scenario.faults): the walk goes on or stops safely, and summary.json records what was injected,
what the controller detected, its reaction and the outcome. 2 m at 0.2 m/s, nominal realism, each fault at t = 4 s
(walking). The fault x architecture table (README, "The controller in your own loop") comes from the same runs for
all four architectures and seeds 0-1; EXPECTED below is that table's after column. By default each fault runs in one
architecture that the table says survives it (one walk, ~10 s); DCMWALK_LONG_TESTS=1 runs every cell of EXPECTED
with both seeds. The cells where some seed still falls are left out of EXPECTED (the README lists them)."""
# The table's before column (the previous session's reaction and stop) is reproduced with --set
# estimation.sensor_monitor.reaction=hold (report in the velocity architectures) --set safe_stop.gait=velocity
# --set safe_stop.ft_fault_s=0.1 (and safe_stop.enabled=false for mpc+velocity).
import json
import os
import subprocess
import sys

import pytest

DCMWALK = [sys.executable, "-m", "dcmwalk.cli"]
LONG = os.environ.get("DCMWALK_LONG_TESTS") == "1"
MP, MV, IP, IV = ("mpc", "position"), ("mpc", "velocity"), ("instantaneous", "position"), ("instantaneous", "velocity")

# name -> (scenario.faults overrides, text of summary.faults.injected)
FAULTS = {
    "qp_fails_1_tick": (["ik_fail_time=4", "ik_fail_ticks=1"], "ik_fail at 4.00 s for 1 ticks"),
    "qp_fails_5_ticks": (["ik_fail_time=4", "ik_fail_ticks=5"], "ik_fail at 4.00 s for 5 ticks"),
    "qp_fails_50_ticks": (["ik_fail_time=4", "ik_fail_ticks=50"], "ik_fail at 4.00 s for 50 ticks"),
    "ft_dropout": (["ft_time=4", "ft_duration=0.5", "ft_mode=dropout"], "ft_dropout (left) at 4.00 s"),
    "ft_stuck": (["ft_time=4", "ft_duration=0.5", "ft_mode=stuck"], "ft_stuck (left) at 4.00 s"),
    "ft_dropout_right": (["ft_time=4", "ft_duration=0.5", "ft_mode=dropout", "ft_foot=right"],
                         "ft_dropout (right) at 4.00 s"),
    "ft_stuck_right": (["ft_time=4", "ft_duration=0.5", "ft_mode=stuck", "ft_foot=right"],
                       "ft_stuck (right) at 4.00 s"),
    "encoder_spike": (["encoder_spike_time=4", "encoder_spike_joint=l_knee", "encoder_spike_rad=0.2"],
                      "encoder_spike at 4.00 s"),
    "imu_bias_step_2deg": (["imu_bias_step_time=4"], "imu_bias_step at 4.00 s of 2.00 deg"),
    "late_tick_2": (["late_tick_time=4", "late_tick_count=2"], "late_tick at 4.00 s: command held 2 ticks"),
    "late_tick": (["late_tick_time=4", "late_tick_count=3"], "late_tick at 4.00 s: command held 3 ticks"),
    # Lasting: the right F/T stuck or reading zero from 4 s on.
    "ft_stuck_right_lasting": (["ft_time=4", "ft_duration=100", "ft_mode=stuck", "ft_foot=right"],
                               "ft_stuck (right) at 4.00 s"),
    "ft_dropout_right_lasting": (["ft_time=4", "ft_duration=100", "ft_mode=dropout", "ft_foot=right"],
                                 "ft_dropout (right) at 4.00 s"),
    # Lasting on the left foot, which is in swing at 4 s (the stuck one keeps its in-the-air reading: a dropout).
    "ft_stuck_lasting": (["ft_time=4", "ft_duration=100", "ft_mode=stuck"], "ft_stuck (left) at 4.00 s"),
    "ft_dropout_lasting": (["ft_time=4", "ft_duration=100", "ft_mode=dropout"], "ft_dropout (left) at 4.00 s"),
}
WALKED, STOPPED = "walked on", "stopped safely"
FT = [n for n in FAULTS if n.startswith("ft_")]
# (architecture, fault) -> the outcome with both seeds (the README table, after; the others fall in some seed).
_ALWAYS = ["qp_fails_1_tick", "qp_fails_5_ticks", "qp_fails_50_ticks", "encoder_spike", "imu_bias_step_2deg",
           "late_tick_2"]
EXPECTED = {(a, n): WALKED for a in (MP, MV, IP, IV) for n in _ALWAYS}
EXPECTED.update({(a, "late_tick"): WALKED for a in (MP, MV, IP)})  # instantaneous+velocity seed 1 falls
# Every F/T fault stops safely (the estimate of the faulty foot's wrench, the LIP's ZMP on it alone, the "beside"
# stop) except the lasting right dropout of instantaneous+velocity, seed 1 (README).
EXPECTED.update({(a, n): STOPPED for a in (MP, MV, IP, IV) for n in FT if (a, n) != (IV, "ft_dropout_right_lasting")})
# The default run: one architecture per fault (cheap, ~10 s a walk).
DEFAULT = [(MP, "qp_fails_1_tick"), (MP, "qp_fails_5_ticks"), (MP, "qp_fails_50_ticks"), (MP, "ft_dropout"),
           (MP, "encoder_spike"), (MP, "late_tick"), (MP, "imu_bias_step_2deg"), (IP, "late_tick_2"),
           (MP, "ft_stuck_right"), (MP, "ft_stuck_right_lasting"), (IP, "ft_dropout_lasting"),
           (MV, "ft_dropout_right")]
CASES = [(a, n, 0) for a, n in DEFAULT]
if LONG:
    CASES += [(a, n, s) for (a, n) in EXPECTED for s in (0, 1) if (a, n, s) not in CASES]


def walk(out, arch, seed, sets, realism="nominal"):
    args = DCMWALK + ["walk", "--dcm-controller", arch[0], "--wholebody", arch[1], "--speed", "0.2", "--distance",
                      "2", "--realism", realism, "--seed", str(seed), "--out", str(out), "--no-figures", "--quiet"]
    for kv in sets:
        args += ["--set", kv]
    p = subprocess.run(args, capture_output=True, text=True, timeout=600)
    return p, json.load(open(out / "summary.json"))


@pytest.mark.parametrize("arch,name,seed", CASES, ids=[f"{a[0]}+{a[1]}-{n}-s{s}" for a, n, s in CASES])
def test_the_robot_walks_on_or_stops_safely_and_the_summary_records_the_fault(tmp_path, arch, name, seed):
    sets, injected = FAULTS[name]
    p, s = walk(tmp_path / name, arch, seed, ["scenario.faults." + kv for kv in sets])
    assert p.returncode == 0 and s["fell"] is False, (s.get("fall_reason"), s.get("sensor_faults"), p.stderr)
    f = s["faults"]
    assert injected in f["injected"], f
    expected = EXPECTED[(arch, name)]
    assert f["outcome"] == expected and s["safe_hold"] is False, f
    if expected == WALKED:
        assert s["safe_stop"] is False and s["distance_m"] > 1.8 and s["dcm_error_max_m"] < 0.06, s
    if not name.startswith(("ft_", "imu_")):  # no false alarm of the sensor monitor (nominal: its noise is on)
        assert s["sensor_faults"] == "", s["sensor_faults"]
    if name.startswith("imu_"):  # a foot that lands late after the tilt bias reads no load for a tick: below
        assert "faulty for 0.01 s" in s["sensor_faults"] or s["sensor_faults"] == ""  # safe_stop.ft_fault_s
    if name.startswith("qp_fails"):
        assert f["reaction"]["ik_fallback_ticks"] >= int(sets[1].split("=")[1])  # the IK's fallbacks ran
    if name.startswith("late_tick"):
        assert f["reaction"]["ticks_not_run_late"] == int(sets[1].split("=")[1])
    if name.startswith("ft_stuck_right"):  # frozen: bitwise-identical loaded readings, caught after 5 ticks
        assert "R_wrench frozen at 4.05 s" in s["sensor_faults"], s["sensor_faults"]
    if name.startswith("ft_dropout_right"):  # unloaded in contact (both feet < 70 % of the weight), 3 ticks
        assert "R_wrench unloaded in stance at 4.02 s" in s["sensor_faults"], s["sensor_faults"]
    if name.startswith("ft_"):
        assert s["sensor_faults"] == f["reaction"]["sensor_faults"]
    if expected == STOPPED:
        # Stopped 0.1 s after the detection (safe_stop.ft_fault_s), the step in progress finished, standing in double
        # support until the end of the run, servos on (no safe hold), without falling.
        foot = "R_wrench" if "right" in name else "L_wrench"
        assert s["safe_stop"] is True and s["safe_stop_reason"].startswith(foot), s
        if name.startswith("ft_stuck_right"):  # safe_stop.ft_fault_s: 0.05 s (position), 0.1 s (velocity presets)
            t_stop = 4.09 if arch[1] == "position" else 4.14
            assert s["safe_stop_reason"] == "R_wrench frozen" and s["safe_stop_time_s"] == pytest.approx(t_stop, abs=0.011)
        assert f["reaction"]["safe_stop"] is True and "safe stop at " in s["sensor_faults"]
        assert s["distance_m"] < 1.0 and s["dcm_error_max_m"] < 0.12, s
        # safe_stop.gait = beside: the feet end side by side (ground truth; the walk is along x).
        last = open(tmp_path / name / "log.csv").read().splitlines()
        row = dict(zip(last[0].split(","), last[-1].split(",")))
        assert abs(float(row["lfoot_x_true"]) - float(row["rfoot_x_true"])) < 0.01, row


def test_a_lasting_stuck_sensor_is_walked_on_blind_with_the_safe_stop_off(tmp_path):
    # The off switch: the same lasting fault, detected and reported (and held), but no stop.
    sets = ["scenario.faults." + kv for kv in FAULTS["ft_stuck_right_lasting"][0]] + ["safe_stop.enabled=false"]
    p, s = walk(tmp_path / "w", MP, 0, sets)
    assert s["safe_stop"] is False and "R_wrench frozen at 4.05 s" in s["sensor_faults"]
    assert s["faults"]["outcome"] in ("walked on", "fell")


@pytest.mark.parametrize("realism", ["ideal", "nominal"])
def test_a_walk_without_faults_reports_no_sensor_fault(tmp_path, realism):
    # The ideal profile has no sensor noise: the F/T readings of a foot in the air are exact zeros, and the frozen
    # test must not take them (or anything else) for a stuck sensor.
    p, s = walk(tmp_path / realism, MP, 0, [], realism=realism)
    assert p.returncode == 0 and s["fell"] is False
    assert s["sensor_faults"] == "" and s["safe_stop"] is False and "faults" not in s


def test_an_unknown_joint_for_the_encoder_spike_is_refused_naming_the_field(tmp_path):
    p = subprocess.run(DCMWALK + ["walk", "--out", str(tmp_path / "w"), "--quiet", "--no-figures",
                                  "--set", "scenario.faults.encoder_spike_time=1",
                                  "--set", "scenario.faults.encoder_spike_joint=no_such_joint"],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 2
    assert "scenario.faults.encoder_spike_joint" in p.stderr and "no_such_joint" in p.stderr


def test_a_fault_that_topples_the_robot_ends_the_run_as_a_clean_failure_saying_why(tmp_path):
    # The 0.5 s QP outage with the IK's previous fallback (hold the previous motion), which fell at 5.4 s.
    out = tmp_path / "w"
    p = subprocess.run(DCMWALK + ["walk", "--speed", "0.2", "--distance", "2", "--realism", "nominal", "--seed", "0",
                                  "--out", str(out), "--no-figures", "--quiet",
                                  "--set", "wholebody.fallback=hold",
                                  "--set", "scenario.faults.ik_fail_time=4", "--set", "scenario.faults.ik_fail_ticks=50"],
                       capture_output=True, text=True, timeout=600)
    s = json.load(open(out / "summary.json"))
    assert p.returncode == 1 and "Traceback" not in p.stderr
    assert s["fell"] is True and s["fall_reason"] and s["fall_time_s"] > 4.0
    assert s["faults"]["outcome"] == "fell" and "ik_fail at 4.00 s for 50 ticks" in s["faults"]["injected"]
    assert s["faults"]["reaction"]["ik_fallback_ticks"] >= 50


def test_an_imu_tilt_bias_that_steps_in_single_support_is_removed_there_from_the_stance_sole(tmp_path):
    # estimation.tilt_correction_single_share: the 2 deg roll bias steps at 4 s in right single support (3.81-4.21 s
    # in instantaneous+position, seed 1), a fifth of a second before the next double support. Cross-checked two ways
    # against ground truth late in that single support (4.15-4.21 s): the estimated tilt against the true one, and
    # the estimated CoM (the biased tilt swings it about the stance foot) against the true CoM; measured 0.24 deg and
    # 0.4 cm. With the single-support correction off (the session-8 estimator) both stay (1.26 deg, 1.7 cm) until the
    # double support, and this walk stopped safely at 0.47 m.
    sets = ["scenario.faults.imu_bias_step_time=4"]
    errors = {}
    for share in ("0.5", "0"):
        out = tmp_path / share
        p, s = walk(out, IP, 1, sets + ["estimation.tilt_correction_single_share=" + share])
        assert p.returncode == 0, p.stderr
        lines = open(out / "log.csv").read().splitlines()
        head = lines[0].split(",")
        rows = [dict(zip(head, map(float, ln.split(",")))) for ln in lines[1:]]
        ss = [r for r in rows if 4.15 <= r["t"] <= 4.21]
        assert ss and all(r["phase"] == 2 for r in ss)  # the plan still in right stance (planner Phase::RightStance)
        errors[share] = (max(abs(r["base_tilt_est_deg"] - r["base_tilt_true_deg"]) for r in ss),
                         max(abs(r["com_y_meas"] - r["com_y_true"]) for r in ss), s["faults"]["outcome"])
    tilt_on, com_on, outcome_on = errors["0.5"]
    tilt_off, com_off, _ = errors["0"]
    assert tilt_on < 0.4 and com_on < 0.008 and outcome_on == WALKED, errors
    assert tilt_off > 1.0 and com_off > 0.012, errors
