"""Every exception the C++ core can throw reaches the user as one message and an exit status, never a traceback:
2 bad input (ConfigError, PlanError, a YAML parse error), 1 a failed run (an invariant that failed, a file that
cannot be written, anything else)."""
import json
import os
import subprocess
import sys

import pytest

DCMWALK = [sys.executable, "-m", "dcmwalk.cli"]


def run(*args, env=None, timeout=300):
    e = dict(os.environ, **(env or {}))
    e.pop("DCMWALK_TRACEBACK", None)
    return subprocess.run(DCMWALK + list(args), capture_output=True, text=True, timeout=timeout, env=e)


def assert_clean(p, status, *says):
    assert p.returncode == status, f"exit {p.returncode}\nstdout:\n{p.stdout}\nstderr:\n{p.stderr}"
    assert "Traceback" not in p.stderr and "Traceback" not in p.stdout, p.stderr
    err = p.stderr.strip().splitlines()
    assert err and err[-1].startswith("dcmwalk: "), p.stderr
    for s in says:
        assert s in p.stderr, p.stderr


# The hidden hook (cli.main, DCMWALK_TEST_RAISE) throws each kind of exception from C++ (bindings.cpp).
@pytest.mark.parametrize("kind,status,says", [
    ("config", 2, ["dcmwalk: error: scenario.speed: expected"]),
    ("plan", 2, ["dcmwalk: error: scenario.goal_x: expected"]),
    ("yaml", 2, ["dcmwalk: error: invalid YAML", "a test parse error"]),
    ("check", 1, ["dcmwalk: internal error", "invariant 'kind.empty()' failed: a test invariant"]),
    ("runtime", 1, ["dcmwalk: error: the run failed: RunError: cannot write /test/path"]),
    ("bad_alloc", 1, ["dcmwalk: error: the run failed:"]),
    ("other", 1, ["dcmwalk: error: the run failed:"]),  # not a std::exception: nanobind's SystemError
])
def test_every_exception_type_of_the_core_maps_to_a_message_and_an_exit_status(kind, status, says):
    assert_clean(run("config", env={"DCMWALK_TEST_RAISE": kind}), status, *says)


def test_exception_types_keep_their_python_classes():
    from dcmwalk import _core
    for kind, cls in [("config", _core.ConfigError), ("plan", _core.PlanError), ("yaml", _core.ConfigError),
                      ("check", _core.InternalError), ("runtime", _core.RunError)]:
        with pytest.raises(cls):
            _core._raise_for_test(kind)
    assert issubclass(_core.ConfigError, ValueError) and issubclass(_core.InternalError, RuntimeError)
    assert not issubclass(_core.InternalError, _core.ConfigError)


def test_out_that_cannot_be_written_is_bad_input_naming_out(tmp_path):
    blocker = tmp_path / "a_file"
    blocker.write_text("x")
    for cmd in (["plan"], ["sim", "--stand", "0.1"], ["walk", "--no-figures", "--quiet"]):
        assert_clean(run(*cmd, "--out", str(blocker / "run")), 2, "--out", str(blocker / "run"))


def test_broken_yaml_and_a_missing_file_are_bad_input(tmp_path):
    bad = tmp_path / "bad.yaml"
    bad.write_text("planner: {step_length_max: [0.3\n")
    assert_clean(run("config", "--config", str(bad)), 2, str(bad))
    assert_clean(run("config", "--config", str(tmp_path / "none.yaml")), 2, "--config")
    assert_clean(run("config", "--set", "planner.step_length_max=[0.3"), 2, "planner.step_length_max")


@pytest.mark.parametrize("name", ["model.mjb", "qpos.csv"])
def test_a_replay_file_that_cannot_be_written_fails_the_run_with_its_path(tmp_path, name):
    # saveModel and the qpos.csv writer throw (std::runtime_error -> RunError -> status 1) when their file cannot be
    # written (here a folder stands in its place).
    out = tmp_path / "run"
    (out / name).mkdir(parents=True)
    p = run("walk", "--goal", "0", "0", "0", "--set", "scenario.save_replay=true", "--no-figures", "--quiet",
            "--out", str(out))
    assert_clean(p, 1, "cannot write", str(out / name))


def test_a_config_error_in_a_reused_folder_does_not_redraw_the_previous_runs_figures(tmp_path):
    out = tmp_path / "reused"
    out.mkdir()
    # The previous run's files (a stand-in: the figures must not be drawn from them at all).
    (out / "log.csv").write_text("t,dcm_x_des\n0,0\n")
    (out / "summary.json").write_text(json.dumps({"fell": False}))
    before = sorted(os.listdir(out)), (out / "summary.json").stat().st_mtime_ns
    assert_clean(run("walk", "--set", "planner.step_length_max=-1", "--out", str(out)), 2,
                 "planner.step_length_max")
    assert (sorted(os.listdir(out)), (out / "summary.json").stat().st_mtime_ns) == before


def test_the_exit_status_of_the_osqp_bench_is_not_ignored(monkeypatch):
    from dcmwalk import bench_osqp, cli
    monkeypatch.setattr(cli, "_bin", lambda name: "/bin/true")
    monkeypatch.setattr(cli.subprocess, "call", lambda argv: 0)
    for status in (0, 1):
        monkeypatch.setattr(bench_osqp, "main", lambda argv=(), s=status: s)
        assert cli.main(["bench", "mpc"]) == status


def test_a_replan_refused_mid_walk_fails_the_run_with_status_1_not_2_and_says_why_under_quiet(tmp_path):
    # Issue 12: a command the planner refuses during the walk is a failed run, not bad input. Here the right F/T
    # sensor drops out at 4 s, the safe stop stands the robot (4.06 s), and the scenario's speed change at walk
    # time 5 s is refused by the stopped controller. --quiet silences the progress and the summary, not the reason.
    out = tmp_path / "run"
    p = run("walk", "--quiet", "--no-figures", "--distance", "2", "--set", "scenario.faults.ft_time=4",
            "--set", "scenario.faults.ft_mode=dropout", "--set", "scenario.faults.ft_foot=right",
            "--set", "scenario.change_time=5", "--set", "scenario.change_speed=0.1", "--out", str(out))
    assert p.returncode == 1, p.stderr
    assert "Traceback" not in p.stderr and "run failed: replan failed: safe_stop" in p.stderr, p.stderr
    assert "takes no new command until it is reset" in p.stderr and "s simulated" not in p.stderr, p.stderr
    s = json.load(open(out / "summary.json"))
    assert s["failed"] and not s["fell"] and s["safe_stop"]
