"""The walking controller as a component, as a user drives it: the C++ example built against the installed CMake
package, the Python bindings (WalkingController, Plant) in a Python loop, and examples/python_loop.py on its own
MuJoCo model. The C++ loop and the Python loop over the same plant and controller must walk the same distance
(two front ends, one computation)."""
import json
import os
import re
import subprocess
import sys
from pathlib import Path

import numpy as np
import pytest

import dcmwalk

ROOT = Path(__file__).resolve().parents[2]
BUILD = ROOT / "build" / "py"  # the build scripts/setup made (the one the installed module comes from)
LOCK = os.environ.get("DCMWALK_SETUP_LOCK", "/tmp/dcmwalk-setup.lock")  # scripts/setup holds it while it rebuilds
WALKED = re.compile(r"walked (-?[0-9.]+) m .*fell: (\w+)")


def walked(text):
    m = WALKED.search(text)
    assert m, text
    return float(m.group(1)), m.group(2)


@pytest.fixture(scope="module")
def cpp_example(tmp_path_factory):
    """Installs the dev component of build/py into a temporary prefix, builds examples/cpp against it, runs it.
    The layer libraries are brought up to date with the headers first (a no-op after scripts/setup)."""
    tmp = tmp_path_factory.mktemp("cpp_example")
    prefix, build = tmp / "prefix", tmp / "build"
    # The same build of the module (_core, copied next to the prefix) walks the Python loop of the cross-check.
    core = tmp / "core"
    pkg = core / "dcmwalk"
    pkg.mkdir(parents=True)
    src = ROOT / "python" / "dcmwalk"
    install = (f"cmake --build '{BUILD}' --target dcmwalk_app _core -j2 && "
               f"cmake --install '{BUILD}' --component dev --prefix '{prefix}' && "
               f"cp '{BUILD}'/_core*.so '{src}/__init__.py' '{pkg}' && cp -r '{src}/data' '{pkg}'")
    p = subprocess.run(["flock", LOCK, "sh", "-c", install], capture_output=True, text=True, timeout=1200)
    assert p.returncode == 0, p.stdout + p.stderr
    cfg = subprocess.run(["cmake", "-S", str(ROOT / "examples" / "cpp"), "-B", str(build), "-G", "Ninja",
                          "-DCMAKE_BUILD_TYPE=Release", f"-DCMAKE_PREFIX_PATH={prefix}"],
                         capture_output=True, text=True, timeout=120)
    assert cfg.returncode == 0, cfg.stdout + cfg.stderr
    b = subprocess.run(["cmake", "--build", str(build), "-j2"], capture_output=True, text=True, timeout=600)
    assert b.returncode == 0, b.stdout + b.stderr
    env = dict(os.environ)
    env.pop("DCMWALK_DATA_DIR", None)  # the example must find the installed robot configs itself
    run = subprocess.run([str(build / "walk_example"), "--walk-time", "3"], capture_output=True, text=True,
                         timeout=300, env=env)
    return prefix, run, core


def test_cpp_example_builds_against_the_installed_package_and_walks(cpp_example):
    prefix, run, _ = cpp_example
    assert run.returncode == 0, run.stdout + run.stderr
    distance, fell = walked(run.stdout)
    assert fell == "no"
    assert 0.45 < distance < 0.75, run.stdout  # 3 s at 0.2 m/s
    assert (prefix / "lib" / "cmake" / "dcmwalk" / "dcmwalkConfig.cmake").exists()
    assert (prefix / "include" / "dcmwalk" / "controller" / "walking_controller.hpp").exists()
    assert (prefix / "share" / "dcmwalk" / "data" / "robots" / "icub_v2_5.yaml").exists()


def test_wheel_install_carries_no_development_files():
    manifest = (BUILD / "install_manifest.txt").read_text().split()
    assert manifest, "build/py has no install manifest"
    dev = [f for f in manifest if f.endswith((".a", ".hpp", ".cmake"))]
    assert not dev, dev


