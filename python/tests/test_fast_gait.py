"""The fast_gait preset (Table I's gait): the speeds it admits and the swing foot's landing it plans."""
import csv
import subprocess
import sys

DCMWALK = [sys.executable, "-m", "dcmwalk.cli"]


def run(*args, check=None):
    p = subprocess.run(DCMWALK + list(args), capture_output=True, text=True, timeout=600)
    if check is not None:
        assert p.returncode == check, f"exit {p.returncode}\nstdout:\n{p.stdout}\nstderr:\n{p.stderr}"
    return p


def plan(tmp_path, name, *args):
    out = tmp_path / name
    run("plan", "--speed", "0.5", "--duration", "4", "--out", str(out), *args, check=0)
    with open(out / "trajectory.csv") as f:
        traj = [{k: float(v) for k, v in r.items()} for r in csv.DictReader(f)]
    with open(out / "footsteps.csv") as f:
        steps = list(csv.DictReader(f))
    return traj, steps


def descent_speeds(traj, steps):
    """The planned sole's mean downward speed between the last sample before each touchdown and the touchdown (where
    it stands at the height of the sample after it: the flat floor), one value per step."""
    out = []
    for s in steps:
        td = float(s["t_touchdown"])
        k = max(i for i, r in enumerate(traj) if r["t"] < td - 1e-9)  # the last sample before the touchdown
        if k + 1 >= len(traj) or td - traj[k]["t"] < 1e-3:
            continue
        z = "lfoot_z" if s["foot"] == "left" else "rfoot_z"
        out.append((traj[k][z] - traj[k + 1][z]) / (td - traj[k]["t"]))
    return out


def test_speed_the_default_gait_refuses_is_admitted_by_the_preset_it_names(tmp_path):
    p = run("plan", "--speed", "0.5", "--duration", "4", "--out", str(tmp_path / "a"), check=2)
    assert "a preset admits it: --preset fast_gait" in p.stderr and "got 0.5" in p.stderr
    # the preset's speed ramp off: the planned CoM walks at the commanded speed once the gait has started (between
    # the 2nd and last touchdown); with the ramp, see the test below
    traj, steps = plan(tmp_path, "b", "--preset", "fast_gait", "--set", "planner.speed_ramp_time=0")
    assert len(steps) >= 6
    t0, t1 = float(steps[1]["t_touchdown"]), float(steps[-1]["t_touchdown"])
    x = {round(r["t"], 2): r["com_x"] for r in traj}
    assert abs((x[round(t1, 2)] - x[round(t0, 2)]) / (t1 - t0) - 0.5) < 0.05


def test_fast_gait_swing_foot_lands_moving_down_at_its_landing_velocity(tmp_path):
    # fast_gait plans a downward sole speed at touchdown (planner.landing_velocity 0.1 m/s): measured, the feet
    # then touch down on time instead of 30-50 ms late (contact flags against the plan, log.csv). The planned descent
    # over the last few milliseconds before touchdown, by finite differences: 0.1 m/s and the curvature of the Hermite
    # segment (the secant differs from the end speed by a few mm/s).
    dump = run("config", "--preset", "fast_gait", check=0).stdout
    assert "landing_velocity: 0.1" in dump
    speeds = descent_speeds(*plan(tmp_path, "fast", "--preset", "fast_gait"))
    assert len(speeds) >= 5
    for v in speeds:
        assert 0.09 < v < 0.12, speeds
    # the same gait with the former landing (0 m/s) lands at rest: the secant speed is only the curvature's
    speeds0 = descent_speeds(*plan(tmp_path, "rest", "--preset", "fast_gait", "--set", "planner.landing_velocity=0"))
    assert len(speeds0) == len(speeds)
    for v, v0 in zip(speeds, speeds0):
        assert abs(v0) < 0.01 and abs((v - v0) - 0.1) < 0.01, (speeds, speeds0)


def test_fast_gait_walk_from_rest_reaches_its_speed_over_the_ramp_and_keeps_its_distance(tmp_path):
    # fast_gait ramps a walk from rest to its speed over planner.speed_ramp_time = 2 s (measured, Table I: without it
    # the walks at 0.52-0.54 m/s fell within their first steps). Two ways: the planned CoM's speed is low over the
    # first half second of the ramp and the command's over the second after it, and the walk covers the same
    # distance as without the ramp (the ramp keeps the command's distance; it takes T_r longer).
    dump = run("config", "--preset", "fast_gait", check=0).stdout
    assert "speed_ramp_time: 2" in dump
    ramp, _ = plan(tmp_path, "ramp", "--preset", "fast_gait")
    flat, _ = plan(tmp_path, "flat", "--preset", "fast_gait", "--set", "planner.speed_ramp_time=0")
    t_start = 1.0  # planner.initial_double_support_duration: the reference starts moving then
    x = {round(r["t"], 2): r["com_x"] for r in ramp}

    def speed(t0, t1):
        return (x[round(t1, 2)] - x[round(t0, 2)]) / (t1 - t0)

    assert speed(t_start, t_start + 0.5) < 0.15
    assert abs(speed(t_start + 2.0, t_start + 3.0) - 0.5) < 0.05
    assert abs(ramp[-1]["com_x"] - flat[-1]["com_x"]) < 0.02
    assert ramp[-1]["t"] > flat[-1]["t"] + 1.5  # the ramp up and down take T_r longer

