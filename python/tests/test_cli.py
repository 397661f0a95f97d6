"""The `dcmwalk` command as a user runs it: outputs, exit statuses and error messages."""
import csv
import json
import os
import subprocess
import sys

import pytest

DCMWALK = [sys.executable, "-m", "dcmwalk.cli"]


def run(*args, check=None):
    p = subprocess.run(DCMWALK + list(args), capture_output=True, text=True, timeout=600)
    if check is not None:
        assert p.returncode == check, f"exit {p.returncode}\nstdout:\n{p.stdout}\nstderr:\n{p.stderr}"
    return p


def test_help_explains_every_command():
    p = run("--help", check=0)
    for cmd in ("config", "plan", "sim", "walk", "bench", "benchmark"):
        assert cmd in p.stdout


def test_config_dump_lists_every_section_with_units_and_ranges():
    p = run("config", "--dump", check=0)
    for section in ("planner:", "dcm_controller:", "zmp_com:", "wholebody:", "sim:", "scenario:"):
        assert section in p.stdout
    assert "step_length_max: 0.2" in p.stdout and "[m]" in p.stdout and "(> 0)" in p.stdout


def test_config_dump_reads_back_as_a_valid_config(tmp_path):
    dump = run("config", "--dump", check=0).stdout
    f = tmp_path / "c.yaml"
    f.write_text(dump)
    run("config", "--config", str(f), check=0)


def test_out_of_range_field_is_refused_with_field_range_and_value():
    p = run("config", "--set", "planner.step_length_max=-0.1", check=2)
    assert "planner.step_length_max: expected in (0, 1) m, got -0.1" in p.stderr


def test_unknown_field_and_unknown_robot_are_refused():
    p = run("config", "--set", "planner.step_lenght_max=0.1", check=2)
    assert "planner.step_lenght_max: unknown field" in p.stderr
    p = run("config", "--set", "robot=nosuchrobot", check=2)
    assert "unknown robot 'nosuchrobot'" in p.stderr


def test_nan_goal_is_refused(tmp_path):
    p = run("plan", "--goal", "nan", "0", "0", "--out", str(tmp_path), check=2)
    assert "goal" in p.stderr


def test_incompatible_step_durations_are_refused(tmp_path):
    p = run("plan", "--speed", "0.2", "--duration", "5", "--out", str(tmp_path),
            "--set", "planner.step_duration_min=0.9", "--set", "planner.step_duration_max=0.7", check=2)
    assert "step_duration" in p.stderr


def test_plan_writes_footsteps_trajectory_and_figure(tmp_path):
    run("plan", "--goal", "1.0", "0", "0", "--out", str(tmp_path), check=0)
    with open(tmp_path / "footsteps.csv") as f:
        rows = list(csv.DictReader(f))
    assert rows and set(rows[0]) == {"foot", "x", "y", "yaw", "t_touchdown"}
    assert {r["foot"] for r in rows} <= {"left", "right"}
    with open(tmp_path / "trajectory.csv") as f:
        header = f.readline().strip().split(",")
    assert header == ["t", "dcm_x", "dcm_y", "zmp_x", "zmp_y", "com_x", "com_y", "com_z", "lfoot_x", "lfoot_y",
                      "lfoot_z", "rfoot_x", "rfoot_y", "rfoot_z"]
    assert (tmp_path / "plan.png").stat().st_size > 10000


def test_unreachable_speed_is_refused_before_anything_runs(tmp_path):
    p = run("walk", "--speed", "5.0", "--distance", "2", "--out", str(tmp_path / "w"), check=2)
    assert "speed" in p.stderr
    assert not (tmp_path / "w" / "log.csv").exists()


def test_sim_stand_writes_log_and_summary(tmp_path):
    run("sim", "--stand", "2", "--out", str(tmp_path), check=0)
    s = json.load(open(tmp_path / "summary.json"))
    assert s["fell"] is False and s["duration_s"] == pytest.approx(2.0, abs=0.02)
    assert s["fall_time_s"] is None and "fall_time" not in s  # one schema with walk's summary
    assert "real_time_factor" not in s  # the wall clock is in timing.json: summary.json is reproducible
    assert json.load(open(tmp_path / "timing.json"))["real_time_factor"] > 1
    assert os.path.getsize(tmp_path / "log.csv") > 1000


