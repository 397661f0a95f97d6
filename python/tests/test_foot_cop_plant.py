"""Each robot's foot CoP loop model (foot_cop.plant_stiffness, K1 of wholebody/foot_cop.hpp: the sole torque per
rad of ankle pitch command in the first tick that sees it) is the plant's own: measured here the way the header
describes it, an open-loop step of +2 mrad on the left ankle pitch command of the standing robot (home posture held
by the position servos, both feet down, `ideal` realism: no delay, no noise), against the robot file's value.
Measured (this test's step): iCub 7420 N m/rad (pitch) / 2980 (roll), Talos 10570 / 9040."""
import re

import numpy as np
import pytest

from dcmwalk import _core

ANKLE_PITCH = {"icub_v2_5": "l_ankle_pitch", "talos": "leg_left_5_joint"}
STEP = 0.002  # rad


def first_tick_stiffness(robot):
    p = _core.Plant(robot=robot, overrides=["sim.profile=ideal", "wholebody.mode=position"], seed=0)
    q = np.array(p.home_posture)
    dq = np.zeros_like(q)
    for _ in range(200):  # 2 s: settle on the floor
        assert p.step(q, dq)

    def tau_y():
        return float(np.asarray(p.sensors()["wrench_left"])[4])  # torque about the sole's y axis [N m]

    before = []
    for _ in range(20):
        p.step(q, dq)
        before.append(tau_y())
    q[list(p.joint_names).index(ANKLE_PITCH[robot])] += STEP
    d = []
    for _ in range(3):
        p.step(q, dq)
        d.append(abs(tau_y() - np.mean(before)) / STEP)
    assert np.std(before) < 0.02 * d[0] * STEP  # the standing robot is still: the step's response stands out
    return d[0]  # under `ideal` the first tick after the command sees it (d = 1)


@pytest.mark.parametrize("robot", sorted(ANKLE_PITCH))
def test_the_robot_files_foot_cop_plant_stiffness_is_the_measured_first_tick_ankle_stiffness(robot):
    dump = _core.resolve_config([], [f"robot={robot}"])  # the config in force (fields left as they come: "# k: v")
    section = dump[dump.index("\nfoot_cop:"):]
    configured = float(re.search(r"plant_stiffness: ([0-9.e+-]+)", section).group(1))
    measured = first_tick_stiffness(robot)
    assert measured == pytest.approx(configured, rel=0.05), (robot, measured, configured)
