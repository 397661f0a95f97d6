"""Standing recovery steps (issue 11): the edge-aware DCM that triggers them (estimation/state_estimator.hpp,
EstimatedState::W_xi_edge; step_adjustment.recovery_dcm = edge).

A forward standing push beyond what the ankles take tips both feet onto their toes together. The estimator's tilt
correction assumes flat feet while both are loaded, so its DCM (log.csv dcm_x_meas) lags the truth and the recovery
step fired 0.65 s after the push ended; the edge-aware DCM (dcm_x_edge) pauses that correction while a foot's CoP
is at its sole's edge. Checked against the simulator's ground truth (com_x_true and its velocity) and through the
time the recovery plan starts (the log's `walking` column). Each run is one `dcmwalk pushes` standing run
(pushes.run_overrides), iCub, nominal, seed 0: mpc+position in the default run, the four architectures with
DCMWALK_LONG_TESTS=1."""
import json
import os

import numpy as np
import pytest

from dcmwalk import _core, pushes

LONG = os.environ.get("DCMWALK_LONG_TESTS") == "1"
ARCHS = pushes.ARCHS if LONG else ["mpc+position"]
IMPULSE_NS = 13.0  # forward: beyond the ankles (the pushes table: 11.0 N s survived, mpc+position)
PUSH_END_S = pushes.STAND_PUSH_S + pushes.PUSH_DURATION_S


def _run(tmp_path, name, overrides=(), arch="mpc+position"):
    cell, = pushes.make_cells([arch], ["standing"], ["forward"], overrides=list(overrides),
                              scratch=str(tmp_path / "plan"))
    o = [x for x in pushes.run_overrides(cell, IMPULSE_NS / pushes.PUSH_DURATION_S, 0)]
    out = str(tmp_path / name)
    os.makedirs(out, exist_ok=True)
    s = json.loads(_core.walk_json(cell["files"], o, out, None, cell["defaults"]))
    d = np.genfromtxt(os.path.join(out, "log.csv"), delimiter=",", names=True)
    return s, d


def _true_dcm_x(d):
    omega = 4.30  # iCub, planner.com_height (pushes.md)
    v = np.gradient(d["com_x_true"], d["t"])
    v = np.convolve(v, np.ones(3) / 3.0, mode="same")  # the plant's CoM differenced: a 3-tick mean
    return d["com_x_true"] + v / omega


@pytest.fixture(scope="module", params=ARCHS)
def estimate_run(request, tmp_path_factory):
    return _run(tmp_path_factory.mktemp("estimate"), "run", arch=request.param)


def test_the_edge_aware_dcm_equals_the_estimate_while_the_feet_stand_flat(estimate_run):
    _, d = estimate_run
    before = d["t"] < pushes.STAND_PUSH_S
    assert before.sum() > 100
    for a in ("x", "y"):  # 0.1 mm: the two corrections differ only on ticks with a CoP at an edge
        assert np.abs(d[f"dcm_{a}_edge"][before] - d[f"dcm_{a}_meas"][before]).max() < 1e-4


def test_the_edge_aware_dcm_follows_the_truth_when_the_feet_tip_onto_their_toes(estimate_run):
    """From 0.02 to 0.1 s after the push (feet pitched 4-7 deg, true): the flat-foot estimate more than 1.5 cm
    behind the truth, the edge-aware DCM within half of that at every tick and within 1.5 cm. Measured (seed 0):
    edge error at most 2.3 / 1.2 / 4.8 / 12.9 mm, estimate lag at least 2.5 / 2.1 / 2.4 / 1.9 cm for mpc+position,
    mpc+velocity, instantaneous+position, instantaneous+velocity; mpc+position's edge error is held to 5 mm."""
    s, d = estimate_run
    w = (d["t"] >= PUSH_END_S + 0.02) & (d["t"] <= PUSH_END_S + 0.1)
    truth = _true_dcm_x(d)[w]
    assert d["lfoot_pitch_true_deg"][w].min() > 3.0  # the feet have tipped
    err, lag = np.abs(d["dcm_x_edge"][w] - truth), truth - d["dcm_x_meas"][w]
    assert lag.min() > 0.015 and err.max() < 0.015 and np.all(err < 0.5 * lag)
    if s["architecture"] == {"dcm_controller": "mpc", "wholebody": "position"}:
        assert err.max() < 0.005


def test_the_edge_aware_trigger_starts_the_recovery_step_at_the_push_end_not_after_it(tmp_path):
    """mpc+position. Default (recovery_dcm = estimate): the recovery plan starts more than 0.5 s after the push
    ends; with the edge-aware DCM within 0.1 s of it, one recovery each. Neither survives this push (docs/pushes.md,
    session 6)."""
    starts = []
    for s, d in (_run(tmp_path, "estimate"), _run(tmp_path, "edge", ["step_adjustment.recovery_dcm=edge"])):
        assert s["recovery_steps"] == 1
        t_walk = d["t"][(d["walking"] > 0.5) & (d["t"] > pushes.STAND_PUSH_S)]
        starts.append(t_walk[0] - PUSH_END_S)
    assert starts[0] > 0.5 and starts[1] < 0.1, starts
