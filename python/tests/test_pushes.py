"""`dcmwalk pushes` (python/dcmwalk/pushes.py): the push-survival measurement, and the push survival the defaults
must reach (issue 11, "How it is measured").

The default run holds one tiny cell (standing, one direction, a 20 N bisection tolerance: about six short runs),
the phase times checked against the plan, bad input, and the survival tests that pass on the defaults; all the
survival tests run with DCMWALK_LONG_TESTS=1."""
import csv
import os
import subprocess
import sys

import pytest

from dcmwalk import pushes

DCMWALK = [sys.executable, "-m", "dcmwalk.cli"]
LONG = os.environ.get("DCMWALK_LONG_TESTS") == "1"


def _pushes(out, *extra, timeout=600):
    return subprocess.run(DCMWALK + ["pushes", "--out", str(out)] + list(extra), capture_output=True, text=True,
                          timeout=timeout)


def test_one_cell_writes_its_files_and_the_bisection_brackets_the_evaluated_runs(tmp_path):
    out = tmp_path / "p"
    tol = 20.0
    p = _pushes(out, "--arch", "mpc+position", "--phase", "standing", "--direction", "left", "--seeds", "2",
                "--tol", str(tol), "--jobs", "1")
    assert p.returncode == 0, p.stderr
    assert "cell 1/1 mpc+position standing left" in p.stderr and "eta" in p.stderr
    assert (out / "pushes.md").exists() and (out / "pushes_mpc_position.png").stat().st_size > 1000
    assert not (out / ".scratch").exists()  # the scratch run folders are removed
    with open(out / "pushes.csv") as f:
        rows = list(csv.DictReader(f))
    assert rows and set(rows[0]) >= {"arch", "phase", "direction", "seed", "force_N", "impulse_Ns", "survived",
                                     "fall_time_s"}
    by_force = {}
    for r in rows:
        assert (r["arch"], r["phase"], r["direction"]) == ("mpc+position", "standing", "left")
        f = float(r["force_N"])
        assert float(r["impulse_Ns"]) == pytest.approx(f * pushes.PUSH_DURATION_S)
        assert (r["survived"] == "True") == (r["fall_time_s"] == "nan")  # a fall has a time, a survival none
        by_force.setdefault(f, []).append((int(r["seed"]), r["survived"] == "True"))
    # A trial runs the seeds in order and stops at the first fall; a force counts only when every seed survived.
    counted = {}
    for f, runs in by_force.items():
        seeds = [s for s, _ in runs]
        assert seeds == list(range(len(seeds)))
        assert all(ok for _, ok in runs[:-1])
        counted[f] = len(runs) == 2 and all(ok for _, ok in runs)
    survived = [f for f, ok in counted.items() if ok]
    fallen = [f for f, ok in counted.items() if not ok]
    assert survived and fallen, by_force  # 40 N (8 N s) standing is survived, 300 N is not
    lo, hi = max(survived), min(fallen)
    assert lo < hi and hi - lo <= tol  # a bracket within the tolerance, consistent with every run
    md = (out / "pushes.md").read_text()
    row = next(ln for ln in md.splitlines() if ln.startswith("| mpc+position |"))
    assert f"{lo * pushes.PUSH_DURATION_S:.1f} ({lo:.1f} N)" in row
    assert "nominal" in md and "seeds 0, 1" in md and "`chest`" in md  # realism, seeds, the robot's push body
    # the LIP bound: after the measured value in the cell, in its own table, and in every CSV row
    bound = float(rows[0]["lip_bound_Ns"])
    assert f" / {bound:.1f} |" in row and "LIP capture bound" in md
    assert all(r["lip_bound_Ns"] == rows[0]["lip_bound_Ns"] and r["lip_binding"] for r in rows)
    # what the controller did (summary.json counts) in every CSV row, and at the largest force survived in the
    # markdown's table, one value per seed: the same numbers both ways
    assert all(r[a].isdigit() for r in rows for a in pushes.ACTIONS)
    at_lo = sorted((r for r in rows if float(r["force_N"]) == lo), key=lambda r: int(r["seed"]))
    acts = next(ln for ln in md.splitlines() if ln.startswith("| mpc+position | left |"))
    assert acts == "| mpc+position | left | " + " | ".join(", ".join(r[a] for r in at_lo)
                                                              for a in pushes.ACTIONS) + " |"


