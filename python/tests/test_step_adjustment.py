"""Step adjustment (step_adjustment.enabled, src/dcmwalk/simplified/step_adapter.hpp) in closed loop: a lateral push
to the left (0.2 s on the chest) early in a single support while walking at 0.2 m/s, nominal realism, at the phase
time `dcmwalk pushes` uses. The two architectures whose presets turn the adjustment on survive it, and fall with
`step_adjustment.enabled=false` (the same build, the switch alone): mpc+velocity 6 N s, mpc+position 4 N s
(`dcmwalk pushes --phase single_support --seeds 2 --tol 5`, left: 2 N s off, 4 N s on). mpc+velocity runs with its
angular momentum task on the pitch axis alone (`wholebody.angular_momentum_axes=[0,1,0]`, its preset before session
6): with the roll axis too (iCub's robot file now) it survives 6, 7 and 7.5 N s to the left without step
adjustment and falls at 8 N s with it (seeds 0 and 1, `dcmwalk walk` with this protocol), so no impulse tells the
switch apart there. mpc+position runs without its pitch angular momentum task (`wholebody.angular_momentum_weight=0`,
its preset before session 7): with it, it survives 4 N s to the left without step adjustment too (seed 0). Seed 0 by
default, seeds
0-1 with DCMWALK_LONG_TESTS=1. The instantaneous architectures do not gain from it (docs/pushes.md), so they are
not asserted."""
import os

import pytest

from dcmwalk import pushes
from push_runs import single_support_push

SEEDS = [0, 1] if os.environ.get("DCMWALK_LONG_TESTS") == "1" else [0]


def _push_run(arch, force, seed, extra):
    return single_support_push(arch, "left", force, seed, extra)[0]


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("arch, impulse_ns", [("mpc+velocity", 6.0), ("mpc+position", 4.0)])
def test_a_lateral_push_in_single_support_is_survived_with_step_adjustment_and_falls_without(arch, impulse_ns, seed):
    force = impulse_ns / pushes.PUSH_DURATION_S
    extra = (["wholebody.angular_momentum_axes=[0,1,0]"] if arch == "mpc+velocity"
             else ["wholebody.angular_momentum_weight=0"])
    extra += ["zmp_com.command_offset_max=0"]  # with the CoM command bound (session 7) both survive without steps
    on = _push_run(arch, force, seed, extra)
    off = _push_run(arch, force, seed, extra + ["step_adjustment.enabled=false"])
    assert not on["fell"], on.get("fall_reason")
    assert off["fell"]


@pytest.mark.parametrize("seed", SEEDS)
def test_the_level_landing_puts_the_landing_foot_on_the_floor_after_a_6_Ns_push_towards_the_swing_foot(seed):
    """step_adjustment.level_landing (controller/level_landing.hpp, on by default): mpc+position, 6 N s to the left
    in single support, today's defaults. The stance foot rolls on its edge under the push; without the level landing
    the next landing foot is placed for the rolled stance foot and hovers above the floor through the early double
    support (docs/pushes.md, session 6). Checked two ways in the first 0.02-0.16 s after the planned touchdown: the
    landing sole's true height (ground truth) and the plant's contact flag. Measured (session 9, seeds 0 / 1, one
    build): with it 1.0 / 1.0 mm at most and in contact on 67 % of those ticks; without it 4.1 / 3.7 mm and 13 / 20 %
    (4 and 8 N s alike: 0.6-1.6 mm, 47-100 % against 3.1-4.6 mm, 0-33 %). Until session 8 the hover also decided
    survival (the robot fell without the level landing); with session 8's step adjustment and step timing it walks
    on either way at 4-8 N s, so survival no longer tells the switch apart."""
    import numpy as np
    force = 6.0 / pushes.PUSH_DURATION_S
    seen = {}
    for ll in (True, False):
        s, log, sched = single_support_push("mpc+position", "left", force, seed,
                                            [f"step_adjustment.level_landing={str(ll).lower()}"])
        t = log["t"]
        k = np.where((t > sched["push_time_s"]) & (log["lfoot_z_des"] < 1e-4))[0][0]  # the planned touchdown
        early = (t >= t[k] + 0.02) & (t <= t[k] + 0.16)
        seen[ll] = (s["fell"], 1000.0 * np.max(log["lfoot_z_true"][early]), np.mean(log["contact_left"][early] > 0.5))
    assert not seen[True][0]
    assert seen[True][1] < 2.0 and seen[True][2] > 0.4, seen  # [mm], share of ticks in contact
    assert seen[False][1] > 3.0 and seen[False][2] < 0.35, seen


def test_with_the_gyro_filtered_like_the_joints_a_plain_walk_adjusts_no_step_on_instantaneous_velocity(tmp_path):
    """The parameter-robustness grid's CoM height 0.52 m, seed 0 (2 m at 0.2 m/s, nominal; docs/pushes.md session 9),
    with iCub's instantaneous+velocity defaults (outward-only step adjustment on). The joint velocities are low-passed
    at 7 Hz; with the raw gyro beside them (estimation.joint_velocity_cutoff_gyro=false) the pelvis rocking at each
    lift-off puts the estimated DCM centimetres off the true one on single ticks, the adapter takes that for a push
    towards the swing foot, steps out and the robot falls; with the gyro through the same filter (the default) no
    step is adjusted and it walks. Checked two ways: the summary (falls, step adjustments), and the log's estimated
    DCM against the ground truth's (com_*_true and its central difference): its CoM-velocity part stays within 1.5
    cm with the filter and is off by more than 4 cm without it."""
    import json
    import subprocess
    import sys

    import numpy as np
    out = {}
    for gyro in ("true", "false"):
        run = tmp_path / gyro
        p = subprocess.run([sys.executable, "-m", "dcmwalk.cli", "walk", "--dcm-controller", "instantaneous",
                            "--wholebody", "velocity", "--speed", "0.2", "--distance", "2", "--seed", "0",
                            "--no-figures", "--quiet", "--out", str(run), "--set", "planner.com_height=0.52",
                            "--set", f"estimation.joint_velocity_cutoff_gyro={gyro}"],
                           capture_output=True, text=True, timeout=600)
        assert p.returncode in (0, 1), p.stderr
        s = json.loads((run / "summary.json").read_text())
        d = np.genfromtxt(run / "log.csv", delimiter=",", names=True)
        omega = np.sqrt(9.81 / 0.52)
        w = (d["walking"] > 0)[1:-1]
        err = 0.0
        for ax in "xy":
            v_true = (d[f"com_{ax}_true"][2:] - d[f"com_{ax}_true"][:-2]) / (d["t"][2:] - d["t"][:-2])
            est = (d[f"dcm_{ax}_meas"] - d[f"com_{ax}_meas"])[1:-1]
            err = max(err, np.abs(est - v_true / omega)[w].max())
        out[gyro] = (s["fell"], s["step_adjustments"], err)
    assert out["true"][:2] == (False, 0) and out["true"][2] < 0.015, out
    assert out["false"][0] and out["false"][1] > 0 and out["false"][2] > 0.04, out
