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


# Foot force-difference control (foot_cop.force_difference, wholebody/foot_cop.hpp): the loop model's k_z
# (force_difference_plant_stiffness) and d (force_difference_plant_delay_ticks) are the plant's answer to an offset
# step: the standing robot held by the controller with the loop off, DZ added to its joint command along the IK's
# own joint direction of the offset (from a controller with the loop on fed the same sensors), against the same run
# without it (same seed, so the same noise). Measured on iCub: 0, -0.42, -2.45, -3.41, -1.58 (x 1e6 N/m) in ticks 1-5
# under nominal, -0.39, -4.45, -1.41 in ticks 1-3 under ideal: k_z the largest answer, d the first tick with half of it.
DZ = 20e-6  # m


def offset_step_response(profile, ticks=8):
    """d(f_L - f_R) / DZ [N/m] in the ticks 1..ticks after the offset enters the joint command."""
    base = [f"sim.profile={profile}", "wholebody.mode=position"]
    p1, p2 = _core.Plant(overrides=base, seed=0), _core.Plant(overrides=base, seed=0)
    a1, a2 = _core.WalkingController(overrides=base), _core.WalkingController(overrides=base)
    b = _core.WalkingController(overrides=base + ["foot_cop.force_difference=true",
                                                  "foot_cop.force_difference_gain=1e-6"])
    q0 = np.array(p1.home_posture)
    p1.step(q0, np.zeros_like(q0))
    p2.step(q0, np.zeros_like(q0))

    def tick(c, s):
        return c.step(s["t"], s["q_joints"], s["dq_joints"], s["imu_quat"], s["imu_gyro"], s["wrench_left"],
                      s["wrench_right"], s["imu_acc"])

    def df(s):
        return float(s["wrench_left"][2] - s["wrench_right"][2])

    v, out, k_step = None, [], 250
    for k in range(k_step + ticks + 1):
        s1, s2 = p1.sensors(), p2.sensors()
        if k > k_step:
            out.append((df(s2) - df(s1)) / DZ)
        q1, dq1 = tick(a1, s1)
        q2, dq2 = tick(a2, s2)
        qb, _ = tick(b, s1)
        dz = b.state()["force_difference_dz"]
        if v is None and k > 100 and abs(dz) > 2e-7:
            v = (np.array(qb) - np.array(q1)) / dz  # the IK's joint direction of the offset [rad/m]
        if k >= k_step:
            assert v is not None
            q2 = np.array(q2) + v * DZ
        assert p1.step(q1, dq1) and p2.step(q2, dq2)
    return out


def test_the_force_difference_loop_model_is_the_plants_answer_to_an_offset_step():
    dump = _core.resolve_config([], ["robot=icub_v2_5"])
    section = dump[dump.index("\nfoot_cop:"):]
    k_z = float(re.search(r"force_difference_plant_stiffness: ([0-9.e+-]+)", section).group(1))
    d = int(re.search(r"force_difference_plant_delay_ticks: ([0-9]+)", section).group(1))
    nominal = offset_step_response("nominal")
    # the offset that presses the left foot less (dz > 0) takes force off it: every early answer is negative
    assert all(x <= 0 for x in nominal[:4]), nominal
    peak = float(np.max(np.abs(nominal)))
    assert peak == pytest.approx(k_z, rel=0.05), (nominal, k_z)  # k_z: the largest answer

    def first_half(r):  # the first tick whose answer reaches half the largest one
        return 1 + next(i for i, x in enumerate(r) if abs(x) >= 0.5 * max(abs(y) for y in r))

    assert first_half(nominal) == d == 3, nominal
    # way 2: under ideal (no actuation delay) the answer comes one tick sooner, its largest within 35 % of k_z
    ideal = offset_step_response("ideal")
    assert first_half(ideal) == d - 1, ideal
    assert max(abs(x) for x in ideal) < 1.35 * k_z, ideal
