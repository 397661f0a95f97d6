"""Ground-truth drift on long walks (issue 10): with estimation.anchor = reanchor (the default) the remaining plan
follows where the feet land, so the true robot stays on its plan. DCMWALK_LONG_TESTS=1 (16 walks, ~3 min)."""
import json
import os
import subprocess
import sys

import pytest

DCMWALK = [sys.executable, "-m", "dcmwalk.cli"]
LONG = os.environ.get("DCMWALK_LONG_TESTS") == "1"
ARCHS = [("mpc", "position"), ("mpc", "velocity"), ("instantaneous", "position"), ("instantaneous", "velocity")]
YAW_RATE_DEG = 0.2 / 1.5 * 180 / 3.141592653589793  # the 1.5 m-radius arc at 0.2 m/s
SCENARIOS = {"10m": ["--distance", "10"], "arc": ["--yaw-rate", f"{YAW_RATE_DEG:.4f}", "--distance", "2.3562"]}


def _walk(tmp_path, robot, dcm, wb, scenario):
    out = tmp_path / f"{robot}-{dcm}-{wb}-{scenario}"
    p = subprocess.run(DCMWALK + ["walk", "--robot", robot, "--dcm-controller", dcm, "--wholebody", wb,
                                  "--speed", "0.2", *SCENARIOS[scenario], "--realism", "nominal", "--seed", "0",
                                  "--out", str(out), "--no-figures", "--quiet"],
                       capture_output=True, text=True, timeout=900)
    assert os.path.exists(out / "summary.json"), p.stderr
    return p.returncode, json.load(open(out / "summary.json"))


@pytest.mark.skipif(not LONG, reason="long: DCMWALK_LONG_TESTS=1")
@pytest.mark.parametrize("scenario", list(SCENARIOS))
@pytest.mark.parametrize("dcm,wb", ARCHS)
def test_talos_stays_within_the_papers_bounds_in_ground_truth_on_10_m_and_the_quarter_arc(tmp_path, dcm, wb,
                                                                                          scenario):
    # Measured (seed 0, nominal): true CoM max 1.1-1.8 cm, true DCM max 1.8-2.5 cm (with anchor = planned the
    # true CoM error reached 4.4-21 cm on the 10 m walks: the drift).
    rc, s = _walk(tmp_path, "talos", dcm, wb, scenario)
    assert rc == 0 and s["fell"] is False, s.get("fall_reason")
    assert s["reanchors"] > 10, s["reanchors"]
    assert s["dcm_error_true_max_m"] < 0.05 and s["com_error_true_max_m"] < 0.02, s
    assert s["dcm_error_stance_true_max_m"] < 0.05 and s["com_error_stance_true_max_m"] < 0.02, s


@pytest.mark.skipif(not LONG, reason="long: DCMWALK_LONG_TESTS=1")
@pytest.mark.parametrize("dcm,wb", ARCHS)
def test_icub_tracks_within_the_papers_bounds_relative_to_its_true_stance_foot_over_10_m(tmp_path, dcm, wb):
    # In the world frame iCub does not meet them: its stance foot slides 0.6-1.1 mm a step in the simulator, which
    # no sensor of the controller sees (true CoM max 4.8-9.3 cm over 10 m, seed 0). Relative to the true stance
    # foot (the tracking error without that drift) it does: measured true stance-frame DCM max 1.5-3.1 cm, CoM
    # max 0.3-0.9 cm.
    rc, s = _walk(tmp_path, "icub_v2_5", dcm, wb, "10m")
    assert rc == 0 and s["fell"] is False, s.get("fall_reason")
    assert s["dcm_error_stance_true_max_m"] < 0.05 and s["com_error_stance_true_max_m"] < 0.02, s
    assert s["dcm_error_max_m"] < 0.05 and s["com_error_max_m"] < 0.02, s