def test_walking_push_times_are_at_the_planned_liftoff_and_touchdown(tmp_path):
    """The phase times come from the plan's feet trajectories (trajectory.csv); cross-checked with the planned
    touchdown times of footsteps.csv, written by the planner independently."""
    cells = pushes.make_cells(["mpc+position"], ["single_support", "double_support"], ["left"],
                              scratch=str(tmp_path))
    ss, ds = (c["schedule"] for c in cells)
    touchdowns = [float(r["t_touchdown"]) for r in csv.DictReader(open(tmp_path / "footsteps.csv"))]
    swings = pushes._swing_intervals(str(tmp_path / "trajectory.csv"))
    assert [round(s[2], 2) for s in swings] == [round(t, 2) for t in touchdowns]
    assert ds["planned_event_s"] in [s[2] for s in swings] and ds["planned_event_s"] >= pushes.WALK_PUSH_AFTER_S
    assert any(abs(ss["planned_event_s"] - s[1]) < 1e-9 for s in swings) and \
        ss["planned_event_s"] >= pushes.WALK_PUSH_AFTER_S
    # the push starts inside its phase: after the lift-off and before the touchdown of that swing ...
    swing = next(s for s in swings if s[1] == ss["planned_event_s"])
    assert swing[1] < ss["t_walk_s"] < swing[2]
    # ... and in the double support after the touchdown (no swing under way)
    assert not any(s[1] <= ds["t_walk_s"] <= s[2] for s in swings)
    for sc in (ss, ds):  # run time = walk time + the standing before the walk; the walk goes on past the push
        assert sc["push_time_s"] == pytest.approx(sc["t_walk_s"] + pushes.STAND_BEFORE_S)
        assert sc["duration_s"] >= sc["t_walk_s"] + pushes.WALK_ON_AFTER_S
        assert sc["heading_rad"] == pytest.approx(0.0, abs=1e-9)


def test_cells_planned_without_a_scratch_folder_leave_no_folder_behind(tmp_path, monkeypatch):
    """make_cells plans the walk in a folder of its own when the caller gives none and removes it on return (sessions
    up to 11 left one dcmwalk-pushes-plan-* folder in /tmp per call); the schedule is the same as with a folder the
    caller keeps."""
    import tempfile
    monkeypatch.setattr(tempfile, "tempdir", str(tmp_path / "tmp"))
    os.makedirs(tmp_path / "tmp")
    own, = pushes.make_cells(["mpc+position"], ["single_support"], ["left"])
    assert os.listdir(tmp_path / "tmp") == []
    kept, = pushes.make_cells(["mpc+position"], ["single_support"], ["left"], scratch=str(tmp_path / "kept"))
    assert (tmp_path / "kept" / "trajectory.csv").exists()
    assert own["schedule"] == kept["schedule"]


