"""The centroidal angular momentum task on the pitch axis in the position-controlled architectures (iCub's robot
file, `architectures.mpc_position` / `instantaneous_position`, session 7): a forward push of 6 N s early in a single
support while walking at 0.2 m/s (`dcmwalk pushes` protocol: 0.2 s on the chest 20 ms after the lift-off, the right
foot in stance, nominal realism) is survived with the task and falls with `wholebody.angular_momentum_weight=0` (the
same build, the switch alone). The mechanism is checked as well, on the same runs: without the task the stance foot
pitches onto its toe (ground truth, `rfoot_pitch_true_deg` of log.csv: 3.9-4.1 deg measured) before the touchdown,
with it it stays within 1 deg of flat (0.6-0.7 deg measured). Measured with `dcmwalk pushes --phase single_support
--direction forward --seeds 2`: mpc+position 4.0 -> 9.0 N s, instantaneous+position 3.5 -> 8.0 (docs/pushes.md).
mpc+position, seed 0 by default; both architectures and seeds 0-1 with DCMWALK_LONG_TESTS=1. The hip strategy of
instantaneous+position (wholebody.angular_momentum_dcm_gain) likewise at 9 N s."""
import os

import numpy as np
import pytest

from dcmwalk import pushes
from push_runs import single_support_push

LONG = os.environ.get("DCMWALK_LONG_TESTS") == "1"
SEEDS = [0, 1] if LONG else [0]
ARCHS = ["mpc+position", "instantaneous+position"] if LONG else ["mpc+position"]
IMPULSE_NS = 6.0


def _forward_push(arch, seed, extra, impulse_ns=IMPULSE_NS):
    """(summary, largest true pitch of the right (stance) foot [deg] from the push start to the planned touchdown)."""
    s, log, sched = single_support_push(arch, "forward", impulse_ns / pushes.PUSH_DURATION_S, seed, extra)
    t0 = sched["push_time_s"]
    t1 = t0 - pushes.PHASE_MARGIN_S + 0.38  # the planned touchdown: single support 0.42 s minus the 0.04 s margin
    m = (log["t"] >= t0) & (log["t"] <= t1)
    return s, float(np.max(log["rfoot_pitch_true_deg"][m]))


@pytest.mark.parametrize("seed", SEEDS)
@pytest.mark.parametrize("arch", ARCHS)
def test_a_forward_push_in_single_support_is_survived_with_the_pitch_momentum_task_and_falls_without(arch, seed):
    # Both runs without the CoM command bound (zmp_com.command_offset_max, session 7): it also keeps the stance foot
    # from pitching onto its toe, and with it this push is survived without the task too; the task alone is checked.
    bound_off = ["zmp_com.command_offset_max=0"]
    on, pitch_on = _forward_push(arch, seed, bound_off)
    off, pitch_off = _forward_push(arch, seed, bound_off + ["wholebody.angular_momentum_weight=0"])
    assert not on["fell"], on.get("fall_reason")
    assert off["fell"]
    assert pitch_on < 1.0
    assert pitch_off > 2.0


@pytest.mark.parametrize("seed", SEEDS)
def test_a_9_Ns_forward_push_is_survived_by_instantaneous_position_with_the_hip_strategy_and_falls_without(seed):
    """wholebody.angular_momentum_dcm_gain (qp_ik.hpp's hip strategy, 3 in iCub's instantaneous+position): 9 N s
    forward in single support; without it (0) the robot falls (seeds 0-1), with it it survives; the stance foot
    pitches less with it (measured 2.7 against 4.3 deg at 9 N s, seed 0)."""
    bound_off = ["zmp_com.command_offset_max=0"]  # with the CoM command bound (session 7) it survives without it too
    on, pitch_on = _forward_push("instantaneous+position", seed, bound_off, 9.0)
    off, pitch_off = _forward_push("instantaneous+position", seed,
                                   bound_off + ["wholebody.angular_momentum_dcm_gain=0"], 9.0)
    assert not on["fell"], on.get("fall_reason")
    assert off["fell"]
    assert pitch_on < pitch_off
