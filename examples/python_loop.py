"""Walks the default robot (iCub v2.5) with dcmwalk.WalkingController driven by a plain Python loop over a MuJoCo
model that this script builds and steps itself with the `mujoco` package (not through dcmwalk's C++ plant).

    python examples/python_loop.py [--distance D] [--speed V] [--config FILE]... [--set section.field=value]...

The robot stands 1 s, walks D m (default 2 m) straight ahead at V m/s (default 0.2 m/s), and stands until the
plan has ended plus 1.5 s. Prints the distance walked by the base (ground truth, along the world x axis) and
whether it fell. Exit status: 0 walked, 1 fell, 2 bad input.

The model (see build_model): the URDF of the robot file's description (for the default robot, the one
icub_models.get_model_file gives) with its inertias only (visual and collision geometry dropped), a free joint on
the base link, every joint the controller does not drive removed (rigid at 0), the robot file's joint armature
and damping, one collision box under each foot from the robot file's foot rectangle (bottom face on the sole
plane), a floor plane, a gyro at the IMU frame, and one position actuator per controlled joint with the gains of
the robot file (else the config's sim defaults), saturated at the URDF's effort limits.

Servos (apply_command): position mode, tau = kp (q_ref - q) + kd (dq_des - dq) with the reference ramped over the
control tick from the previous command to the new one; the -kd dq part is MuJoCo's implicit joint damping
(stable with stiff gains at a 1 ms step), the kd dq_des part a feed-forward joint force. Velocity mode (the
config's wholebody.mode = velocity): the same servo on the integral of the velocity command, with
(kp, kd) = (velocity_ki, velocity_kp). No integral term and no sensor noise: the ideal realism profile.

Sensors (read_sensors), at the end of every control tick: joint positions and velocities (qpos, qvel), the IMU
frame's world orientation (w, x, y, z) and its gyro, and the ground's wrench on each foot, summed from MuJoCo's
contact forces on the foot box, taken about the sole origin, in sole coordinates, averaged over the physics
steps of the tick.
"""
import argparse
import math
import sys
import xml.etree.ElementTree as ET

import mujoco
import numpy as np

import dcmwalk

STAND_BEFORE_S = 1.0
STAND_AFTER_S = 1.5


def urdf_inertias_only(path):
    """The URDF's text without visual and collision geometry, with MuJoCo's URDF options that keep every link
    and mass (fusestatic off while parsing: the root link has no joint and would merge into the world)."""
    root = ET.parse(path).getroot()
    for link in root.iter("link"):
        for tag in ("visual", "collision"):
            for el in link.findall(tag):
                link.remove(el)
    for el in root.findall("mujoco"):
        root.remove(el)
    mj = ET.SubElement(root, "mujoco")
    ET.SubElement(mj, "compiler", fusestatic="false", balanceinertia="true", discardvisual="false")
    return ET.tostring(root, encoding="unicode")


def per_joint(values, default, n):
    return np.array(values, dtype=float) if len(values) else np.full(n, float(default))