def python_loop_over_plant(core=dcmwalk, walk_time=3.0, stand_before=1.0, stand_after=1.0):
    """The loop of examples/cpp/main.cpp through the Python bindings (of the module `core`)."""
    ctrl, plant = core.WalkingController(), core.Plant(seed=0)
    ctrl.reset(left_sole=plant.left_sole_pose())
    x0 = plant.base_position()[0]
    tick, t_end, commanded, states = 0, stand_before + walk_time + 30.0, False, []
    while tick * ctrl.dt < t_end:
        t = tick * ctrl.dt
        if not commanded and t >= stand_before - 1e-9:
            ctrl.set_command(speed=0.2, yaw_rate=0.0, duration=walk_time)
            commanded = True
        s = plant.sensors()
        q, dq = ctrl.step(t, s["q_joints"], s["dq_joints"], s["imu_quat"], s["imu_gyro"], s["wrench_left"],
                          s["wrench_right"], imu_acc=s["imu_acc"])  # as app::readSensors, the C++ loop
        if commanded and ctrl.started:
            t_end = min(t_end, ctrl.plan_end_time + stand_after)
        states.append(ctrl.state())
        tick += 1
        if not plant.step(q, dq):
            break
    return plant.base_position()[0] - x0, plant, states


CROSS_CHECK = """
import json, sys
sys.path.insert(0, sys.argv[1])
import dcmwalk
sys.path.insert(0, sys.argv[2])
from test_examples import python_loop_over_plant
distance, plant, _ = python_loop_over_plant(dcmwalk)
print(json.dumps({"distance": distance, "fell": plant.fell}))
"""


def test_python_bindings_walk_the_same_distance_as_the_cpp_loop(cpp_example):
    _, run, core = cpp_example
    cpp_distance, _ = walked(run.stdout)
    # The module of the same build as the C++ example's libraries (other sessions may rebuild the tree meanwhile).
    p = subprocess.run([sys.executable, "-c", CROSS_CHECK, str(core), str(Path(__file__).parent)],
                       capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stdout + p.stderr
    same_build = json.loads(p.stdout.splitlines()[-1])
    assert not same_build["fell"]
    # Same controller, same plant, same schedule: the same walk (the C++ example prints 6 significant digits).
    assert same_build["distance"] == pytest.approx(cpp_distance, abs=2e-6)
    # The installed module: the same loop, with the references and estimates it reports.
    distance, plant, states = python_loop_over_plant()
    assert not plant.fell, plant.fall_reason
    assert distance > 0.45
    walking = [s for s in states if s["walking"]]
    assert walking and {s["phase"] for s in walking} >= {"left_stance", "right_stance", "double_support"}
    # The state's estimates follow its references while walking (the paper's DCM bound is 5 cm).
    dcm_err = max(np.linalg.norm(s["dcm_meas"] - s["dcm_ref"]) for s in walking)
    assert dcm_err < 0.05
    assert all(s["ik_status"] in ("ok", "relaxed") for s in states)
    assert states[-1]["tick_times_us"]["total"] > 0


def test_step_names_the_input_of_the_wrong_size():
    ctrl = dcmwalk.WalkingController()
    n = len(ctrl.joint_names)
    good = dict(q_joints=ctrl.home_posture, dq_joints=np.zeros(n), imu_quat=np.array([1.0, 0, 0, 0]),
                imu_gyro=np.zeros(3), wrench_left=np.zeros(6), wrench_right=np.zeros(6))
    for name, bad in (("q_joints", np.zeros(n - 1)), ("imu_quat", np.zeros(3)), ("wrench_right", np.zeros(5)),
                      ("imu_acc", np.zeros(2))):
        with pytest.raises(dcmwalk.ConfigError, match=name):
            ctrl.step(0.0, **{**good, name: bad})
    q_des, dq_des = ctrl.step(0.0, **good)
    assert q_des.shape == (n,) and dq_des.shape == (n,)


def test_set_command_refuses_a_goal_with_a_velocity():
    ctrl = dcmwalk.WalkingController()
    with pytest.raises(dcmwalk.ConfigError, match="goal"):
        ctrl.set_command(speed=0.1, goal=(1.0, 0.0, 0.0))


def test_unknown_robot_is_a_config_error_naming_robot():
    with pytest.raises(dcmwalk.ConfigError, match="robot"):
        dcmwalk.WalkingController(robot="no_such_robot")
    with pytest.raises(ValueError):
        dcmwalk.Plant(robot="no_such_robot")


def test_python_loop_example_walks_forward_on_its_own_mujoco_model():
    p = subprocess.run([sys.executable, str(ROOT / "examples" / "python_loop.py"), "--distance", "0.6"],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    distance, fell = walked(p.stdout)
    assert fell == "no"
    assert distance > 0.45, p.stdout  # 0.6 m commanded
