"""Per-architecture sections of config files and presets (`architectures: {<type>_<mode>: sections}`, as in robot
files; app/config.cpp architectureLayer): merged right above the file's own sections, for the architecture in force
only, and what they set is the same as the same value given by --set for that architecture."""
import os
import subprocess
import sys

import pytest

DCMWALK = [sys.executable, "-m", "dcmwalk.cli"]
ARCHS = [("mpc", "velocity"), ("mpc", "position"), ("instantaneous", "velocity"), ("instantaneous", "position")]


def run(*args, check=None):
    p = subprocess.run(DCMWALK + list(args), capture_output=True, text=True, timeout=600)
    if check is not None:
        assert p.returncode == check, f"exit {p.returncode}\nstdout:\n{p.stdout}\nstderr:\n{p.stderr}"
    return p


def values(config_text):
    """key -> (value text, origin note) of the field lines of `dcmwalk config`, commented out or not."""
    out, path = {}, []
    for line in config_text.splitlines():
        if line.startswith("#") or not line.strip():
            continue
        body = line.lstrip()
        depth = (len(line) - len(body)) // 2
        if body.startswith("# "):
            body = body[2:]
        field, _, comment = body.partition("  #")
        key, _, value = field.partition(":")
        path = path[:depth] + [key.strip()]
        if value.strip():
            out[".".join(path)] = (value.strip(), comment)
    return out


def arch_args(dcm, wb):
    return ["--dcm-controller", dcm, "--wholebody", wb]


CFG = """planner:
  swing_height: 0.031
architectures:
  instantaneous_velocity:
    zmp_com:
      walking:
        k_zmp: [0.9, 0.8]
    planner:
      swing_height: 0.033
"""


@pytest.mark.parametrize("dcm,wb", ARCHS)
def test_a_files_architecture_section_applies_to_that_architecture_only_as_by_set(tmp_path, dcm, wb):
    f = tmp_path / "c.yaml"
    f.write_text(CFG)
    got = values(run("config", "--config", str(f), *arch_args(dcm, wb), check=0).stdout)
    sets = ["--set", "planner.swing_height=0.031"]
    if (dcm, wb) == ("instantaneous", "velocity"):  # the section's values, above the file's own
        sets = ["--set", "zmp_com.walking.k_zmp=[0.9,0.8]", "--set", "planner.swing_height=0.033"]
    want = values(run("config", *sets, *arch_args(dcm, wb), check=0).stdout)
    assert {k: v for k, (v, _) in got.items()} == {k: v for k, (v, _) in want.items()}
    if (dcm, wb) == ("instantaneous", "velocity"):
        assert got["zmp_com.walking.k_zmp"][0] == "[0.9, 0.8]"
        assert f"from: {f}:7 (architectures.instantaneous_velocity)" in got["zmp_com.walking.k_zmp"][1]
        assert got["planner.swing_height"][0] == "0.033"
    else:  # the architecture's own gains: its preset's (or the default) as without the file
        plain = values(run("config", *arch_args(dcm, wb), check=0).stdout)
        assert got["zmp_com.walking.k_zmp"][0] == plain["zmp_com.walking.k_zmp"][0] != "[0.9, 0.8]"
        assert f"from: {f}:2" in got["planner.swing_height"][1]


def test_a_later_file_and_set_override_an_earlier_files_architecture_section(tmp_path):
    f, g = tmp_path / "c.yaml", tmp_path / "d.yaml"
    f.write_text(CFG)
    g.write_text("zmp_com:\n  walking:\n    k_zmp: [0.7, 0.7]\n")
    iv = arch_args("instantaneous", "velocity")
    got = values(run("config", "--config", str(f), "--config", str(g), *iv, check=0).stdout)
    assert got["zmp_com.walking.k_zmp"][0] == "[0.7, 0.7]" and got["planner.swing_height"][0] == "0.033"
    got = values(run("config", "--config", str(f), "--set", "zmp_com.walking.k_zmp=[0.5,0.5]", *iv, check=0).stdout)
    assert got["zmp_com.walking.k_zmp"][0] == "[0.5, 0.5]"


def test_the_architecture_of_a_section_is_chosen_by_the_command_line_after_the_file(tmp_path):
    # the file chooses mpc + velocity, the command line instantaneous: the instantaneous_velocity section applies
    f = tmp_path / "c.yaml"
    f.write_text(CFG + "dcm_controller:\n  type: mpc\nwholebody:\n  mode: velocity\n")
    got = values(run("config", "--config", str(f), check=0).stdout)
    assert got["planner.swing_height"][0] == "0.031"
    got = values(run("config", "--config", str(f), "--dcm-controller", "instantaneous", check=0).stdout)
    assert got["planner.swing_height"][0] == "0.033"


@pytest.mark.parametrize("text,named", [
    ("architectures:\n  mpc_torque:\n    planner:\n      swing_height: 0.03\n", "architectures.mpc_torque"),
    ("architectures:\n  mpc_velocity:\n    zmp_com:\n      walkin:\n        k_zmp: [1, 1]\n", "walkin"),
    ("architectures:\n  mpc_velocity:\n    planner:\n      swing_heigth: 0.03\n", "swing_heigth"),
    ("architectures:\n  instantaneous_position:\n    dcm_controller:\n      type: mpc\n", "dcm_controller.type"),
    ("architectures:\n  mpc_position:\n    robot: talos\n", "robot: chooses"),
    ("architectures: [mpc_velocity]\n", "architectures: expected a map"),
])
def test_an_unknown_architecture_or_field_in_an_architecture_section_is_refused_naming_it(tmp_path, text, named):
    # refused whichever architecture is in force (here the default, mpc + position)
    f = tmp_path / "bad.yaml"
    f.write_text(text)
    p = run("config", "--config", str(f), check=2)
    assert named in p.stderr and str(f) in p.stderr, p.stderr


def test_fast_gait_sets_its_zmp_com_gains_for_instantaneous_velocity_only():
    # the preset's section (data/presets/fast_gait.yaml) gives what --set gives that architecture; the other three
    # keep their own gains (their presets' or the defaults)
    for dcm, wb in ARCHS:
        got = values(run("config", "--preset", "fast_gait", *arch_args(dcm, wb), check=0).stdout)
        plain = values(run("config", *arch_args(dcm, wb), check=0).stdout)
        if (dcm, wb) == ("instantaneous", "velocity"):
            by_set = values(run("config", "--preset", "fast_gait", "--set", "zmp_com.walking.k_zmp=[0.8,0.8]",
                                "--set", "zmp_com.walking.k_com=[4.8,4.8]", *arch_args(dcm, wb), check=0).stdout)
            assert {k: v for k, (v, _) in got.items()} == {k: v for k, (v, _) in by_set.items()}
            for k, v in (("zmp_com.walking.k_zmp", "[0.8, 0.8]"), ("zmp_com.walking.k_com", "[4.8, 4.8]")):
                assert got[k][0] == v != plain[k][0], k
                assert "fast_gait.yaml" in got[k][1] and "architectures.instantaneous_velocity" in got[k][1]
        else:
            for k in ("zmp_com.walking.k_zmp", "zmp_com.walking.k_com"):
                assert got[k][0] == plain[k][0], (dcm, wb, k)
