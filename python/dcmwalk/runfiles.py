"""The files of a run folder that are not plain logs: summary.json holds what the run did, the same bytes for the
same config, seed and version; timing.json beside it holds what the wall clock measured (real_time_factor,
wall_time_s, and for a walk cycle_time_us.<part>.{median,p99,mean,max}), different in every run."""
import json
import os


def read_timing(run_dir):
    """timing.json of a run folder as a dict ({} when there is none or it cannot be read)."""
    try:
        with open(os.path.join(run_dir, "timing.json")) as f:
            t = json.load(f)
    except (OSError, ValueError):
        return {}
    return t if isinstance(t, dict) else {}
