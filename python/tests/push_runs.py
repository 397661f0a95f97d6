"""One run of the `dcmwalk pushes` protocol in single support (0.2 s on the robot file's push body, 20 ms after the
first planned lift-off at or after 4 s of walking at 0.2 m/s, the right foot in stance), for the closed-loop tests
of the push features. The joints are logged (the tests read them), unlike in `dcmwalk pushes`."""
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
