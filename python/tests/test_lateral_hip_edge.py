"""The lateral hip strategy gated on the stance edge while walking (wholebody.angular_momentum_dcm_lateral_walking =
edge, with angular_momentum_dcm_lateral_torso_factor; session 9, docs/pushes.md "Session 9: single support right").
While a plan runs the strategy gets the lateral DCM error only in single support while the desired ZMP or the
measured CoP is at the stance sole's outer edge and the error points out over it. Checked two ways on
instantaneous+position with the settings iCub's robot file gives it (gain 3, weight 4, torso factor 3):
- a push out over the stance foot (`dcmwalk pushes` protocol, single support, right, 6.5 N s: 0.2 s on the chest 20
  ms after the left foot's lift-off, nominal realism) is survived with it and falls with the gain at 0; on the same
  run the torso roll joint leans into the push (below -10 deg before the touchdown; measured -30, its limit) while
  the pelvis stays within 8 deg of level (measured 4-5; 14 without the torso factor, which left the swing leg
  straight and its foot above the floor);
- a plain walk (2 m at 0.2 m/s) never opens the gate: log.csv is the same byte for byte as with the gain at 0.
Seed 0 by default; seeds 0-1 with DCMWALK_LONG_TESTS=1."""
import filecmp
import os

import numpy as np
import pytest

from dcmwalk import pushes
from push_runs import plain_walk, single_support_push

LONG = os.environ.get("DCMWALK_LONG_TESTS") == "1"
SEEDS = [0, 1] if LONG else [0]
ARCH = "instantaneous+position"
IMPULSE_NS = 6.5
OFF = ["wholebody.angular_momentum_dcm_lateral_gain=0"]


@pytest.mark.parametrize("seed", SEEDS)
def test_a_push_out_over_the_stance_foot_is_survived_with_the_edge_gated_strategy_the_trunk_leaning_not_the_pelvis(
        seed):
    on, log, sched = single_support_push(ARCH, "right", IMPULSE_NS / pushes.PUSH_DURATION_S, seed)
    off, _, _ = single_support_push(ARCH, "right", IMPULSE_NS / pushes.PUSH_DURATION_S, seed, OFF)
    assert not on["fell"], on.get("fall_reason")
    assert off["fell"]
    t0 = sched["push_time_s"]
    m = (log["t"] >= t0) & (log["t"] <= t0 - pushes.PHASE_MARGIN_S + 0.42)  # to the planned touchdown
    assert np.degrees(np.min(log["s_torso_roll_meas"][m])) < -10.0  # the trunk leans into the push
    assert np.max(np.abs(log["base_roll_true_deg"][m])) < 8.0  # the pelvis stays near level


def test_a_plain_walk_never_opens_the_edge_gate(tmp_path):
    s_on, log_on = plain_walk(tmp_path / "on", ARCH)
    s_off, log_off = plain_walk(tmp_path / "off", ARCH, OFF)
    assert not s_on["fell"] and not s_off["fell"]
    assert filecmp.cmp(log_on, log_off, shallow=False)
