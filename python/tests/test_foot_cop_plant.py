"""Each robot's foot CoP loop model (foot_cop.plant_stiffness, K1 of wholebody/foot_cop.hpp: the sole torque per
rad of ankle pitch command in the first tick that sees it) is the plant's own: measured here the way the header
describes it, an open-loop step of +2 mrad on the left ankle pitch command of the standing robot (home posture held
by the position servos, both feet down, `ideal` realism: no delay, no noise), against the robot file's value.
Measured (this test's step): iCub 7420 N m/rad (pitch) / 2980 (roll), Talos 10570 / 9040. The loop model's delay
(foot_cop.plant_delay_ticks, 2) is the plant's too: the same step first shows in the sole torque in the first tick
under `ideal` and in the second under `nominal` and `harsh` (their one-tick actuation delay, sim/sim_params.hpp);
measured, the response in those ticks is 7420 (ideal, tick 1), 4 then 7424 (nominal), 22 then 7445 (harsh) on iCub
and 10573, 140 then 10573, 230 then 10584 on Talos [N m/rad]."""
import re

import numpy as np
import pytest

from dcmwalk import _core

ANKLE_PITCH = {"icub_v2_5": "l_ankle_pitch", "talos": "leg_left_5_joint"}
STEP = 0.002  # rad


def step_response(robot, profile):
    """|d tau_y| / STEP [N m/rad] in the 4 ticks after the step, with the standing robot's torque noise before it."""
    p = _core.Plant(robot=robot, overrides=[f"sim.profile={profile}", "wholebody.mode=position"], seed=0)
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
    for _ in range(4):
        p.step(q, dq)
        d.append(abs(tau_y() - np.mean(before)) / STEP)
    return d, float(np.std(before))


def first_tick_stiffness(robot):
    d, noise = step_response(robot, "ideal")
    assert noise < 0.02 * d[0] * STEP  # the standing robot is still: the step's response stands out
    return d[0]  # under `ideal` the first tick after the command sees it (d = 1)


@pytest.mark.parametrize("robot", sorted(ANKLE_PITCH))
def test_the_robot_files_foot_cop_plant_stiffness_is_the_measured_first_tick_ankle_stiffness(robot):
    dump = _core.resolve_config([], [f"robot={robot}"])  # the config in force (fields left as they come: "# k: v")
    section = dump[dump.index("\nfoot_cop:"):]
    configured = float(re.search(r"plant_stiffness: ([0-9.e+-]+)", section).group(1))
    measured = first_tick_stiffness(robot)
    assert measured == pytest.approx(configured, rel=0.05), (robot, measured, configured)


@pytest.mark.parametrize("robot", sorted(ANKLE_PITCH))
def test_the_loop_models_delay_is_the_tick_in_which_the_plant_first_answers_an_ankle_step(robot):
    dump = _core.resolve_config([], [f"robot={robot}"])
    section = dump[dump.index("\nfoot_cop:"):]
    configured = int(re.search(r"plant_delay_ticks: ([0-9]+)", section).group(1))  # for the command default, nominal

    def first_answer(profile):  # the first tick whose response reaches half the first-tick stiffness
        d, _ = step_response(robot, profile)
        return 1 + next(i for i, x in enumerate(d) if x > 0.5 * first_tick_stiffness(robot))

    assert first_answer("ideal") == 1
    assert first_answer("nominal") == configured == 2
    assert first_answer("harsh") == 2