def build_model(robot, sim, velocity_mode):
    """A compiled MjModel and the indices the loop needs. robot, sim: the robot config and the sim section of
    the resolved config (dicts)."""
    joints = robot["controlled_joints"]
    n = len(joints)
    spec = mujoco.MjSpec.from_string(urdf_inertias_only(robot["description_path"]))
    if velocity_mode:  # servo on the integrated velocity command
        kp = per_joint(robot["velocity_ki"], sim["velocity_ki"], n)
        kd = per_joint(robot["velocity_kp"], sim["velocity_kp"], n)
    else:
        kp = per_joint(robot["position_kp"], sim["position_kp"], n)
        kd = per_joint(robot["position_kd"], sim["position_kd"], n)

    effort = {}
    for j in list(spec.joints):
        if j.type == mujoco.mjtJoint.mjJNT_FREE:
            continue
        if j.name not in joints:
            spec.delete(j)
            continue
        i = joints.index(j.name)
        j.damping = [robot["joint_damping"] + kd[i], 0.0, 0.0]
        j.armature = robot["joint_armature"]
        j.frictionloss = 0.0
        effort[j.name] = float(j.actfrcrange[1])
    missing = [name for name in joints if name not in effort]
    if missing:
        raise SystemExit(f"robot.controlled_joints: expected joints of {robot['description_path']}, got {missing}")
    tau_max = per_joint(robot["torque_limits"], 0.0, n) if robot["torque_limits"] else np.array(
        [effort[name] for name in joints])

    def body(name, field):
        b = spec.body(name)
        if b is None:
            raise SystemExit(f"robot.{field}: expected a link of the URDF, got '{name}'")
        return b

    base = body(robot["base_frame"], "base_frame")
    base.add_freejoint(name="floating_base")
    sites = {}
    for key, field in (("left", "left_sole_frame"), ("right", "right_sole_frame"), ("imu", "imu_frame")):
        sites[key] = body(robot[field], field).add_site(name=f"ex_{key}", size=[0.005, 0, 0])
    for key, sign in (("left", 1.0), ("right", -1.0)):
        h = sim["foot_box_height"]
        body(robot[f"{key}_sole_frame"], f"{key}_sole_frame").add_geom(
            name=f"ex_{key}_foot", type=mujoco.mjtGeom.mjGEOM_BOX,
            size=[0.5 * robot["foot_length"], 0.5 * robot["foot_width"], 0.5 * h],
            pos=[robot["foot_offset_x"], sign * robot["foot_offset_y"], 0.5 * h],
            contype=1, conaffinity=0, condim=3, mass=0, density=0,
            solref=[sim["contact_timeconst"], sim["contact_dampratio"]],
            friction=[sim["floor_friction"], 0.005, 0.0001])
    spec.worldbody.add_geom(name="ex_floor", type=mujoco.mjtGeom.mjGEOM_PLANE, size=[0, 0, 0.05], contype=0,
                            conaffinity=1, condim=3, friction=[sim["floor_friction"], 0.005, 0.0001])
    for i, name in enumerate(joints):
        spec.add_actuator(name=f"ex_servo_{name}", target=name, trntype=mujoco.mjtTrn.mjTRN_JOINT,
                          gainprm=[kp[i]] + [0.0] * 9, biastype=mujoco.mjtBias.mjBIAS_AFFINE,
                          biasprm=[0.0, -kp[i], 0.0] + [0.0] * 7, forcelimited=True,
                          forcerange=[-tau_max[i], tau_max[i]])
    spec.add_sensor(name="ex_gyro", type=mujoco.mjtSensor.mjSENS_GYRO, objtype=mujoco.mjtObj.mjOBJ_SITE,
                    objname="ex_imu")
    spec.compiler.inertiafromgeom = mujoco.mjtInertiaFromGeom.mjINERTIAFROMGEOM_FALSE
    spec.compiler.fusestatic = True  # after the free joint: fixed links merge into their parents with their mass
    spec.compiler.balanceinertia = True
    spec.option.timestep = sim["physics_dt"]
    spec.option.cone = (mujoco.mjtCone.mjCONE_ELLIPTIC if sim["contact_cone"] == "elliptic"
                        else mujoco.mjtCone.mjCONE_PYRAMIDAL)
    spec.option.impratio = sim["contact_impratio"]
    spec.option.noslip_iterations = sim["noslip_iterations"]
    m = spec.compile()

    jid = [mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, name) for name in joints]
    ix = dict(
        qadr=np.array([m.jnt_qposadr[j] for j in jid]), dadr=np.array([m.jnt_dofadr[j] for j in jid]),
        base_qadr=m.jnt_qposadr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "floating_base")],
        site={k: mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SITE, f"ex_{k}") for k in ("left", "right", "imu")},
        foot={mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, f"ex_{k}_foot"): k for k in ("left", "right")},
        floor=mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_GEOM, "ex_floor"),
        gyro=m.sensor_adr[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_SENSOR, "ex_gyro")],
        kd=kd, substeps=int(round(sim["control_dt"] / sim["physics_dt"])))
    return m, ix


