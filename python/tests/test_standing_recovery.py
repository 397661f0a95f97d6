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


# Session 6's recovery (the estimate's DCM triggers, the planner's recovery plan), which the MPC presets replaced in
# session 7 (edge, hold, one step): the estimate lags the truth in this run from the push's end on.
SESSION6 = ["step_adjustment.recovery_dcm=estimate", "step_adjustment.recovery_plan=replan",
            "step_adjustment.recovery_steps=2"]
# The MPC architectures' standing hip strategy (iCub's robot file since session 8) takes these pushes without a step:
# the trigger and recovery-step tests below turn it off to check those alone.
NO_HIP = ["wholebody.angular_momentum_dcm_gain=0"]


# The flat-foot tilt correction whose lag the edge-aware DCM removes (every architecture's default), and session 11's
# edge-aware tilt correction (estimation.tilt_correction_edge, off by default), whose estimate does not lag here.
FLAT_TILT = ["estimation.tilt_correction_edge=false"]
EDGE_TILT = ["estimation.tilt_correction_edge=true"]


@pytest.fixture(scope="module", params=ARCHS)
def estimate_run(request, tmp_path_factory):
    hip = NO_HIP if request.param.startswith("mpc") else []  # the feet tip as they did before session 8's strategy
    return _run(tmp_path_factory.mktemp("estimate"), "run", SESSION6 + hip + FLAT_TILT, arch=request.param)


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


def test_with_the_edge_aware_tilt_correction_the_estimate_itself_follows_the_truth_when_the_feet_tip(tmp_path):
    """instantaneous+velocity with the edge-aware tilt correction (estimation.tilt_correction_edge, off by default):
    in the window of the test above the estimate's DCM (dcm_x_meas) is within 1.5 cm of the truth at every tick
    (measured: 1.07 cm at most), and with the flat-foot correction (the default) it lags by more than 1.5 cm
    (measured 1.9-3.6 cm)."""
    errs = {}
    for name, extra in (("edge", EDGE_TILT), ("flat", FLAT_TILT)):
        _, d = _run(tmp_path, name, SESSION6 + extra, arch="instantaneous+velocity")
        w = (d["t"] >= PUSH_END_S + 0.02) & (d["t"] <= PUSH_END_S + 0.1)
        assert d["lfoot_pitch_true_deg"][w].min() > 3.0  # the feet have tipped
        errs[name] = _true_dcm_x(d)[w] - d["dcm_x_meas"][w]
    assert np.abs(errs["edge"]).max() < 0.015 and errs["flat"].min() > 0.015, errs


def test_the_edge_aware_trigger_starts_the_recovery_step_at_the_push_end_not_after_it(tmp_path):
    """mpc+position. recovery_dcm = estimate (session 6's default): the recovery plan starts more than 0.5 s after
    the push ends; with the edge-aware DCM (the preset's since session 7) within 0.1 s of it, one recovery each.
    Neither survives this push (docs/pushes.md, sessions 6 and 7)."""
    starts = []
    edge = SESSION6[1:] + ["step_adjustment.recovery_dcm=edge"] + NO_HIP
    for s, d in (_run(tmp_path, "estimate", SESSION6 + NO_HIP), _run(tmp_path, "edge", edge)):
        assert s["recovery_steps"] == 1
        t_walk = d["t"][(d["walking"] > 0.5) & (d["t"] > pushes.STAND_PUSH_S)]
        starts.append(t_walk[0] - PUSH_END_S)
    assert starts[0] > 0.5 and starts[1] < 0.1, starts


# A standing push beyond the ankles survived with a recovery step (issue 11): backward, beyond the LIP's ankle bound
# of the chest push (11.5 N s, capture_bound.hpp), with the MPC presets' recovery (recovery_dcm = edge,
# recovery_plan = hold, recovery_steps = 1; docs/pushes.md, session 7). mpc+velocity in the default run (13 N s),
# mpc+position (12.5 N s) with DCMWALK_LONG_TESTS=1; the instantaneous presets take no recovery step
# (step_adjustment.enabled false there).
SAVED = [("mpc+velocity", 13.0)] + ([("mpc+position", 12.5)] if LONG else [])


def _run_backward(tmp_path, arch, impulse, seed, overrides=()):
    cell, = pushes.make_cells([arch], ["standing"], ["backward"], overrides=list(overrides),
                              scratch=str(tmp_path / "plan"))
    o = pushes.run_overrides(cell, impulse / pushes.PUSH_DURATION_S, seed)
    out = str(tmp_path / f"s{seed}")
    os.makedirs(out, exist_ok=True)
    s = json.loads(_core.walk_json(cell["files"], o, out, None, cell["defaults"]))
    return cell, s, np.genfromtxt(os.path.join(out, "log.csv"), delimiter=",", names=True)


