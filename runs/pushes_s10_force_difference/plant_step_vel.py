"""Open-loop step of the feet's height offset dz on the standing robot, everything else closed (controller with
force-difference control off): the joint direction of dz from a controller with it on, fed the same sensors."""
import sys, numpy as np
from dcmwalk import _core
prof = sys.argv[1] if len(sys.argv) > 1 else "nominal"
arch = sys.argv[2:] if len(sys.argv) > 2 else []
DELTA = float(__import__("os").environ.get("DELTA", "20e-6"))
base = [f"sim.profile={prof}", "wholebody.mode=velocity"] + arch
def fz(s): return s["wrench_left"][2] - s["wrench_right"][2]
P1 = _core.Plant(overrides=base, seed=0); P2 = _core.Plant(overrides=base, seed=0)
A1 = _core.WalkingController(overrides=base); A2 = _core.WalkingController(overrides=base)
B = _core.WalkingController(overrides=base + ["foot_cop.force_difference=true", "foot_cop.force_difference_gain=1e-6", "foot_cop.force_difference_plant_stiffness=1000"])
q0 = np.array(P1.home_posture); z = np.zeros_like(q0)
P1.step(q0, z); P2.step(q0, z)
v = None; vdq = None
resp = []
def ctl(c, s): return c.step(s["t"], s["q_joints"], s["dq_joints"], s["imu_quat"], s["imu_gyro"], s["wrench_left"], s["wrench_right"], s["imu_acc"])
for k in range(350):
    s1, s2 = P1.sensors(), P2.sensors()
    q1, dq1 = ctl(A1, s1); q2, dq2 = ctl(A2, s2)
    qb, dqb = ctl(B, s1)
    dzb = B.state()["force_difference_dz"]
    rate = (dzb - globals().get("prev", 0.0)) / 0.01; globals()["prev"] = dzb
    if v is None and k > 100 and abs(rate) > 1e-7 and k > 150:
        v = (np.array(dqb) - np.array(dq1)) / rate
        names = P1.joint_names
        print("v per m of dz:", {names[i]: round(float(v[i]), 2) for i in np.argsort(-np.abs(v))[:8]})
    if v is not None and k >= 250:
        dq2 = np.array(dq2) + (v * DELTA / 0.01 if k == 250 else 0.0)
    if k >= 240:
        resp.append(((fz(s2) - fz(s1)) / DELTA, (s2["zmp"][1] - s1["zmp"][1]) / DELTA, (P2.com_position()[1]-P1.com_position()[1])/DELTA))
    P1.step(q1, dq1); P2.step(q2, dq2)
r = np.array(resp)
print(prof, arch, "d(fL-fR)/d(dz) [1e6 N/m], ticks from the command (index 0 = the first tick after it):")
print(np.round(r[10:40,0] / 1e6, 3)); print("zmp_y per dz [m/m]", np.round(r[10:60,1], 2)); print("com_y per dz [m/m]", np.round(r[10:60,2], 3)); print("com y, zmp y at the end", r[-1,2], r[-1,1])
