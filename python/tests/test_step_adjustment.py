"""Step adjustment (step_adjustment.enabled, src/dcmwalk/simplified/step_adapter.hpp) in closed loop: a 6 N s
lateral push (30 N for 0.2 s on the chest, to the left) early in a single support while walking at 0.2 m/s,
nominal realism, at the phase time `dcmwalk pushes` uses. mpc+velocity, whose preset turns the adjustment on,
survives it, and falls with `step_adjustment.enabled=false` (the same build, the switch alone). Seed 0 by default,
seeds 0-1 with DCMWALK_LONG_TESTS=1 (the README table). The other architectures do not survive 6 N s left with
or without it (README), so they are not asserted."""
import json
import os
import tempfile

import pytest

from dcmwalk import _core, cli, pushes

SEEDS = [0, 1] if os.environ.get("DCMWALK_LONG_TESTS") == "1" else [0]


def _push_run(seed, extra):
    defaults = cli._command_defaults()
    base = ["dcm_controller.type=mpc", "wholebody.mode=velocity"] + extra
    with tempfile.TemporaryDirectory() as d:
        sched = pushes.walking_schedule([], base, defaults, d)["single_support"]
        cell = {"schedule": sched, "direction": "left", "phase": "single_support", "base_overrides": base}
        return json.loads(_core.walk_json([], pushes.run_overrides(cell, 30.0, seed), d, None, defaults))


@pytest.mark.parametrize("seed", SEEDS)
def test_a_6Ns_lateral_push_in_single_support_is_survived_with_step_adjustment_and_falls_without(seed):
    on = _push_run(seed, [])
    off = _push_run(seed, ["step_adjustment.enabled=false"])
    assert not on["fell"], on.get("fall_reason")
    assert off["fell"]