def test_lip_bound_of_a_standing_push_is_the_ankle_bound_computed_from_the_robot_geometry(tmp_path):
    """The cell's LIP capture bound (simplified/capture_bound.hpp) against a hand computation from the robot file's
    foot rectangle and eq. 2: standing, both feet side by side at home, the DCM over the middle of the rectangles;
    a forward push is captured by the ankles alone while the DCM's push displacement kappa J stays within the
    front edge, kappa = lever (1 - exp(-omega T_p)) / (m omega^2 T_p), lever = the push height (the chest's CoM)
    over the CoM height. And mirrored pushes (left / right) agree."""
    import math
    cells = pushes.make_cells(["mpc+position"], ["standing"], ["forward", "left", "right"], scratch=str(tmp_path))
    fwd, left, right = (c["bound"] for c in cells)
    w, m, tp = fwd["omega"], fwd["mass_kg"], pushes.PUSH_DURATION_S
    assert w == pytest.approx(math.sqrt(9.81 / 0.53), rel=2e-3)  # iCub's planner.com_height
    assert fwd["com_height_m"] == pytest.approx(0.53, rel=2e-3)
    # the chest (with the head and neck, whose joints the plant locks, merged into it): above the CoM, below the
    # robot's 1.04 m
    assert 0.7 < fwd["push_height_m"] < 0.9
    lever = fwd["push_height_m"] / fwd["com_height_m"]
    assert fwd["push_lever"] == pytest.approx(lever, rel=1e-6)
    kappa = lever * (1 - math.exp(-w * tp)) / (m * w * w * tp)
    assert fwd["kappa_m_per_Ns"] == pytest.approx(kappa, rel=1e-6)
    length, offset_x = 0.16, 0.0265  # icub_v2_5.yaml foot_length, foot_offset_x
    front = offset_x + length / 2  # the front edge, ahead of the soles (both at x = 0 at home)
    assert fwd[0]["J_max_Ns"] == pytest.approx((front - fwd["xi0"][0]) / kappa, abs=0.05)
    assert fwd[0]["binding"].startswith("ankle")
    assert fwd[2]["J_at_most_Ns"] >= fwd[1]["J_at_most_Ns"] >= fwd[0]["J_max_Ns"]  # more steps never lose
    for n in pushes.BOUND_STEPS:
        assert left[n]["J_at_most_Ns"] == pytest.approx(right[n]["J_at_most_Ns"], abs=0.05)
    # mpc+position takes recovery steps standing: its bound is the two-step one
    assert pushes.headline_bound(fwd)[0] == fwd[2]["J_at_most_Ns"]


def test_push_height_is_the_pushed_links_com_from_the_description():
    """The capture bound's push height (the pushed link's CoM above the soles, where MuJoCo applies the push) against
    the URDF: root_link's inertial origin is 0.0440806 m below its frame, which the plant's base pose places (z up,
    the base level at home) above the soles."""
    import json
    from dcmwalk import _core
    over = ["scenario.mode=velocity", "scenario.speed=0", "scenario.distance=0", "scenario.duration=0.1"]
    b = json.loads(_core.capture_bound_json([], over + ["scenario.push_body=root_link"], "standing", 0.0, 0.0, 0.2))
    p = _core.Plant()
    base, sole = p.base_pose(), p.left_sole_pose()
    assert abs(base[2][2] - 1.0) < 1e-6  # level base
    assert b["push_height_m"] == pytest.approx(base[2][3] - 0.0440806 - sole[2][3], abs=1e-4)
    assert b["push_lever"] == pytest.approx(b["push_height_m"] / b["com_height_m"], rel=1e-6)
    chest = json.loads(_core.capture_bound_json([], over, "standing", 0.0, 0.0, 0.2))
    ratio = chest["push_lever"] / b["push_lever"]  # every bound scales by the inverse lever
    for n in (0, 1, 2):
        assert chest[f"steps_{n}"]["J_max_Ns"] == pytest.approx(b[f"steps_{n}"]["J_max_Ns"] / ratio, rel=1e-6)


@pytest.mark.parametrize("extra, needle", [
    (["--seeds", "0"], "--seeds: expected an integer >= 1, got 0"),
    (["--tol", "-1"], "--tol: expected a force in (0"),
    (["--tol", "400"], "--tol: expected a force in (0"),
    (["--jobs", "0"], "--jobs: expected an integer >= 1"),
    (["--force-max", "nan"], "--force-max: expected a force > 0"),
    (["--set", "scenario.push_force=[0,1,0]"], "--set scenario.push_force: expected a field dcmwalk pushes does not"),
    (["--set", "zmp_com.kp_zmp=-1"], "zmp_com.kp_zmp"),
    (["--arch", "mpc+torque"], "invalid choice"),
    (["--direction", "up"], "invalid choice"),
])
def test_bad_input_is_refused_with_exit_status_2_naming_the_option(tmp_path, extra, needle):
    p = _pushes(tmp_path / "p", "--phase", "standing", *extra, timeout=120)
    assert p.returncode == 2, (p.returncode, p.stderr)
    assert needle in p.stderr and "Traceback" not in p.stderr
    assert not (tmp_path / "p" / "pushes.csv").exists()


