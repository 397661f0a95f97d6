"""The lateral hip strategy's slow return (wholebody.angular_momentum_dcm_lateral_return_rate; session 12,
docs/pushes.md "Session 12: the rebound after a push out over the stance foot"). After a push out over the stance
foot the strategy rolls the trunk to its joint limit; once its momentum decays the posture task brought the trunk
back at its gain (5 1/s, 2.5 rad/s from -30 deg) while the retargeted swing was landing, and the roll momentum that
return hands back threw the robot onto the landing foot's edge and then over the other foot (the rebound). With the
posture's return of the trunk and arms clipped to the rate once the strategy has acted, the same push is survived.
Checked two ways on mpc+velocity (iCub, nominal, the `dcmwalk pushes` protocol, single support, right, 8.5 N s,
which falls with the rate at 0 on all 8 seeds 0-7; with 0.5 rad/s seeds 0, 1, 2, 4 and 7 survive):
- survived with the rate and fell without it;
- the rebound itself, in ground truth: without the rate the pelvis rolls over to the other side (above +15 deg,
  measured 25.9 on seed 0) after the right swing lands short of the retarget (within 13 cm of the left foot's
  side, measured -11.0 cm), with it the pelvis stays within 10 deg on that side (measured 2.3) and the right foot
  lands wider (beyond -15 cm, measured -16.6);
- a plain walk (2 m at 0.2 m/s) never has the strategy act: log.csv byte-identical with and without the rate.
Seed 0 by default; seeds 0-1 with DCMWALK_LONG_TESTS=1."""
import filecmp
import os

import numpy as np
import pytest

from dcmwalk import pushes
from push_runs import plain_walk, single_support_push

LONG = os.environ.get("DCMWALK_LONG_TESTS") == "1"
SEEDS = [0, 1] if LONG else [0]
ARCH = "mpc+velocity"
IMPULSE_NS = 8.5
ON = ["wholebody.angular_momentum_dcm_lateral_return_rate=0.5"]
OFF = ["wholebody.angular_momentum_dcm_lateral_return_rate=0"]


def _after_the_push(log, sched):
    t0 = sched["push_time_s"]
    return (log["t"] >= t0 + 0.7) & (log["t"] <= t0 + 1.4)  # the next double support to the one after


@pytest.mark.parametrize("seed", SEEDS)
def test_a_push_out_over_the_stance_foot_is_survived_with_the_trunk_returning_slowly_and_falls_on_the_rebound_without(seed):
    on, log_on, sched = single_support_push(ARCH, "right", IMPULSE_NS / pushes.PUSH_DURATION_S, seed, ON)
    off, log_off, _ = single_support_push(ARCH, "right", IMPULSE_NS / pushes.PUSH_DURATION_S, seed, OFF)
    assert not on["fell"], on.get("fall_reason")
    assert off["fell"]
    m_on, m_off = _after_the_push(log_on, sched), _after_the_push(log_off, sched)
    if seed == 0:  # the rebound, measured on seed 0 (docstring)
        assert np.max(log_off["base_roll_true_deg"][m_off]) > 15.0
        assert np.max(log_on["base_roll_true_deg"][m_on]) < 10.0
        assert np.min(log_on["rfoot_y_true"][m_on]) < -0.15
        assert np.min(log_off["rfoot_y_true"][m_off]) > -0.13


def test_a_plain_walk_never_has_the_return_clipped(tmp_path):
    s_on, log_on = plain_walk(tmp_path / "on", ARCH, ON)
    s_off, log_off = plain_walk(tmp_path / "off", ARCH, OFF)
    assert not s_on["fell"] and not s_off["fell"]
    assert filecmp.cmp(log_on, log_off, shallow=False)
