"""One run of the `dcmwalk pushes` protocol in single support (0.2 s on the robot file's push body, 20 ms after the
first planned lift-off at or after 4 s of walking at 0.2 m/s, the right foot in stance), for the closed-loop tests
of the push features. The joints are logged (the tests read them), unlike in `dcmwalk pushes`. Also the plain walk
those tests compare against (2 m at 0.2 m/s)."""
import json
import os
import tempfile

import numpy as np

from dcmwalk import _core, cli, pushes


def single_support_push(arch, direction, force_n, seed, extra=()):
    """(summary.json, log.csv as a numpy record array, the schedule) of one run with --set overrides `extra`."""
    defaults = cli._command_defaults()
    dcm, wb = arch.split("+")
    base = [f"dcm_controller.type={dcm}", f"wholebody.mode={wb}"] + list(extra)
    with tempfile.TemporaryDirectory() as d:
        sched = pushes.walking_schedule([], base, defaults, d)["single_support"]
        assert sched["stance"] == "right"
        cell = {"schedule": sched, "direction": direction, "phase": "single_support", "base_overrides": base}
        s = json.loads(_core.walk_json([], pushes.run_overrides(cell, force_n, seed), d, None, defaults))
        log = np.genfromtxt(os.path.join(d, "log.csv"), delimiter=",", names=True)
    return s, log, sched


def plain_walk(out, arch, extra=(), seed=0):
    """(summary.json, the path of log.csv) of a plain walk, 2 m at 0.2 m/s, in folder `out` with --set overrides
    `extra`."""
    defaults = cli._command_defaults()
    dcm, wb = arch.split("+")
    o = [f"dcm_controller.type={dcm}", f"wholebody.mode={wb}", "scenario.mode=velocity", "scenario.speed=0.2",
         "scenario.distance=2", f"scenario.seed={seed}"] + list(extra)
    s = json.loads(_core.walk_json([], o, str(out), None, defaults))
    return s, os.path.join(str(out), "log.csv")
