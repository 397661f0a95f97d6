"""The lateral hip strategy on the centroidal moment pivot the MPC plans beyond the stance edge
(wholebody.angular_momentum_dcm_lateral_walking = cmp with angular_momentum_dcm_lateral_cmp_margin; session 10,
docs/pushes.md "Session 10: the lateral hip strategy in the MPC architectures"). In single support the stance polygon
of the DCM MPC and of the step adapter reaches the margin beyond the stance sole's outer edge, and the strategy gets
the desired ZMP's reach beyond that edge (replan-invariant: the step adapter's replans reset the plan's DCM to the
estimate, which left the edge gate's plan error at ~0 in the MPC architectures). Checked two ways on mpc+position
with the settings iCub's robot file gives it (gain 3, weight 4, cmp, margin 0.03 m while the DCM is outward of the
stance sole, lead 0.02 m, no torso factor):
- a push out over the stance foot (`dcmwalk pushes` protocol, single support, right, 7.0 N s: 0.2 s on the chest 20
  ms after the left foot's lift-off, nominal realism) is survived with it and falls with the strategy's walking
  gate back at `phases` (mpc+position's session-9 default: standing only); on the same run the desired ZMP goes more
  than 2 cm beyond the right sole's outer edge (measured 3.0) and the torso roll joint leans into the push (below -10
  deg before the touchdown; measured -26) while the pelvis stays within 8 deg of level (measured 3.0; 9.4 with the
  margin in every single support, cmp_outward false);
- a plain walk (2 m at 0.2 m/s) never reaches the widened edge: log.csv is the same byte for byte as with `phases`,
  in mpc+velocity too (the robot file's same settings there, with the lateral gain 3).
The push pair runs without mpc+position's session-13 hold of the MPC's ZMP under the DCM
(step_adjustment.hold_lateral_error=0), with which the run at `phases` survives this push too (seed 0): the pair
checks the strategy alone.
Seed 0 by default; seeds 0-1 with DCMWALK_LONG_TESTS=1."""
import filecmp
import os

import numpy as np
import pytest

from dcmwalk import pushes
from push_runs import plain_walk, single_support_push

LONG = os.environ.get("DCMWALK_LONG_TESTS") == "1"
SEEDS = [0, 1] if LONG else [0]
ARCH = "mpc+position"
IMPULSE_NS = 7.0
OFF = ["wholebody.angular_momentum_dcm_lateral_walking=phases"]
NO_HOLD = ["step_adjustment.hold_lateral_error=0"]
SOLE_HALF_WIDTH = 0.036  # [m] iCub's sole: its outer edge 3.6 cm from the sole frame's origin (docs/pushes.md)


@pytest.mark.parametrize("seed", SEEDS)
def test_a_push_out_over_the_stance_foot_is_survived_with_the_mpc_planning_past_the_edge_and_the_trunk_leaning(seed):
    on, log, sched = single_support_push(ARCH, "right", IMPULSE_NS / pushes.PUSH_DURATION_S, seed, NO_HOLD)
    off, _, _ = single_support_push(ARCH, "right", IMPULSE_NS / pushes.PUSH_DURATION_S, seed, NO_HOLD + OFF)
    assert not on["fell"], on.get("fall_reason")
    assert off["fell"]
    t0 = sched["push_time_s"]
    m = (log["t"] >= t0) & (log["t"] <= t0 - pushes.PHASE_MARGIN_S + 0.42)  # to the planned touchdown
    edge = np.mean(log["rfoot_y_meas"][m]) - SOLE_HALF_WIDTH
    assert np.min(log["zmp_y_des"][m]) < edge - 0.02  # the MPC's ZMP (a CMP) past the right sole's outer edge
    assert np.degrees(np.min(log["s_torso_roll_meas"][m])) < -10.0  # the trunk leans into the push
    assert np.max(np.abs(log["base_roll_true_deg"][m])) < 8.0  # the pelvis stays near level


@pytest.mark.parametrize("arch", ["mpc+position", "mpc+velocity"])
def test_a_plain_walk_never_reaches_the_widened_edge(tmp_path, arch):
    s_on, log_on = plain_walk(tmp_path / "on", arch)
    s_off, log_off = plain_walk(tmp_path / "off", arch, OFF)
    assert not s_on["fell"] and not s_off["fell"]
    assert filecmp.cmp(log_on, log_off, shallow=False)
