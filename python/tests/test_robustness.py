"""`dcmwalk robustness`: one parameter at a time over its useful range, every architecture, walked / fell table.

Default run: one walk (mpc+position, one seed; about 10 s) with a step width narrower than the feet stand, a
CoM height below and a swing apex above the robot file's bounds (refused by the config check); the grid of every
bundled robot placed by its robot file, and the sweep's own statement of the documented ranges (expected_refusal)
checked against the config check on every grid point (no walks). DCMWALK_LONG_TESTS=1: the full
sweep of every bundled robot (7 parameters x 6 values x 4 architectures x 2 seeds, 2 jobs), which must find every
value inside the documented ranges walked by every architecture and seed, and every value outside them refused by
the config check (exit status 0, no cell marked `!`)."""
import csv
import os
import subprocess
import sys

import pytest

DCMWALK = [sys.executable, "-m", "dcmwalk.cli"]
LONG = os.environ.get("DCMWALK_LONG_TESTS") == "1"


def _run(out, *args, timeout=600):
    return subprocess.run(DCMWALK + ["robustness", "--out", str(out)] + list(args), capture_output=True, text=True,
                          timeout=timeout)


def _rows(out):
    with open(os.path.join(out, "robustness.csv")) as f:
        return list(csv.DictReader(f))


def test_a_narrower_step_walks_and_the_table_says_so(tmp_path):
    # planner.step_width_nominal 0.14 (the feet stand 0.16 m apart) fell at the first step in every architecture
    # before the resting plan took the feet's own width (runs/robustness_before).
    name, v = "planner.step_width_nominal", 0.14
    out = tmp_path / "width"
    p = _run(out, "--param", name, "--values", str(v), "--arch", "mpc+position", "--seeds", "1")
    assert p.returncode == 0, p.stdout + p.stderr
    assert "[robustness] 1/1 walks, 0 not as expected" in p.stderr  # the progress line
    (r,) = _rows(out)
    assert (r["param"], float(r["value"]), r["architecture"], r["status"]) == (name, v, "mpc+position", "walked")
    assert float(r["speed_mps"]) == 0.2 and float(r["distance_m"]) > 1.9  # 2 m at 0.2 m/s (ground truth)
    assert f"| {name} | {v:g} | 0.2 | walks | walked |" in (out / "robustness.md").read_text()
    # Below the robot's walkable CoM heights (robot file: planner.com_height_min = 0.52 m) the config check refuses
    # the value naming the field: as expected, so the command succeeds.
    p = _run(tmp_path / "refused", "--param", "planner.com_height", "--values", "0.50", "--arch", "mpc+position",
             "--seeds", "1")
    assert p.returncode == 0, p.stdout + p.stderr
    (r,) = _rows(tmp_path / "refused")
    assert (r["expect"], r["status"], r["ok"]) == ("refused", "refused", "True")
    assert r["error"].startswith("planner.com_height: expected in [planner.com_height_min, planner.com_height_max]")


def test_a_swing_above_the_robot_files_bound_is_refused_naming_the_field(tmp_path):
    # iCub's robot file: planner.swing_height_max = 0.04 m (5 cm fell in instantaneous+velocity, the robot file says
    # how); the refusal is what the sweep expects there, so the command succeeds.
    p = _run(tmp_path, "--param", "planner.swing_height", "--values", "0.05", "--arch", "mpc+velocity", "--seeds", "1")
    assert p.returncode == 0, p.stdout + p.stderr
    (r,) = _rows(tmp_path)
    assert (r["expect"], r["status"], r["ok"]) == ("refused", "refused", "True")
    assert r["error"].startswith("planner.swing_height: expected <= planner.swing_height_max = 0.04 m"), r["error"]


def _robots():
    from dcmwalk import _core
    return list(_core.bundled_robots())


