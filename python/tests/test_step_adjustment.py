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
def test_a_6_Ns_push_towards_the_swing_foot_is_survived_with_the_level_landing_and_falls_without(seed):
    """step_adjustment.level_landing (controller/level_landing.hpp, on by default): mpc+position, 6 N s to the left
    in single support. Without it the stance foot rolls on its edge, the next landing foot hovers above the floor
    through the double support and the robot falls (docs/pushes.md, session 6); with it the foot lands. Without the
    pitch angular momentum task (its preset before session 7): with it, seed 1 survives without the level landing
    too. And with session 7's touchdown-time weight (step_adjustment.weight_time 0.1): with the default 0.0003 the
    foot lands sooner and narrower, and seed 0 walks without the level landing too (docs/pushes.md, session 8). And
    without step_adjustment.swing_unloaded_share (session 8): with it the swing is not retargeted while the push
    still holds the robot on the swing foot, and seed 0 survives without the level landing too. And without step
    timing (step_timing, on in iCub's mpc+position since session 8): with it seed 0 walks without the level landing
    too (the next lift-off waits while the DCM is off the next stance sole)."""
    force = 6.0 / pushes.PUSH_DURATION_S
    am_off = ["wholebody.angular_momentum_weight=0", "step_adjustment.weight_time=0.1",
              "step_adjustment.swing_unloaded_share=0", "step_timing.enabled=false"]
    on = _push_run("mpc+position", force, seed, am_off)
    off = _push_run("mpc+position", force, seed, am_off + ["step_adjustment.level_landing=false"])
    assert not on["fell"], on.get("fall_reason")
    assert off["fell"]
