"""The lateral hip strategy (wholebody.angular_momentum_dcm_lateral_gain, wholebody/qp_ik.hpp, session 8; switched on
here at the gains iCub's robot file gives instantaneous+position, where since session 9 it acts while walking only at
the stance edge with a torso factor, see its `architectures.instantaneous_position` comment and
test_lateral_hip_edge.py): a push out over the stance foot of 6.5 N s early in a single
support while walking at 0.2 m/s (`dcmwalk pushes` protocol: 0.2 s on the chest 20 ms after the left foot's
lift-off, the right foot in stance, nominal realism) is survived by instantaneous+position with the strategy and
falls with the gain at 0 (the same build, the switch alone). The mechanism on the same runs: with it the trunk leans
into the push, the torso roll joint going negative (about world +x: the roll momentum k_x > 0 that accelerates the
CoM back to +y) by more than 10 deg before the touchdown (measured 30 deg, its limit); without it the torso roll
stays within 2 deg (1.2 deg measured). Measured with `dcmwalk pushes --phase single_support --direction right
--seeds 2`: 5.0 -> 7.0 N s (docs/pushes.md). mpc+position runs the strategy while standing only
(angular_momentum_dcm_phases), so it is not checked here. Seed 0 by default; seeds 0-1 with DCMWALK_LONG_TESTS=1."""
import os

import numpy as np
import pytest

from dcmwalk import pushes
from push_runs import single_support_push

LONG = os.environ.get("DCMWALK_LONG_TESTS") == "1"
SEEDS = [0, 1] if LONG else [0]
ARCH = "instantaneous+position"
IMPULSE_NS = 6.5


def _right_push(arch, seed, extra):
    """(summary, most negative torso roll joint angle [deg] from the push start to the planned touchdown)."""
    s, log, sched = single_support_push(arch, "right", IMPULSE_NS / pushes.PUSH_DURATION_S, seed, extra)
    t0 = sched["push_time_s"]
    t1 = t0 - pushes.PHASE_MARGIN_S + 0.42  # the planned touchdown: single support 0.42 s after the lift-off
    m = (log["t"] >= t0) & (log["t"] <= t1)
    return s, float(np.degrees(np.min(log["s_torso_roll_meas"][m]))), float(
        np.degrees(np.max(np.abs(log["s_torso_roll_meas"][m]))))


@pytest.mark.parametrize("seed", SEEDS)
def test_a_push_out_over_the_stance_foot_is_survived_with_the_lateral_hip_strategy_and_falls_without(seed):
    # The gains of the robot file's instantaneous_position section, set here so that the premise is this switch's.
    on, roll_on, _ = _right_push(ARCH, seed, ["wholebody.angular_momentum_dcm_lateral_gain=3",
                                              "wholebody.angular_momentum_dcm_lateral_weight=4"])
    off, _, roll_off_abs = _right_push(ARCH, seed, ["wholebody.angular_momentum_dcm_lateral_gain=0"])
    assert not on["fell"], on.get("fall_reason")
    assert off["fell"]
    assert roll_on < -10.0  # the trunk leans into the push
    assert roll_off_abs < 2.0