# ------------------------------------------------------------------------------------------------ survival
# Issue 11's default tests: a 6 N s lateral push in single support while walking and a 12 N s lateral push while
# standing, survived by seeds 0 and 1, each run as `dcmwalk pushes` runs it. The default run holds the
# (architecture, side) cases that pass on the defaults; all of them run with DCMWALK_LONG_TESTS=1 (a test with no
# case in the default run is not collected there). In single support the right foot is the stance foot: a push
# to the right goes out over its outer edge, a push to the left towards the swing foot.
LATERAL = [(a, d) for a in pushes.ARCHS for d in ("left", "right")]
# (architecture, side) of the 6 N s single-support push in the default run
DEFAULT_SS = [("mpc+velocity", "left"), ("mpc+position", "left")]
DEFAULT_STANDING = [("mpc+position", "left")]  # (architecture, side) of the 12 N s standing push in the default run
SS_CASES = LATERAL if LONG else DEFAULT_SS
STANDING_CASES = LATERAL if LONG else DEFAULT_STANDING


def _falls(arch, phase, direction, impulse_ns, tmp_path, overrides=(), seeds=(0, 1)):
    """The falls of `seeds` under a push of impulse_ns in `direction` (heading frame): [] when all survived."""
    cell, = pushes.make_cells([arch], [phase], [direction], overrides=list(overrides), scratch=str(tmp_path / "plan"))
    force = impulse_ns / pushes.PUSH_DURATION_S
    rows = [pushes.run_once(cell, force, seed, str(tmp_path / "run")) for seed in seeds]
    return [(r["seed"], r["fall_time_s"], r["fall_reason"]) for r in rows if not r["survived"]]


if SS_CASES:
    @pytest.mark.parametrize("arch, side", SS_CASES)
    def test_walking_survives_a_6_Ns_lateral_push_in_single_support(arch, side, tmp_path):
        assert _falls(arch, "single_support", side, 6.0, tmp_path) == []


if STANDING_CASES:
    @pytest.mark.parametrize("arch, side", STANDING_CASES)
    def test_standing_survives_a_12_Ns_lateral_push(arch, side, tmp_path):
        assert _falls(arch, "standing", side, 12.0, tmp_path) == []


def test_the_12_Ns_standing_lateral_push_falls_with_the_tip_hold_off(tmp_path):
    """The same push as the default standing case, the switch alone (controller/tip_hold.hpp): without the hold
    the robot rocks on its feet's outer edges until it falls. Without the lateral hip strategy as well
    (wholebody.angular_momentum_dcm_lateral_gain, session 8): with it the robot survives this push without the hold
    (its standing sideways cells 16.5 -> 18.5 N s), so the hold's switch alone is checked on the robot without it."""
    falls = _falls("mpc+position", "standing", "left", 12.0, tmp_path,
                   ["tip_hold.enabled=false", "wholebody.angular_momentum_dcm_lateral_gain=0"], seeds=(0,))
    assert len(falls) == 1, falls


if LONG:
    @pytest.mark.parametrize("arch, side", LATERAL)
    def test_standing_survives_a_15_Ns_lateral_push(arch, side, tmp_path):
        """Issue 11's standing goal (15 N s sideways); the tip hold (controller/tip_hold.hpp) is what takes it."""
        assert _falls(arch, "standing", side, 15.0, tmp_path) == []


def _standing_summary(arch, direction, impulse_ns, seed, tmp_path, overrides=()):
    """summary.json of one standing run of the `dcmwalk pushes` protocol."""
    import json
    from dcmwalk import _core
    cell, = pushes.make_cells([arch], ["standing"], [direction], overrides=list(overrides),
                              scratch=str(tmp_path / "plan"))
    run = tmp_path / "run"
    run.mkdir(exist_ok=True)
    o = pushes.run_overrides(cell, impulse_ns / pushes.PUSH_DURATION_S, seed)
    return json.loads(_core.walk_json(cell["files"], o, str(run), None, cell["defaults"]))