def place_home(m, d, ix, home):
    """Home posture, left sole level (heading along x), lowest foot-box corner on the floor, soles centred on
    the origin."""
    mujoco.mj_resetData(m, d)
    qb = ix["base_qadr"]
    d.qpos[qb:qb + 7] = [0, 0, 0, 1, 0, 0, 0]
    d.qpos[ix["qadr"]] = home
    mujoco.mj_kinematics(m, d)
    R_L = d.site_xmat[ix["site"]["left"]].reshape(3, 3)
    base_body = m.jnt_bodyid[mujoco.mj_name2id(m, mujoco.mjtObj.mjOBJ_JOINT, "floating_base")]
    R_B = d.xmat[base_body].reshape(3, 3)
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, (R_L.T @ R_B).flatten())
    d.qpos[qb + 3:qb + 7] = quat
    mujoco.mj_kinematics(m, d)
    zmin = math.inf
    for g in ix["foot"]:
        R = d.geom_xmat[g].reshape(3, 3)
        for corner in np.array(np.meshgrid([-1, 1], [-1, 1], [-1, 1])).T.reshape(-1, 3):
            zmin = min(zmin, (d.geom_xpos[g] + R @ (corner * m.geom_size[g]))[2])
    mid = 0.5 * (d.site_xpos[ix["site"]["left"]] + d.site_xpos[ix["site"]["right"]])
    d.qpos[qb:qb + 3] -= [mid[0], mid[1], zmin]
    d.ctrl[:] = home
    mujoco.mj_forward(m, d)


def foot_wrenches(m, d, ix):
    """The ground's wrench on each foot box from the contacts of the last step: (f, tau about the sole origin),
    in sole coordinates (the sole frames of the kinematics the contacts were found with)."""
    w = {"left": np.zeros(6), "right": np.zeros(6)}
    f6 = np.zeros(6)
    for c in range(d.ncon):
        con = d.contact[c]
        if con.efc_address < 0:
            continue
        g0, g1 = con.geom
        if g0 == ix["floor"] and g1 in ix["foot"]:
            foot, sign = ix["foot"][g1], 1.0  # the force acts on geom[1]
        elif g1 == ix["floor"] and g0 in ix["foot"]:
            foot, sign = ix["foot"][g0], -1.0
        else:
            continue
        mujoco.mj_contactForce(m, d, c, f6)
        F = con.frame.reshape(3, 3)  # rows: normal, tangent 1, tangent 2
        f, tq = sign * (F.T @ f6[:3]), sign * (F.T @ f6[3:])
        r = con.pos - d.site_xpos[ix["site"][foot]]
        w[foot][:3] += f
        w[foot][3:] += np.cross(r, f) + tq
    for foot in w:
        R = d.site_xmat[ix["site"][foot]].reshape(3, 3)
        w[foot] = np.concatenate([R.T @ w[foot][:3], R.T @ w[foot][3:]])
    return w


def read_sensors(m, d, ix, mean_wrench):
    quat = np.zeros(4)
    mujoco.mju_mat2Quat(quat, d.site_xmat[ix["site"]["imu"]])
    return (d.qpos[ix["qadr"]].copy(), d.qvel[ix["dadr"]].copy(), quat, d.sensordata[ix["gyro"]:ix["gyro"] + 3].copy(),
            mean_wrench["left"], mean_wrench["right"])


def sole_pose(d, site):
    H = np.eye(4)
    H[:3, :3] = d.site_xmat[site].reshape(3, 3)
    H[:3, 3] = d.site_xpos[site]
    return H


def apply_command(m, d, ix, q_from, q_to, dq_des):
    """One control tick of physics: the reference ramped from q_from to q_to, wrenches averaged over the tick."""
    n_sub = ix["substeps"]
    d.qfrc_applied[ix["dadr"]] = ix["kd"] * dq_des
    acc = {"left": np.zeros(6), "right": np.zeros(6)}
    for k in range(n_sub):
        d.ctrl[:] = q_from + (k + 1) / n_sub * (q_to - q_from)
        mujoco.mj_step(m, d)
        w = foot_wrenches(m, d, ix)  # contacts of this step, with the kinematics it started from
        for foot in acc:
            acc[foot] += w[foot]
    mujoco.mj_forward(m, d)  # sensors and frames at the new state
    return {foot: acc[foot] / n_sub for foot in acc}


