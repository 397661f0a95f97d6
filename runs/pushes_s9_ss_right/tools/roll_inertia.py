"""Roll momentum iCub can build: per joint, the centroidal roll momentum per rad/s with the right (stance) sole fixed
(base velocity solved from the stance-foot constraint), times the joint's range from home; DCM shift I theta/(m z)."""
import numpy as np, pinocchio as pin
urdf = "/work/main/.venv/share/iCub/robots/iCubGazeboV2_5/model.urdf"
m = pin.buildModelFromUrdf(urdf, pin.JointModelFreeFlyer()); d = m.createData()
names = ["torso_pitch","torso_roll","torso_yaw","l_shoulder_pitch","l_shoulder_roll","l_shoulder_yaw","l_elbow",
 "r_shoulder_pitch","r_shoulder_roll","r_shoulder_yaw","r_elbow","l_hip_pitch","l_hip_roll","l_hip_yaw","l_knee",
 "l_ankle_pitch","l_ankle_roll","r_hip_pitch","r_hip_roll","r_hip_yaw","r_knee","r_ankle_pitch","r_ankle_roll"]
home = [0,0,0,-30,30,0,45,-30,30,0,45,18.165,1.319,-0.433,-41.254,-23.093,-1.389,18.192,1.319,-0.433,-41.281,-23.094,-1.389]
q = pin.neutral(m)
for n, h in zip(names, home):
    j = m.getJointId(n); q[m.joints[j].idx_q] = np.radians(h)
pin.computeAllTerms(m, d, q, np.zeros(m.nv))
M = pin.computeTotalMass(m); com = pin.centerOfMass(m, d, q)
A = pin.computeCentroidalMap(m, d, q)   # 6 x nv, linear then angular, world-aligned about the CoM
fid = m.getFrameId("r_sole"); pin.updateFramePlacements(m, d)
J = pin.computeFrameJacobian(m, d, q, fid, pin.LOCAL_WORLD_ALIGNED)
z = com[2] - d.oMf[fid].translation[2]
print(f"mass {M:.2f} kg, CoM height above r_sole {z:.3f} m")
lim = {n: (np.degrees(m.lowerPositionLimit[m.joints[m.getJointId(n)].idx_q]), np.degrees(m.upperPositionLimit[m.joints[m.getJointId(n)].idx_q])) for n in names}
def col(n):
    e = np.zeros(m.nv); e[m.joints[m.getJointId(n)].idx_v] = 1
    vb = -np.linalg.solve(J[:, :6], J[:, 6:] @ e[6:])   # stance sole fixed
    v = e.copy(); v[:6] = vb
    return A[3:, :] @ v, A[:3, :] @ v / M
tot = 0
for n in ["torso_roll","l_shoulder_roll","r_shoulder_roll","l_hip_roll","r_hip_roll","r_ankle_roll","torso_yaw","l_shoulder_pitch", "r_shoulder_pitch"]:
    k, vc = col(n); h = home[names.index(n)]; lo, hi = lim[n]
    print(f"{n:17s} k_x {k[0]:+.3f} kg m^2/s per rad/s, CoM vel y {vc[1]:+.3f} m/s per rad/s, range {lo:+.0f}..{hi:+.0f} deg (home {h:+.0f})")
print()
ka, va = col("r_ankle_roll")
def neutral(n):
    k, vc = col(n); a = -vc[1] / va[1]; return k[0] + a * ka[0], vc[1], a
tot_raw = tot_neu = 0
rows = []
for n in ["torso_roll", "r_hip_roll", "l_hip_roll", "l_shoulder_roll", "r_shoulder_roll"]:
    k, vc = col(n); kn, _, a = neutral(n); h = home[names.index(n)]; lo, hi = lim[n]
    # the direction that builds k_x > 0 (a push to -y needs it), range from home to that limit
    sgn = 1 if k[0] < 0 else -1  # pinocchio root_link faces -x: the robot's right is +y here, so the push to the right needs k_x < 0
    rng = np.radians((hi - h) if sgn > 0 else (h - lo))
    Ir, In = abs(k[0]) * rng, abs(kn) * rng
    rows.append((n, k[0], kn, a, np.degrees(rng), Ir, In))
    print(f"{n:16s} raw {k[0]:+.3f}  CoM-neutral {kn:+.3f} (ankle roll {a:+.3f} rad/s per rad/s)  range {np.degrees(rng):5.1f} deg"
          f"  I theta raw {Ir:.3f} / neutral {In:.3f} kg m^2 -> {Ir/(M*z)*100:.2f} / {In/(M*z)*100:.2f} cm DCM, {Ir/(M*z)*100/0.696:.2f} / {In/(M*z)*100/0.696:.2f} N s")
