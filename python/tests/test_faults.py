"""Injected faults (scenario.faults): the walk goes on, and summary.json records what was injected, the
controller's reaction and the outcome. mpc+position, 2 m at 0.2 m/s, nominal realism, each fault at t = 4 s
(walking). The fault x architecture table (README, "The controller in your own loop") comes from the same runs
for all four architectures. The faults that toppled every architecture before their reactions existed (a 0.5 s QP
outage: the IK's least-squares fallback; a 2 deg IMU tilt bias: the estimator's tilt correction) are asserted in
one architecture by default and in the others with DCMWALK_LONG_TESTS=1 (where the table says they walk on). A
right F/T sensor stuck under load (stance at 4 s) topples all four architectures: not asserted."""
import json
import os
import subprocess
import sys

import pytest

DCMWALK = [sys.executable, "-m", "dcmwalk.cli"]

FAULTS = [
    ("qp_fails_1_tick", ["ik_fail_time=4", "ik_fail_ticks=1"], "ik_fail at 4.00 s for 1 ticks"),
    ("qp_fails_5_ticks", ["ik_fail_time=4", "ik_fail_ticks=5"], "ik_fail at 4.00 s for 5 ticks"),
    ("ft_dropout", ["ft_time=4", "ft_duration=0.5", "ft_mode=dropout"], "ft_dropout (left) at 4.00 s"),
    ("ft_stuck", ["ft_time=4", "ft_duration=0.5", "ft_mode=stuck"], "ft_stuck (left) at 4.00 s"),
    ("encoder_spike", ["encoder_spike_time=4", "encoder_spike_joint=l_knee", "encoder_spike_rad=0.2"],
     "encoder_spike at 4.00 s"),
    ("late_tick", ["late_tick_time=4", "late_tick_count=3"], "late_tick at 4.00 s: command held 3 ticks"),
]
# Survived since the reactions of this session (see the module docstring), each by default in one architecture
# that the table says walks through it.
NEW_FAULTS = {
    "qp_fails_50_ticks": (("mpc", "position"), ["ik_fail_time=4", "ik_fail_ticks=50"], "ik_fail at 4.00 s for 50 ticks"),
    "imu_bias_step_2deg": (("mpc", "velocity"), ["imu_bias_step_time=4"], "imu_bias_step at 4.00 s of 2.00 deg"),
}
LONG = os.environ.get("DCMWALK_LONG_TESTS") == "1"
# DCMWALK_LONG_TESTS=1: the other architectures, for the faults the table says they walk through.
LONG_CASES = {
    ("mpc", "velocity"): ["qp_fails_1_tick", "qp_fails_5_ticks", "qp_fails_50_ticks", "ft_dropout", "ft_stuck",
                          "encoder_spike", "late_tick"],
    ("instantaneous", "position"): ["qp_fails_1_tick", "qp_fails_5_ticks", "qp_fails_50_ticks", "encoder_spike",
                                    "imu_bias_step_2deg"],
    ("instantaneous", "velocity"): ["qp_fails_1_tick", "qp_fails_5_ticks", "qp_fails_50_ticks", "ft_dropout",
                                    "ft_stuck", "encoder_spike", "imu_bias_step_2deg"],
}
ALL = {f[0]: f for f in FAULTS}
ALL.update({k: (k, v[1], v[2]) for k, v in NEW_FAULTS.items()})
CASES = [("mpc", "position", *f) for f in FAULTS] + [(*v[0], k, v[1], v[2]) for k, v in NEW_FAULTS.items()]
if LONG:
    CASES += [(d, w, *ALL[n]) for (d, w), names in LONG_CASES.items() for n in names if (d, w, n) not in
              {(c[0], c[1], c[2]) for c in CASES}]


@pytest.mark.parametrize("dcm,wb,name,sets,injected", CASES, ids=[f"{c[0]}+{c[1]}-{c[2]}" for c in CASES])
def test_the_walk_goes_on_through_the_fault_and_the_summary_records_it(tmp_path, dcm, wb, name, sets, injected):
    out = tmp_path / name
    args = DCMWALK + ["walk", "--dcm-controller", dcm, "--wholebody", wb, "--speed", "0.2",
                      "--distance", "2", "--realism", "nominal", "--seed", "0", "--out", str(out), "--no-figures",
                      "--quiet"]
    for kv in sets:
        args += ["--set", "scenario.faults." + kv]
    p = subprocess.run(args, capture_output=True, text=True, timeout=600)
    s = json.load(open(out / "summary.json"))
    assert p.returncode == 0 and s["fell"] is False, (s.get("fall_reason"), p.stderr)
    f = s["faults"]
    assert injected in f["injected"], f
    assert f["outcome"] == "walked on" and s["safe_hold"] is False
    assert s["distance_m"] > 1.8 and s["dcm_error_max_m"] < 0.05, s
    if name.startswith("qp_fails"):
        assert f["reaction"]["ik_fallback_ticks"] >= int(sets[1].split("=")[1])  # the IK's fallbacks ran
    if name == "late_tick":
        assert f["reaction"]["ticks_not_run_late"] == 3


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