# ---------------------------------------------------------------------------------------------- issue 15 table
# One row per user mistake or question: the command, the exit status, and what the message must say (substrings
# of stderr, or of stdout for exit 0). Fast rows only (config, plan, refusals before anything runs).
def _typo_file(tmp_path):
    f = tmp_path / "typo.yaml"
    f.write_text("# a config with a typo on line 3\nplanner:\n  step_lenght_max: 0.3\n")
    return f


CASES = [
    # Conflicting options are refused with the reason.
    ("goal_and_speed", ["walk", "--goal", "1", "0", "0", "--speed", "0.5", "--distance", "3", "--out", "{tmp}/w"], 2,
     ["--goal", "--speed", "--distance", "one or the other"]),
    ("distance_and_duration", ["plan", "--speed", "0.2", "--distance", "1", "--duration", "5", "--out", "{tmp}/p"], 2,
     ["--distance or --duration"]),
    # config runs the walk's cross-field checks.
    ("k_com_below_omega", ["config", "--set", "zmp_com.walking.k_com=[2,2]"], 2,
     ["zmp_com.walking.k_com: expected > omega = 4.3"]),
    # A recovery plan's final double support: 0 (off) or a duration the planner takes.
    ("recovery_final_ds_too_short", ["config", "--set", "step_adjustment.recovery_final_double_support=0.05"], 2,
     ["step_adjustment.recovery_final_double_support: expected 0 (planner.final_double_support_duration) or >= 0.1 s",
      "got 0.05"]),
    # Messages use the unit of the option typed.
    ("yaw_rate_in_deg", ["walk", "--speed", "0.1", "--yaw-rate", "40", "--out", "{tmp}/w"], 2,
     ["scenario.yaw_rate_deg (--yaw-rate): expected |yaw rate| <= ", " deg/s, got 40"]),
    # A footstep the planner cannot place names the options and fields to change, not its internal command fields
    # (a goal: a velocity command's steady turn is refused by the config check first, as below).
    ("planner_refusal_names_options", ["plan", "--goal", "1", "0.5", "90",
                                       "--set", "planner.step_width_min=0.159", "--out", "{tmp}/p"], 2,
     ["no admissible impact time", "planner.step_width_min", "lower the speed (--speed, scenario.speed)",
      "(--yaw-rate, scenario.yaw_rate_deg)"]),
    # A turn the planner cannot step at that speed is refused by the config check with its limit
    # (planner_params.hpp turnAdmissible: the outer foot would land closer than step_width_min sideways).
    ("turn_refused_with_its_limit", ["plan", "--speed", "0.2", "--yaw-rate", "27", "--duration", "5",
                                     "--set", "planner.step_width_min=0.159", "--out", "{tmp}/p"], 2,
     ["scenario.yaw_rate_deg (--yaw-rate): expected |yaw rate| <= 1.86", "deg/s at scenario.speed = 0.2 m/s",
      "planner.step_width_min", "got 27"]),
    # A speed above the gait limits names the preset that admits it.
    ("speed_names_preset", ["walk", "--speed", "0.41", "--distance", "2", "--out", "{tmp}/w"], 2,
     ["scenario.speed (--speed): expected <= 0.218", "a preset admits it: --preset fast_gait (up to 0.6",
      "got 0.41"]),
    # Presets load by name, and are listed.
    ("preset_by_config_name", ["config", "--config", "fast_gait.yaml"], 0, ["step_length_max: 0.34", "fast_gait.yaml:"]),
    ("preset_by_name", ["config", "--preset", "fast_gait"], 0, ["step_length_max: 0.34"]),
    ("unknown_preset", ["config", "--config", "nosuch.yaml"], 2, ["--config: expected an existing file or a preset "
                                                                  "name (angular_momentum, fast_gait", "nosuch.yaml"]),
    ("list_presets", ["config", "--list-presets"], 0, ["angular_momentum", "fast_gait", "Planner limits"]),
    # Unknown fields: file and line, nearest field.
    ("unknown_field_file", ["config", "--config", "{typo}"], 2,
     ["typo.yaml:3: planner.step_lenght_max: unknown field; did you mean planner.step_length_max?"]),
    ("unknown_field_set", ["config", "--set", "wholebody.foot_kpp=3"], 2,
     ["error: --set wholebody.foot_kpp=3: wholebody.foot_kpp: unknown field; did you mean wholebody.foot_kp?"]),
    # What is in force, and where it comes from.
    ("config_marks_preset", ["config"], 0,
     ["# foot_kp: 60", "from: architecture preset mpc_position", "profile: nominal", "from: command default"]),
    ("config_per_architecture", ["config", "--dcm-controller", "mpc", "--wholebody", "velocity"], 0,
     ["# foot_kp: 30", "type: mpc", "mode: velocity"]),
    ("config_marks_file_and_set", ["config", "--config", "fast_gait", "--set", "wholebody.foot_kp=45",
                                   "--realism", "ideal"], 0,
     ["presets/fast_gait.yaml:", "foot_kp: 45", "from: command line", "profile: ideal"]),
]