@pytest.mark.parametrize("robot", _robots())
def test_the_grid_is_placed_by_the_robot_file_and_states_the_ranges_the_config_check_enforces(robot):
    # Two ways to the same answer on every grid point of the robot: the sweep's expected_refusal() (the robot
    # file's bounds and the planner's cross-field rules written out in Python) and the core's config check.
    import yaml
    from dcmwalk import _core, robustness
    from dcmwalk.robots import robots_dir
    with open(os.path.join(robots_dir(), robot + ".yaml")) as f:
        planner = yaml.safe_load(f)["planner"]
    g = robustness.gait(robot)
    pts = robustness.points(g)
    assert len(pts) == 7 * 6 and {p[0] for p in pts} == set(robustness.PARAMS)
    grid = {name: [v for n, v, _, _ in pts if n == name] for name in robustness.PARAMS}
    for key in ("com_height", "swing_height", "step_duration_nominal", "step_width_nominal"):
        assert planner[key] in grid[f"planner.{key}"], (key, grid)  # the robot's own value is a grid point
    assert max(grid["scenario.speed"]) <= robustness._limit(g)  # the gait's speed limit, from the robot file
    assert max(grid["scenario.yaw_rate_deg"]) <= planner["step_yaw_max_deg"] / planner["step_duration_min"]
    for name, v, expect, overrides in pts:
        try:
            _core.resolve_config([], [f"robot={robot}"] + list(overrides))
            refused = ""
        except (_core.ConfigError, _core.PlanError) as e:  # the scenario's command: PlanError (app/config.cpp)
            refused = str(e)
        assert (expect == "refused") == bool(refused), (name, v, expect, refused)
        if refused:  # the refusal names the field that expected_refusal() names
            why = robustness.expected_refusal(robustness._planner_of(g, overrides))
            assert why in refused.split(":")[0], (name, v, why, refused)


def test_a_turn_the_planner_cannot_step_is_refused_by_the_config_check_with_its_limit():
    # Talos at 0.2 m/s: 21 deg/s is below step_yaw_max_deg / step_duration_min = 21.4 deg/s, but the outer foot's
    # step on the circle would land closer than step_width_min = 0.15 m sideways (the limit is 20.4 deg/s); the
    # planner refused it at walk time ("no admissible impact time", runs/robustness_talos), now the check does, and
    # the sweep's own statement of the limit agrees. Turning in place at 21 deg/s is still admitted.
    from dcmwalk import _core, robustness
    turn = ["robot=talos", "scenario.distance=0", "scenario.duration=10"]
    with pytest.raises(_core.PlanError, match=r"^scenario.yaw_rate_deg \(--yaw-rate\): expected \|yaw rate\| <= 20.4"):
        _core.resolve_config([], turn + ["scenario.speed=0.2", "scenario.yaw_rate_deg=21"])
    _core.resolve_config([], turn + ["scenario.speed=0", "scenario.yaw_rate_deg=21"])
    _core.resolve_config([], turn + ["scenario.speed=0.2", "scenario.yaw_rate_deg=20"])
    g = robustness.gait("talos")
    assert 20.4 < robustness.yaw_limit_deg(g, 0.2) < 20.5
    assert not robustness.turn_admissible(g, 0.2, 21) and robustness.turn_admissible(g, 0.0, 21)
    icub = robustness.gait("icub_v2_5")
    assert robustness.yaw_limit_deg(icub, 0.2) == pytest.approx(15 / 0.55)  # iCub's limit is the step yaw's


def test_values_without_their_parameter_are_refused_naming_the_option(tmp_path):
    p = _run(tmp_path, "--values", "0.5")
    assert p.returncode == 2 and "--values: expected exactly one --param" in p.stderr


@pytest.mark.skipif(not LONG, reason="the full sweep (336 walks per robot, 2-10 min on 2 cores): DCMWALK_LONG_TESTS=1")
@pytest.mark.parametrize("robot", _robots())
def test_the_defaults_walk_across_the_documented_ranges_of_every_swept_parameter(tmp_path, robot):
    p = _run(tmp_path, "--jobs", "2", "--robot", robot, timeout=3 * 3600)
    rows = _rows(tmp_path)
    bad = [(r["param"], r["value"], r["architecture"], r["seed"], r["status"], r["distance_m"], r["error"])
           for r in rows if r["ok"] != "True"]
    assert p.returncode == 0 and not bad, bad
    assert len(rows) == 7 * 6 * 4 * 2
