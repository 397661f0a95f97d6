"""Injected faults (scenario.faults): the walk goes on, and summary.json records what was injected, the
controller's reaction and the outcome. mpc+position, 2 m at 0.2 m/s, nominal realism, each fault at t = 4 s
(walking). The fault x architecture table (README, "The controller in your own loop") comes from the same runs
for all four architectures; the faults that topple the robot there (a 0.5 s QP outage, a 2 deg IMU bias step)
are not asserted here."""
import json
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


@pytest.mark.parametrize("name,sets,injected", FAULTS, ids=[f[0] for f in FAULTS])
def test_the_walk_goes_on_through_the_fault_and_the_summary_records_it(tmp_path, name, sets, injected):
    out = tmp_path / name
    args = DCMWALK + ["walk", "--dcm-controller", "mpc", "--wholebody", "position", "--speed", "0.2",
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