def test_no_recovery_step_lifts_the_foot_the_robot_has_tipped_onto(tmp_path):
    """Standing, 17.5 N s to the left (beyond the tip hold, mpc+position, seed 0): the robot tips onto its left foot
    with the right one in the air, and the DCM leaves the polygon on the left. The recovery step would lift the left
    foot (docs/pushes.md, session 5); with step_adjustment.recovery_keeps_loaded_foot (the default) none fires,
    with the guard off one does. The robot falls either way: this checks the guard, not a survival. On session 6's
    recovery (the estimate's DCM, the planner's plan): the MPC presets' hold recovery fires no sideways step at all
    (step_adjustment.recovery_plan, docs/pushes.md session 7). Without the lateral hip strategy
    (wholebody.angular_momentum_dcm_lateral_gain, session 8): with it the robot does not tip onto its foot and survives
    this push with no recovery step either way (seed 0)."""
    s6 = ["step_adjustment.recovery_dcm=estimate", "step_adjustment.recovery_plan=replan",
          "step_adjustment.recovery_steps=2", "wholebody.angular_momentum_dcm_lateral_gain=0"]
    on = _standing_summary("mpc+position", "left", 17.5, 0, tmp_path, s6)
    off = _standing_summary("mpc+position", "left", 17.5, 0, tmp_path,
                            s6 + ["step_adjustment.recovery_keeps_loaded_foot=false"])
    assert on["recovery_steps"] == 0, on
    assert off["recovery_steps"] >= 1, off


def _walking_run(arch, phase, direction, impulse_ns, seed, run, overrides=()):
    """(summary.json, log.csv as a numpy record array) of one walking run of the `dcmwalk pushes` protocol."""
    import json
    import numpy as np
    from dcmwalk import _core
    cell, = pushes.make_cells([arch], [phase], [direction], overrides=list(overrides), scratch=str(run / "plan"))
    run.mkdir(parents=True, exist_ok=True)
    o = pushes.run_overrides(cell, impulse_ns / pushes.PUSH_DURATION_S, seed)
    s = json.loads(_core.walk_json(cell["files"], o, str(run), None, cell["defaults"]))
    return s, np.genfromtxt(run / "log.csv", delimiter=",", names=True), cell["schedule"]["push_time_s"]


def test_the_com_command_bound_keeps_the_stance_foot_flat_under_a_push_onto_it(tmp_path):
    """6 N s to the left in double support (instantaneous+position, seed 0; docs/pushes.md session 7): the push puts
    the CoP on the left sole's outer edge for the next single support. Without zmp_com.command_offset_max eq. 13's
    integrated CoM command winds up 7.0 cm beyond the measured CoM within 0.75 s, the stiff servos turn the robot
    about the edge (true foot roll 7.3 deg) and it falls at 7.18 s; with the default 1 cm bound the command stays
    within 1 cm (checked in the log), the foot rolls 1.7 deg and the robot walks on. Without the lateral hip strategy
    (wholebody.angular_momentum_dcm_lateral_gain, session 8), with which the robot walks on without the bound too: the
    bound's switch alone is checked."""
    import numpy as np
    for bound, fell in (("0.01", False), ("0", True)):
        s, d, t_push = _walking_run("instantaneous+position", "double_support", "left", 6.0, 0, tmp_path / bound,
                                    [f"zmp_com.command_offset_max={bound}",
                                     "wholebody.angular_momentum_dcm_lateral_gain=0"])
        m = (d["t"] > t_push) & (d["t"] < t_push + 0.75)  # the push and the single support on the left foot
        offset = np.maximum(abs(d["com_x_cmd"] - d["com_x_meas"]), abs(d["com_y_cmd"] - d["com_y_meas"]))[m].max()
        roll = -d["lfoot_roll_true_deg"][m].min()  # onto its outer edge: negative roll
        assert s["fell"] == fell, (bound, s["fall_reason"])
        if fell:
            assert offset > 0.02 and roll > 2.5, (offset, roll)
        else:
            assert offset < 0.01 + 1e-6 and roll < 2.0, (offset, roll)