@pytest.mark.parametrize("name,args,status,says", CASES, ids=[c[0] for c in CASES])
def test_command_line_refuses_conflicts_and_says_what_is_in_force(tmp_path, name, args, status, says):
    args = [a.replace("{tmp}", str(tmp_path)).replace("{typo}", str(_typo_file(tmp_path))) for a in args]
    p = run(*args, check=status)
    text = p.stdout if status == 0 else p.stderr
    for s in says:
        assert s in " ".join(text.split()) or s in text, f"{s!r} not in:\n{text[-3000:]}"
    assert not (tmp_path / "w" / "log.csv").exists()  # refusals come before anything runs


def _field_defaults():
    from dcmwalk import cli
    return {k: f["default"] for k, f in cli.config_fields().items()}


HELP_FIELDS = [
    ("walk", "--dcm-controller", "dcm_controller.type"), ("walk", "--wholebody", "wholebody.mode"),
    ("walk", "--realism", "sim.profile"), ("walk", "--seed", "scenario.seed"), ("walk", "--speed", "scenario.speed"),
    ("walk", "--yaw-rate", "scenario.yaw_rate_deg"), ("walk", "--distance", "scenario.distance"),
    ("walk", "--duration", "scenario.duration"), ("sim", "--realism", "sim.profile"), ("sim", "--seed", "scenario.seed"),
    ("plan", "--speed", "scenario.speed"), ("config", "--dcm-controller", "dcm_controller.type"),
]


def test_help_texts_state_the_defaults_of_the_config_schema():
    from dcmwalk import cli
    defaults = _field_defaults()
    assert defaults["dcm_controller.type"] == "mpc" and defaults["sim.profile"] == "nominal"
    import argparse
    sub = next(a for a in cli.build_parser()._actions if isinstance(a, argparse._SubParsersAction))
    for cmd, opt, key in HELP_FIELDS:
        action = next(a for a in sub.choices[cmd]._actions if opt in a.option_strings)
        assert f"default {defaults[key]}; config field {key}" in action.help, (cmd, opt, action.help)
        assert action.default is None  # the value comes from the config (where `dcmwalk config` shows it)
        helptext = " ".join(run(cmd, "--help", check=0).stdout.split())
        assert f"default {defaults[key]}; config field {key}" in helptext
    b = " ".join(run("benchmark", "--help", check=0).stdout.split())
    for s in ("(default: 0.1)", "(default: 0.6)", "(default: 0.02)", "(default: runs/table1)", "output folder"):
        assert s in b, s


def _values(config_text):
    """The field lines of `dcmwalk config` output as 'key: value', commented out or not, without comments."""
    out = []
    for line in config_text.splitlines():
        if line.startswith("#") or not line.strip():
            continue
        body = line.lstrip()
        indent = line[:len(line) - len(body)]
        if body.startswith("# "):
            body = body[2:]
        out.append(indent + body.split("  #")[0])
    return out


ARCHS = [("mpc", "velocity"), ("mpc", "position"), ("instantaneous", "velocity"), ("instantaneous", "position")]


@pytest.mark.parametrize("dcm,wb", ARCHS)
def test_config_dump_read_back_keeps_every_architectures_presets(tmp_path, dcm, wb):
    # A dump made for the default architecture (mpc + position), read back with --config, resolves to what the
    # chosen architecture runs without it: the dumped file shadows no architecture preset.
    f = tmp_path / "dump.yaml"
    f.write_text(run("config", "--dump", check=0).stdout)
    arch = ["--dcm-controller", dcm, "--wholebody", wb]
    plain = _values(run("config", *arch, check=0).stdout)
    back = _values(run("config", "--config", str(f), *arch, check=0).stdout)
    assert back == plain
    # and a dump made for this architecture reads back to itself without naming it again
    g = tmp_path / "arch.yaml"
    g.write_text(run("config", "--dump", *arch, check=0).stdout)
    assert _values(run("config", "--config", str(g), check=0).stdout) == plain


