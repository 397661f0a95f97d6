"""Failures the fuzz test (test_fuzz.py) found, kept as regression tests: each input ends in a clear error (exit 2,
one line naming the file or field) or a valid run, never a traceback."""
import os
import subprocess
import sys

import pytest

DCMWALK = [sys.executable, "-m", "dcmwalk.cli"]


def run(*args):
    env = dict(os.environ)
    env.pop("DCMWALK_TRACEBACK", None)
    return subprocess.run(DCMWALK + list(args), capture_output=True, text=True, timeout=120, env=env)


def assert_error(p, *says):
    assert p.returncode == 2, f"exit {p.returncode}\n{p.stdout}\n{p.stderr}"
    assert "Traceback" not in p.stderr
    last = p.stderr.strip().splitlines()[-1]
    assert last.startswith("dcmwalk: error: "), p.stderr
    for s in says:
        assert s in last, last


# case(0, 63): a YAML key that is a list escaped as "yaml-cpp: bad conversion" (RuntimeError, a traceback)
@pytest.mark.parametrize("text", ["? [a, b]\n: c\n", "planner:\n  ? {x: 1}\n  : 2\n"])
def test_a_config_file_whose_key_is_not_a_name_is_refused_naming_the_file_and_line(tmp_path, text):
    f = tmp_path / "c.yaml"
    f.write_text(text)
    assert_error(run("config", "--config", str(f)), str(f), "as a key")


def test_a_set_value_whose_key_is_not_a_name_is_refused_naming_the_field():
    assert_error(run("config", "--set", "planner={? [a, b] : c}"), "planner", "as a key")


# case(0, 199): `plan --out ''` escaped as FileNotFoundError from os.makedirs
def test_an_empty_out_is_refused_naming_out():
    assert_error(run("plan", "--out", ""), "--out")


# case(0, 232): `--robot DIR` escaped as std::ios_base::failure ("basic_filebuf::underflow"); `--config DIR` read as
# an empty config
def test_a_folder_as_robot_or_config_file_is_refused(tmp_path):
    assert_error(run("config", "--robot", str(tmp_path)), "robot", str(tmp_path))
    assert_error(run("config", "--config", str(tmp_path)), "--config", str(tmp_path))


def test_a_robot_file_whose_key_is_not_a_name_is_refused_naming_it(tmp_path):
    from dcmwalk import _core
    import os as _os
    src = _os.path.join(_os.path.dirname(_core.__file__), "data", "robots", "icub_v2_5.yaml")
    if not _os.path.exists(src):
        src = _os.path.join(_os.path.dirname(__file__), "..", "dcmwalk", "data", "robots", "icub_v2_5.yaml")
    f = tmp_path / "r.yaml"
    f.write_text(open(src).read() + "? [a, b]\n: c\n")
    assert_error(run("config", "--robot", str(f)), str(f))


# case(1, 38): `--set sim.position_kd='1e3'x` was read as 1e3 (trailing text after a YAML scalar ignored)
@pytest.mark.parametrize("value", ["'1e3'x", "[1, 2]x", "1, 2"])
def test_a_set_value_with_trailing_text_is_refused_naming_the_field(value):
    assert_error(run("config", "--set", f"sim.position_kd={value}"), "sim.position_kd")


def test_set_values_still_read_as_before():
    from dcmwalk import _core
    for a in ("planner.step_length_max=0.3", "scenario.push_force=[0, 20, 0]", "scenario.push_force=[1,2,3]",
              "scenario.push_body=chest", "planner.step_length_max=0.3  # a comment", "scenario.push_body='chest'"):
        _core.resolve_config([], [a], [])


# case(7, 35): a 5000-character robot name (or config path) made std::filesystem throw "File name too long"
# (std::filesystem_error -> RunError, status 1)
def test_a_name_too_long_for_a_path_is_bad_input():
    long = "x" * 5000
    assert_error(run("config", "--robot", long), "robot")
    assert_error(run("config", "--config", long), "--config")


# case(0, 9577) of the long run: the same name from the config file gave a one-line error of 5000 characters, longer
# than the fuzz driver keeps of stderr (4000), which then saw no error line; a long value is echoed abbreviated
def test_an_unknown_robot_with_a_huge_name_gives_a_short_error_line_that_names_it(tmp_path):
    f = tmp_path / "c.yaml"
    f.write_text("robot: " + "x" * 5000 + "\n")
    p = run("config", "--config", str(f))
    assert_error(p, "robot: unknown robot 'xxxx", "(5000 characters)", "known: ")
    assert len(p.stderr.strip().splitlines()[-1]) < 400