def test_a_push_towards_the_swing_foot_is_caught_by_landing_sooner(tmp_path):
    """10 N s to the left in single support (mpc+position, seed 0; docs/pushes.md session 8): the left foot is in
    the air and the push moves the DCM towards it. With the default step_adjustment.weight_time the adapter lands
    the foot sooner (as the LIP bound's optimum, capture_bound.hpp: the earliest touchdown) and the robot walks on;
    with session 7's 0.1 the touchdown comes 0.35 s after the lift-off instead of 0.28, the step goes out to width_max,
    the DCM runs out over the left foot while the right foot swings across to follow it, and the robot falls. Checked two ways: the
    fall detector, and the landing foot's touchdown in the log (its reference back on the floor) against the
    plan's."""
    swings = {}
    for weight, fell in ((None, False), ("0.1", True)):
        extra = [] if weight is None else [f"step_adjustment.weight_time={weight}"]
        s, d, t_push = _walking_run("mpc+position", "single_support", "left", 10.0, 0,
                                    tmp_path / (weight or "default"), extra)
        t_liftoff = t_push - pushes.PHASE_MARGIN_S  # the planned lift-off of the left foot
        after = d["t"] > t_liftoff + 0.05
        t_td = d["t"][after & (d["lfoot_z_des"] < 1e-4)][0]  # the left foot's reference back on the floor
        swings[weight] = t_td - t_liftoff
        assert s["fell"] == fell, (weight, s["fall_reason"])
        assert s["step_adjustments"] > 0
    # The plan's single support is 0.42 s, the step adapter's swing_min 0.30 s.
    assert swings[None] < 0.32 and swings["0.1"] > swings[None] + 0.04, swings


@pytest.mark.parametrize("arch", ["instantaneous+position", "instantaneous+velocity"])
def test_outward_step_adjustment_catches_a_push_towards_the_swing_foot_on_the_instantaneous_architectures(
        arch, tmp_path):
    """10 N s to the left in single support (seed 0; docs/pushes.md sessions 8 and 9): iCub's robot file turns step
    adjustment on in both instantaneous architectures for outward steps only (step_adjustment.outward_only;
    instantaneous+velocity with its gyro filtered like the joint velocities, estimation.joint_velocity_cutoff_gyro):
    the left foot lands sooner and further out than planned and the robot walks on; with step adjustment off the
    plan's step lands where planned and the robot falls. Checked two ways: the fall detector, and the left foot's
    landing in the log (its reference back on the floor) against the plan's."""
    landing = {}
    for enabled, fell in (("true", False), ("false", True)):
        s, d, t_push = _walking_run(arch, "single_support", "left", 10.0, 0, tmp_path / enabled,
                                    [f"step_adjustment.enabled={enabled}"])
        t_liftoff = t_push - pushes.PHASE_MARGIN_S
        td = (d["t"] > t_liftoff + 0.05) & (d["lfoot_z_des"] < 1e-4)
        i = td.nonzero()[0][0]
        landing[enabled] = (d["t"][i] - t_liftoff, d["lfoot_y_des"][i])
        assert s["fell"] == fell, (enabled, s["fall_reason"])
        assert (s["step_adjustments"] > 0) == (enabled == "true"), s["step_adjustments"]
    (sw_on, y_on), (sw_off, y_off) = landing["true"], landing["false"]
    assert y_on > y_off + 0.02 and sw_on < sw_off - 0.05, landing