@pytest.mark.parametrize("arch, impulse", SAVED)
def test_a_backward_push_beyond_the_ankles_is_survived_with_one_recovery_step_and_falls_without(tmp_path, arch,
                                                                                               impulse):
    """Seeds 0 and 1: the push exceeds the cell's ankle-only LIP bound; the run survives (the plant's fall
    detector) with exactly one recovery step and stands on the stride: from 2.5 to 3.5 s after the push both soles
    flat on the floor (within 2 mm and 2 deg; measured at most 0.4 mm, 0.25 deg for mpc+velocity and 0.9 mm,
    1.1 deg for mpc+position; a foot on its edge is pitched 3 deg and more), the true DCM (com_x_true and its velocity) at rest within 2 cm of the CoM, the feet 10-30 cm apart
    along x (ground truth); the run's closing walk command (pushes.run_overrides) then brings the feet side by side
    (within 5 cm along x at the end). With the planner's recovery plan (recovery_plan = replan, the off switch)
    seed 0 falls. The MPC architectures' standing hip strategy (session 8) takes these pushes without a step: it is
    off here (NO_HIP), so that the test checks the recovery step alone, and so is mpc+velocity's delay predictor
    (session 11, wholebody.predict_ticks): with it this architecture's recovery step alone saves fewer of these pushes
    (12-14 N s backward, seeds 0-3: 11 -> 7 of 20 survived; docs/pushes.md "Session 11: the path from the desired ZMP
    to the true CoP"), while the defaults' hip strategy takes them without a step."""
    no_hip = NO_HIP + ["wholebody.predict_ticks=0"]
    for seed in (0, 1):
        cell, s, d = _run_backward(tmp_path / f"{arch}_{seed}", arch, impulse, seed, no_hip)
        assert impulse > cell["bound"][0]["J_max_Ns"] + 0.5  # beyond the ankles (11.5 N s)
        assert not s["fell"] and not s["failed"], (seed, s.get("fall_reason"), s.get("failure"))
        assert s["recovery_steps"] == 1
        w = (d["t"] > PUSH_END_S + 2.5) & (d["t"] < PUSH_END_S + 3.5)
        for f in ("lfoot", "rfoot"):  # both soles flat on the floor (the contact flag flickers on 2-3 % of ticks)
            assert np.abs(d[f"{f}_z_true"][w]).max() < 0.002 and np.abs(d[f"{f}_pitch_true_deg"][w]).max() < 2.0
        assert np.abs(_true_dcm_x(d)[w] - d["com_x_true"][w]).max() < 0.02
        gap = np.abs(d["lfoot_x_true"][w] - d["rfoot_x_true"][w])
        assert np.all((0.10 < gap) & (gap < 0.30)), (gap.min(), gap.max())
        assert abs(d["lfoot_x_true"][-1] - d["rfoot_x_true"][-1]) < 0.05
    off = ["step_adjustment.recovery_plan=replan"] + no_hip
    _, s, _ = _run_backward(tmp_path / f"{arch}_off", arch, impulse, 0, off)
    assert s["fell"]


# A forward standing push beyond the ankles survived (issue 11): the MPC architectures' hip strategy while standing
# (wholebody.angular_momentum_dcm_phases = standing, on the edge-aware DCM; iCub's robot file, session 8).
@pytest.mark.parametrize("arch", ["mpc+position"] + (["mpc+velocity"] if LONG else []))
def test_a_forward_standing_push_beyond_the_ankles_is_survived_by_the_standing_hip_strategy_and_falls_without(
        tmp_path, arch):
    """mpc+position (mpc+velocity with DCMWALK_LONG_TESTS=1, its momentum decaying in 0.15 s), 13 N s forward (the
    ankles' LIP bound with the chest push's lever: 11.5 N s), seeds 0 and 1: survived (the plant's fall detector)
    without a recovery step, and standing where it stood: from 2.5 to 3.5 s after the push both soles flat on the
    floor (ground truth within 2 mm and 2 deg; measured 0.2 mm, 0.02 deg in both architectures; the feet pitch 4.4 /
    5.5 deg onto their toes during the push, mpc+velocity 4.7 / 5.4), the feet still side by side (within 1 cm along
    x; measured 2 mm) and the true DCM at rest within 2 cm of the CoM. With the strategy off (gain 0) seed 1 falls (a
    recovery step fires and the robot falls after it; docs/pushes.md, session 8)."""
    for seed in (0, 1):
        cell, s, d = _run_forward(tmp_path / f"on_{seed}", 13.0, seed, arch=arch)
        assert 13.0 > cell["bound"][0]["J_max_Ns"] + 1.0  # beyond the ankles (11.5 N s)
        assert not s["fell"] and not s["failed"], (seed, s.get("fall_reason"), s.get("failure"))
        assert s["recovery_steps"] == 0
        w = (d["t"] > PUSH_END_S + 2.5) & (d["t"] < PUSH_END_S + 3.5)
        for f in ("lfoot", "rfoot"):
            assert np.abs(d[f"{f}_z_true"][w]).max() < 0.002 and np.abs(d[f"{f}_pitch_true_deg"][w]).max() < 2.0
        tipped = (d["t"] > pushes.STAND_PUSH_S) & (d["t"] < PUSH_END_S + 0.4)
        assert d["lfoot_pitch_true_deg"][tipped].max() > 3.0  # the push did tip the feet onto their toes
        assert np.abs(d["lfoot_x_true"][w] - d["rfoot_x_true"][w]).max() < 0.01
        assert np.abs(_true_dcm_x(d)[w] - d["com_x_true"][w]).max() < 0.02
    _, s, _ = _run_forward(tmp_path / "off", 13.0, 1, NO_HIP, arch=arch)
    assert s["fell"]


def _run_forward(tmp_path, impulse, seed, overrides=(), arch="mpc+position"):
    cell, = pushes.make_cells([arch], ["standing"], ["forward"], overrides=list(overrides),
                              scratch=str(tmp_path / "plan"))
    o = pushes.run_overrides(cell, impulse / pushes.PUSH_DURATION_S, seed)
    out = str(tmp_path / "run")
    os.makedirs(out, exist_ok=True)
    s = json.loads(_core.walk_json(cell["files"], o, out, None, cell["defaults"]))
    return cell, s, np.genfromtxt(os.path.join(out, "log.csv"), delimiter=",", names=True)