def test_a_dumped_config_walks_the_instantaneous_velocity_architecture_the_same(tmp_path):
    f = tmp_path / "dump.yaml"
    f.write_text(run("config", "--dump", check=0).stdout)
    common = ["walk", "--dcm-controller", "instantaneous", "--wholebody", "velocity", "--speed", "0.2",
              "--distance", "0.3", "--no-figures", "--quiet"]
    run(*common, "--out", str(tmp_path / "a"), check=0)
    run(*common, "--config", str(f), "--out", str(tmp_path / "b"), check=0)
    a = json.load(open(tmp_path / "a" / "summary.json"))
    b = json.load(open(tmp_path / "b" / "summary.json"))
    for k in ("dcm_error_max_m", "com_error_max_m", "distance_m"):
        assert a[k] == b[k], k


def test_walk_defaults_to_nominal_writes_no_replay_without_video_and_lists_what_it_wrote(tmp_path):
    out = tmp_path / "stand"
    p = run("walk", "--goal", "0", "0", "0", "--set", "scenario.stand_before=0.3", "--out", str(out), check=0)
    s = json.load(open(out / "summary.json"))
    assert s["realism"] == "nominal"
    assert not (out / "model.mjb").exists() and not (out / "qpos.csv").exists()
    wrote = [ln for ln in p.stdout.splitlines() if ln.startswith("wrote ")][-1]
    for name in sorted(os.listdir(out)):
        assert name in wrote, name
    for name in ("log.csv", "summary.json", "report.md", "topview.png", "dcm.png"):
        assert name in wrote


def test_video_without_figures_is_honoured(tmp_path):
    out = tmp_path / "v"
    p = run("walk", "--goal", "0", "0", "0", "--set", "scenario.stand_before=0.3", "--video", "--no-figures",
            "--out", str(out), check=0)
    assert (out / "model.mjb").exists() and (out / "qpos.csv").exists()
    import mujoco
    # The video draws the meshes as decoded (sim.mesh_shapes auto -> full with a replay), not their convex hulls,
    # which a walk without a replay steps with (iCub: 135k mesh vertices, 26k in the hulls).
    assert mujoco.MjModel.from_binary_path(str(out / "model.mjb")).nmeshvert > 100_000
    assert not (out / "report.md").exists()
    assert (out / "video.mp4").exists() or "no video" in p.stderr
    if (out / "video.mp4").exists():
        assert "[video] frame" in p.stderr and "video.mp4" in p.stdout


def test_topview_names_the_feet_and_marks_the_goal_and_joints_have_a_time_axis(tmp_path, monkeypatch):
    import numpy as np
    from dcmwalk import report
    monkeypatch.setattr(report, "_save", lambda fig, path, dpi=110: fig)
    (tmp_path / "config.yaml").write_text("scenario:\n  mode: goal\n  goal_x: 1.0\n  goal_y: 0.5\n  goal_yaw_deg: 90\n")
    t = np.linspace(0, 1, 11)
    log = {"t": t, "dcm_x_des": t, "dcm_y_des": 0 * t, "dcm_x_meas": t, "dcm_y_meas": 0 * t,
           "s_l_knee_des": 0 * t, "s_l_knee_meas": 0 * t, "s_r_knee_des": 0 * t, "s_r_knee_meas": 0 * t}
    steps = {"foot": ["left", "right", "left"], "x": [0.0, 0.1, 0.2], "y": [0.05, -0.05, 0.05], "yaw": [0, 0, 0]}
    fig = report.figure_topview(str(tmp_path), log, steps)
    labels = [t.get_text() for t in fig.axes[0].get_legend().get_texts()]
    assert "left foot" in labels and "right foot" in labels and "goal" in labels, labels
    fig = report.figure_joints(log, str(tmp_path))
    assert all(ax.get_xlabel() == "time [s]" for ax in fig.axes[-2:]), [ax.get_xlabel() for ax in fig.axes]


def test_config_dump_read_back_keeps_another_robots_values(tmp_path):
    # The robot file's config sections (gait limits, CoM height) follow the robot: a dump made for iCub does not
    # impose iCub's gait on another robot.
    f = tmp_path / "dump.yaml"
    f.write_text(run("config", "--dump", check=0).stdout)
    assert "# com_height: 0.53" in f.read_text() and "follows the robot" in f.read_text()
    plain = _values(run("config", "--robot", "talos", check=0).stdout)
    back = _values(run("config", "--config", str(f), "--robot", "talos", check=0).stdout)
    assert back == plain
