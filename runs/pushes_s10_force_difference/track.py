"""How well the measured normal-force split follows the desired one in the double supports of a plain walk."""
import sys, numpy as np
from dcmwalk import _core
def run(g, arch, T=10.0, seed=0):
    dcm, wb = arch.split("+")
    ov = [f"dcm_controller.type={dcm}", f"wholebody.mode={wb}", "foot_cop.force_difference=true",
          f"foot_cop.force_difference_gain={g}", "sim.profile=nominal"]
    p = _core.Plant(overrides=ov, seed=seed); c = _core.WalkingController(overrides=ov)
    q = np.array(p.home_posture); p.step(q, np.zeros_like(q))
    rows = []
    for k in range(int(T / c.dt)):
        s = p.sensors()
        if k == 100: c.set_command(speed=0.2, duration=6.0)
        qd, dqd = c.step(s["t"], s["q_joints"], s["dq_joints"], s["imu_quat"], s["imu_gyro"], s["wrench_left"], s["wrench_right"], s["imu_acc"])
        st = c.state()
        rows.append((st["walking"], st["force_difference_active"], st["force_difference_des"], st["force_difference_meas"], st["force_difference_dz"]))
        if not p.step(qd, dqd): print("fell"); break
    r = np.array(rows, dtype=float)
    m = (r[:, 0] > 0) & (r[:, 1] > 0)
    e = r[m, 3] - r[m, 2]
    print(f"{arch} gain {g}: walking double-support ticks {m.sum()}, |df_meas - df_des| RMS {np.sqrt(np.mean(e**2)):.1f} N, mean abs {np.mean(np.abs(e)):.1f} N, |dz| max {1e6*np.abs(r[:,4]).max():.1f} um")
G = ("6e-6", "1e-5")
for arch in sys.argv[1:]:
    for g in G:
        run(g, arch)