def test_an_outward_retarget_that_mostly_steps_back_is_not_taken(tmp_path):
    """12.5 N s forward in double support (instantaneous+velocity, seed 1; docs/pushes.md session 9): in the next swing
    the robot pitches back and the DCM falls behind its plan; the adapter moves the swing foot back more than out.
    With step_adjustment.outward_cone_deg 45 (iCub's instantaneous+velocity) that retarget is not taken and the robot
    walks on; with 90 (any outward part) it is, the left foot lands behind its planned footstep and the robot falls.
    Checked two ways: the fall detector, and the landed footsteps (footsteps.csv) against the default's."""
    import numpy as np
    steps = {}
    for cone, fell in (("45", False), ("90", True)):
        s, _, _ = _walking_run("instantaneous+velocity", "double_support", "forward", 12.5, 1, tmp_path / cone,
                               [f"step_adjustment.outward_cone_deg={cone}"])
        assert s["fell"] == fell, (cone, s["fall_reason"])
        assert (s["step_adjustments"] > 0) == (cone == "90"), s["step_adjustments"]
        steps[cone] = np.genfromtxt(tmp_path / cone / "footsteps.csv", delimiter=",", names=True, dtype=None,
                                    encoding=None)
    # The first footstep after the push's double support (the left one) lands at least 5 cm shorter with 90.
    k = next(i for i in range(len(steps["45"])) if abs(steps["45"]["x"][i] - steps["90"]["x"][i]) > 1e-6)
    assert steps["45"]["foot"][k] == "left" and steps["90"]["x"][k] < steps["45"]["x"][k] - 0.05, (steps["45"][k],
                                                                                                    steps["90"][k])


def _first_right_landing_after(run, t_push):
    """The first landing after the push (footsteps.csv of a run folder; a right step after a left one): how late it
    is against the touchdown planned before the push (the previous touchdown plus the step period of the steps
    before) [s], and how far ahead of the left foot it lands [m]."""
    import numpy as np
    f = np.genfromtxt(run / "footsteps.csv", delimiter=",", names=True, dtype=None, encoding=None)
    k = int(np.argmax(f["t_touchdown"] > t_push - pushes.STAND_BEFORE_S))
    assert f["foot"][k] == "right" and f["foot"][k - 1] == "left", f[k - 1:k + 1]
    period = f["t_touchdown"][k - 1] - f["t_touchdown"][k - 2]
    return f["t_touchdown"][k] - (f["t_touchdown"][k - 1] + period), f["x"][k] - f["x"][k - 1]


def test_successive_retargets_delay_a_touchdown_by_delay_max_at_most_with_delay_from_first_plan(tmp_path):
    """7 N s to the left in double support (mpc+velocity, seed 0; docs/pushes.md session 9, "double support left in
    the MPC architectures"): in the next swing the DCM sits just inside the left sole's edge, the step is at the
    no-crossing bound and the adapter buys a little of the lateral DCM offset with a later touchdown, again at each
    retarget. With step_adjustment.delay_from_first_plan off each retarget's delay counts from the plan in force: the
    right foot lands more than delay_max (0.1 s) after its planned touchdown, more than 20 cm ahead of the left foot,
    and the robot falls; on (the MPC presets) the delays add up to delay_max at most, and it walks on. Checked two
    ways: the fall detector, and the landed footsteps (footsteps.csv; the planned touchdown is the previous one plus
    the step period of the steps before the push). With session 10's lateral hip strategy on the MPC's pivot past the
    stance edge (on in mpc+velocity since) this push walks either way, so both runs have it off (walking `phases`,
    session 9's default there), and without session 11's delay predictor (wholebody.predict_ticks, on in mpc+velocity
    since, which saves this push with the flag off too): the delay bound is checked alone."""
    late = {}
    for flag, fell in (("true", False), ("false", True)):
        s, _, t_push = _walking_run("mpc+velocity", "double_support", "left", 7.0, 0, tmp_path / flag,
                                    [f"step_adjustment.delay_from_first_plan={flag}",
                                     "wholebody.angular_momentum_dcm_lateral_walking=phases",
                                     "wholebody.predict_ticks=0"])
        assert s["fell"] == fell, (flag, s["fall_reason"])
        late[flag] = _first_right_landing_after(tmp_path / flag, t_push)
    assert late["true"][0] <= 0.1 + 0.011 and late["false"][0] > 0.1 + 0.02, late
    assert late["false"][1] > 0.2 > late["true"][1], late