def fell(m, d, ix, z0, sim):
    qb = ix["base_qadr"]
    z = d.qpos[qb + 2]
    R = np.zeros(9)
    mujoco.mju_quat2Mat(R, d.qpos[qb + 3:qb + 7])
    tilt = math.degrees(math.acos(max(-1.0, min(1.0, R[8]))))
    if not np.all(np.isfinite(d.qpos)):
        return "numerical instability"
    if z < z0 - sim["fall_height_drop"]:
        return f"base height {z:.3f} m below {z0 - sim['fall_height_drop']:.3f} m"
    if tilt > sim["fall_tilt_deg"]:
        return f"base tilt {tilt:.1f} deg above {sim['fall_tilt_deg']} deg"
    return None


def main(argv=None):
    ap = argparse.ArgumentParser(description=__doc__.split("\n\n")[0])
    ap.add_argument("--distance", type=float, default=2.0, help="walk length [m] (default 2)")
    ap.add_argument("--speed", type=float, default=0.2, help="forward speed [m/s] (default 0.2)")
    ap.add_argument("--config", action="append", default=[], help="dcmwalk config file (repeatable)")
    ap.add_argument("--set", action="append", default=[], metavar="KEY=VALUE", help="config override (repeatable)")
    a = ap.parse_args(argv)
    if not (a.distance > 0 and a.speed > 0):
        print("python_loop: --distance and --speed: expected > 0", file=sys.stderr)
        return 2
    try:
        ctrl = dcmwalk.WalkingController(config=a.config, overrides=a.set)
    except ValueError as e:
        print(f"python_loop: {e}", file=sys.stderr)
        return 2
    cfg = ctrl.config
    robot, sim = cfg["robot_config"], cfg["sim"]
    velocity_mode = not ctrl.position_mode
    m, ix = build_model(robot, sim, velocity_mode)
    d = mujoco.MjData(m)
    home = np.asarray(ctrl.home_posture)
    place_home(m, d, ix, home)
    print(f"model: {robot['description_path']} ({m.nbody} bodies, nv {m.nv}, "
          f"{sum(m.body_mass):.2f} kg), {'velocity' if velocity_mode else 'position'} servos")

    ctrl.reset(left_sole=sole_pose(d, ix["site"]["left"]))  # the controller's world = this model's world
    qb = ix["base_qadr"]
    x0, z0 = d.qpos[qb], d.qpos[qb + 2]
    dt = ctrl.dt
    wrench = foot_wrenches(m, d, ix)
    q_ref = home.copy()  # the servo reference (velocity mode: the integrated command)
    commanded, t_end, tick, reason = False, math.inf, 0, None
    while True:
        t = tick * dt
        if not commanded and t >= STAND_BEFORE_S - 1e-9:
            ctrl.set_command(speed=a.speed, yaw_rate=0.0, duration=a.distance / a.speed)
            commanded = True
        if commanded and ctrl.started:
            t_end = ctrl.plan_end_time + STAND_AFTER_S
        if t >= t_end:
            break
        q_des, dq_des = ctrl.step(t, *read_sensors(m, d, ix, wrench))
        q_to = q_ref + dq_des * dt if velocity_mode else q_des
        wrench = apply_command(m, d, ix, q_ref, q_to, dq_des)
        q_ref = q_to
        tick += 1
        reason = fell(m, d, ix, z0, sim)
        if reason:
            break
    distance = d.qpos[qb] - x0
    state = ctrl.state()
    print(f"walked {distance:.3f} m in {d.time:.2f} s of simulated time ({state['n_footsteps']} footsteps); "
          f"fell: {'yes (' + reason + f' at {d.time:.2f} s)' if reason else 'no'}")
    return 1 if reason else 0


if __name__ == "__main__":
    sys.exit(main())