def test_a_step_at_the_no_crossing_bound_lands_on_time_and_short_with_no_delay_at_width_min(tmp_path):
    """9.5 N s to the left in double support (mpc+position, seed 1; docs/pushes.md session 12): in the next swing
    the DCM sits on the left sole's outer edge, the right step is at the no-crossing bound (width_min) and, with
    step_adjustment.no_delay_at_width_min off, each retarget trades a later touchdown for a lateral DCM offset the
    step cannot take while the DCM runs on forward: the right foot lands more than 0.2 s late and more than 20 cm
    ahead of the left one, the DCM ends ahead of the double-support polygon, no lift-off delay fires and the robot
    falls. On (iCub's mpc+position) the foot lands at its planned touchdown 12 cm ahead, the step timing extends the
    next double support while the DCM comes back over the right foot, and it walks on. Checked two ways: the fall
    detector, and the landed footsteps (footsteps.csv: the planned touchdown is the previous one plus the step
    period of the steps before the push)."""
    late = {}
    for flag, fell in (("true", False), ("false", True)):
        s, _, t_push = _walking_run("mpc+position", "double_support", "left", 9.5, 1, tmp_path / flag,
                                    [f"step_adjustment.no_delay_at_width_min={flag}"])
        assert s["fell"] == fell, (flag, s["fall_reason"])
        late[flag] = _first_right_landing_after(tmp_path / flag, t_push)
    assert abs(late["true"][0]) <= 0.011 and late["false"][0] > 0.2, late
    assert late["false"][1] > 0.2 and late["true"][1] < 0.13, late


def test_the_mpc_zmp_stays_ahead_of_the_dcm_in_the_double_support_after_a_lateral_retarget(tmp_path):
    """10 N s to the left in double support (mpc+position, seed 1; docs/pushes.md session 13): the right step lands on
    time at the no-crossing bound with the DCM still 6-7 cm left of the plan's. With step_adjustment.hold_lateral_error
    off the MPC's ZMP sits on the left (trailing) sole's outer edge 5-7 cm behind the DCM through that double support,
    the DCM runs forward out of the polygon through its front-left edge and the robot falls; with it (0.04 m,
    hold_behind -0.01 m, iCub's mpc+position) the ZMP stays at least 1 cm ahead of the measured DCM along the heading
    (or 5 mm inside the polygon's front) while the lateral error is over 4 cm, the lift-off waits and it walks on.
    Checked two ways: the fall detector, and the desired ZMP against the measured DCM in log.csv on every tick of
    that double support."""
    import numpy as np
    behind = {}
    for hold, fell in ((0.04, False), (0.0, True)):
        s, d, t_push = _walking_run("mpc+position", "double_support", "left", 10.0, 1, tmp_path / str(hold),
                                    [f"step_adjustment.hold_lateral_error={hold}", "step_adjustment.hold_behind=-0.01"])
        assert s["fell"] == fell, (hold, s["fall_reason"])
        assert s["step_adjustments"] > 0, s
        # The double support after the single support that follows the push's own double support.
        ss = np.flatnonzero((d["t"] > t_push + 0.05) & (d["phase"] != 0))[0]
        ds = ss + np.flatnonzero(d["phase"][ss:] == 0)[0]
        w = slice(ds, ds + np.flatnonzero(d["phase"][ds:] != 0)[0])
        yaw = np.radians(0.5 * (d["lfoot_yaw_des_deg"][w] + d["rfoot_yaw_des_deg"][w]))  # the plan's heading
        h, lat = np.stack([np.cos(yaw), np.sin(yaw)]), np.stack([-np.sin(yaw), np.cos(yaw)])
        xi = np.stack([d["dcm_x_meas"][w], d["dcm_y_meas"][w]])
        r = np.stack([d["zmp_x_des"][w], d["zmp_y_des"][w]])
        held = np.abs((lat * (xi - np.stack([d["dcm_x_des"][w], d["dcm_y_des"][w]]))).sum(0)) > 0.04
        assert held.sum() >= 5, (hold, held.sum())
        # The heading is within a degree of x here: the polygon's front is support_x_max.
        lo = np.minimum((h * xi).sum(0) + 0.01, d["support_x_max"][w] - 0.005)
        behind[hold] = np.max((lo - (h * r).sum(0))[held])
    assert behind[0.04] <= 1e-3 and behind[0.0] > 0.03, behind
