"""`dcmwalk view RUN_DIR` (and `dcmwalk walk --rerun`): a Rerun recording of a run, RUN_DIR/run.rrd.

Reads what the C++ core wrote and computes nothing of the controller:
- the robot's meshes posed over time: MuJoCo's compiled model (model.mjb) posed with each logged simulator state
  (qpos.csv, 25 Hz) through mj_kinematics; one entity per body (`world/robot/<body>`, a pose over time) with its
  visual geoms below it (static meshes and primitives in the body frame);
- the footsteps (footsteps.csv) as foot outlines, and the support polygon over time: the convex hull of the
  outlines of the feet in contact (log.csv contact flags, measured sole positions, the yaw of each foot's last
  footstep);
- the desired and measured DCM, ZMP and CoM (log.csv, 100 Hz) as 3-D points (`world/<signal>/<desired|measured>`,
  DCM and ZMP on the floor) and as time series (`plots/<signal>/<axis>/<desired|measured>`).
Time runs on the timeline `sim_time` (simulated seconds). Headless: the file is only saved; open it with the
Rerun viewer (`rerun RUN_DIR/run.rrd`, installed with rerun-sdk).
"""
import json
import os

import numpy as np

DES_RGBA = [31, 119, 180, 255]
MEAS_RGBA = [255, 127, 14, 255]
SIGNALS = (("dcm", "DCM"), ("zmp", "ZMP"), ("com", "CoM"))


def _foot_outline(x, y, yaw, geom, left):
    """The 4 corners of a sole outline (length, width, x and y offsets of the sole centre) at (x, y, yaw)."""
    L, W, ox, oy = geom
    oy = oy if left else -oy
    c, s = np.cos(yaw), np.sin(yaw)
    corners = np.array([[ox + L / 2, oy + W / 2], [ox - L / 2, oy + W / 2], [ox - L / 2, oy - W / 2],
                        [ox + L / 2, oy - W / 2]])
    return corners @ np.array([[c, s], [-s, c]]) + np.array([x, y])


def convex_hull(points):
    """Convex hull of 2-D points, counter-clockwise (Andrew's monotone chain)."""
    pts = sorted(map(tuple, points))
    if len(pts) <= 2:
        return np.array(pts)

    def cross(o, a, b):
        return (a[0] - o[0]) * (b[1] - o[1]) - (a[1] - o[1]) * (b[0] - o[0])
    lower, upper = [], []
    for p in pts:
        while len(lower) >= 2 and cross(lower[-2], lower[-1], p) <= 0:
            lower.pop()
        lower.append(p)
    for p in reversed(pts):
        while len(upper) >= 2 and cross(upper[-2], upper[-1], p) <= 0:
            upper.pop()
        upper.append(p)
    return np.array(lower[:-1] + upper[:-1])


def _xyzw(q_wxyz):
    """MuJoCo's quaternions (w, x, y, z) in Rerun's order (x, y, z, w); q: (4,) or (n, 4)."""
    q = np.asarray(q_wxyz, dtype=float)
    return np.concatenate([q[..., 1:], q[..., :1]], axis=-1)


def _closed3(xy, z=0.001):
    xy = np.vstack([xy, xy[:1]])
    return np.column_stack([xy, np.full(len(xy), z)])


def _log_robot(rec, rr, run_dir):
    """Static geometry per body and the bodies' poses at every logged state; returns the number of states."""
    model_path, qpos_path = os.path.join(run_dir, "model.mjb"), os.path.join(run_dir, "qpos.csv")
    if not (os.path.exists(model_path) and os.path.exists(qpos_path)):
        return 0
    import mujoco
    model = mujoco.MjModel.from_binary_path(model_path)
    qpos = np.loadtxt(qpos_path, delimiter=",", skiprows=1, ndmin=2)
    if qpos.shape[0] == 0:
        return 0
    names = [mujoco.mj_id2name(model, mujoco.mjtObj.mjOBJ_BODY, b) or f"body{b}" for b in range(model.nbody)]
    shown = set()
    for g in range(model.ngeom):
        gtype, body = int(model.geom_type[g]), int(model.geom_bodyid[g])
        # Visual geoms only: group 2 holds the sole contact boxes, group 0 the floor plane.
        if body == 0 or int(model.geom_group[g]) > 1 or gtype == mujoco.mjtGeom.mjGEOM_PLANE:
            continue
        path = f"world/robot/{names[body]}/geom_{g}"
        rec.log(path, rr.Transform3D(translation=model.geom_pos[g], quaternion=_xyzw(model.geom_quat[g])),
                static=True)
        rgba = model.geom_rgba[g] if int(model.geom_matid[g]) < 0 else model.mat_rgba[int(model.geom_matid[g])]
        color = (np.clip(rgba, 0, 1) * 255).astype(np.uint8)
        size = model.geom_size[g]
        if gtype == mujoco.mjtGeom.mjGEOM_MESH:
            m = int(model.geom_dataid[g])
            va, vn = int(model.mesh_vertadr[m]), int(model.mesh_vertnum[m])
            fa, fn = int(model.mesh_faceadr[m]), int(model.mesh_facenum[m])
            rec.log(path, rr.Mesh3D(vertex_positions=model.mesh_vert[va:va + vn],
                                    triangle_indices=model.mesh_face[fa:fa + fn], albedo_factor=color), static=True)
        elif gtype == mujoco.mjtGeom.mjGEOM_BOX:
            rec.log(path, rr.Boxes3D(half_sizes=[size], colors=[color], fill_mode="solid"), static=True)
        elif gtype in (mujoco.mjtGeom.mjGEOM_SPHERE, mujoco.mjtGeom.mjGEOM_ELLIPSOID):
            hs = [size[0]] * 3 if gtype == mujoco.mjtGeom.mjGEOM_SPHERE else size
            rec.log(path, rr.Ellipsoids3D(half_sizes=[hs], colors=[color], fill_mode="solid"), static=True)
        elif gtype == mujoco.mjtGeom.mjGEOM_CAPSULE:  # Rerun's capsule starts at its origin and runs along +z
            rec.log(path, rr.Capsules3D(lengths=[2 * size[1]], radii=[size[0]], translations=[[0, 0, -size[1]]],
                                        colors=[color]), static=True)
        elif gtype == mujoco.mjtGeom.mjGEOM_CYLINDER:
            rec.log(path, rr.Cylinders3D(lengths=[2 * size[1]], radii=[size[0]], colors=[color]), static=True)
        else:
            continue
        shown.add(body)
    data = mujoco.MjData(model)
    n = qpos.shape[0]
    pos = np.zeros((model.nbody, n, 3))
    quat = np.zeros((model.nbody, n, 4))
    for k in range(n):
        data.qpos[:] = qpos[k, 1:1 + model.nq]
        mujoco.mj_kinematics(model, data)
        pos[:, k] = data.xpos
        quat[:, k] = _xyzw(data.xquat)
    times = [rr.TimeColumn("sim_time", duration=qpos[:, 0])]
    for b in sorted(shown):
        rec.send_columns(f"world/robot/{names[b]}", indexes=times,
                         columns=rr.Transform3D.columns(translation=pos[b], quaternion=quat[b]))
    return n


def _log_footsteps_and_support(rec, rr, log, steps, geom):
    if steps is not None and len(steps.get("foot", [])):
        strips = [_closed3(_foot_outline(x, y, yaw, geom, f == "left"))
                  for f, x, y, yaw in zip(steps["foot"], steps["x"], steps["y"], steps["yaw"])]
        colors = [[44, 160, 44, 255] if f == "left" else [214, 39, 40, 255] for f in steps["foot"]]
        rec.log("world/footsteps", rr.LineStrips3D(strips, colors=colors, radii=0.002), static=True)
    for tk, hull in support_polygons(log, steps, geom):
        rec.set_time("sim_time", duration=float(tk))
        if hull is not None:
            rec.log("world/support_polygon", rr.LineStrips3D([_closed3(hull, 0.002)], colors=[[120, 120, 120, 255]],
                                                            radii=0.003))
        else:
            rec.log("world/support_polygon", rr.Clear(recursive=False))


def support_polygons(log, steps, geom, every=4):
    """[(t, hull (k x 2) or None in flight)] every `every` ticks: the convex hull of the outlines of the feet in
    contact, at their measured positions with the yaw of each foot's last footstep touched down (0 before)."""
    needed = ("t", "contact_left", "contact_right", "lfoot_x_meas", "lfoot_y_meas", "rfoot_x_meas", "rfoot_y_meas")
    if not all(k in log for k in needed):
        return []
    t = log["t"]

    def yaw_of(foot):
        y = np.zeros(len(t))
        if steps is not None:
            for f, yaw, td in zip(steps["foot"], steps["yaw"], steps["t_touchdown"]):
                if f == foot:
                    y[t >= td] = yaw
        return y
    yl, yr = yaw_of("left"), yaw_of("right")
    out = []
    for k in range(0, len(t), every):
        pts = []
        if log["contact_left"][k] > 0.5:
            pts.append(_foot_outline(log["lfoot_x_meas"][k], log["lfoot_y_meas"][k], yl[k], geom, True))
        if log["contact_right"][k] > 0.5:
            pts.append(_foot_outline(log["rfoot_x_meas"][k], log["rfoot_y_meas"][k], yr[k], geom, False))
        out.append((t[k], convex_hull(np.vstack(pts)) if pts else None))
    return out


def _log_signals(rec, rr, log):
    times = [rr.TimeColumn("sim_time", duration=log["t"])]
    for sig, label in SIGNALS:
        for kind, key, rgba in (("desired", "des", DES_RGBA), ("measured", "meas", MEAS_RGBA)):
            axes = "xyz" if sig == "com" else "xy"
            cols = [f"{sig}_{a}_{key}" for a in axes]
            if not all(c in log for c in cols):
                continue
            for a, c in zip(axes, cols):
                path = f"plots/{sig}/{a}/{kind}"
                rec.log(path, rr.SeriesLines(colors=[rgba], names=[f"{label} {a} {kind}"]), static=True)
                rec.send_columns(path, indexes=times, columns=rr.Scalars.columns(scalars=log[c]))
            xyz = np.column_stack([log[c] for c in cols] + ([] if sig == "com" else [np.zeros(len(log["t"]))]))
            path = f"world/{sig}/{kind}"
            rec.log(path, rr.Points3D.from_fields(colors=[rgba], radii=[0.01 if sig == "com" else 0.006]),
                    static=True)
            rec.send_columns(path, indexes=times, columns=rr.Points3D.columns(positions=xyz))


def _blueprint():
    """The viewer's layout when the file is opened: the 3-D scene beside the DCM, ZMP and CoM time series."""
    import rerun.blueprint as rrb
    return rrb.Blueprint(rrb.Horizontal(
        rrb.Spatial3DView(origin="world", name="walk"),
        rrb.Vertical(*[rrb.TimeSeriesView(origin=f"plots/{sig}", name=f"{label} [m]") for sig, label in SIGNALS]),
        column_shares=[3, 2]))


def write_recording(run_dir, path=None):
    """Writes the Rerun recording of a run folder; returns its path."""
    import rerun as rr
    from .report import read_csv
    log_path = os.path.join(run_dir, "log.csv")
    if not os.path.exists(log_path):
        raise FileNotFoundError(f"{run_dir}: no log.csv (not a run folder of `dcmwalk walk`)")
    path = path or os.path.join(run_dir, "run.rrd")
    log = read_csv(log_path)
    steps = read_csv(os.path.join(run_dir, "footsteps.csv")) if os.path.exists(
        os.path.join(run_dir, "footsteps.csv")) else None
    geom = (0.16, 0.072, 0.0265, 0.0)
    try:
        with open(os.path.join(run_dir, "summary.json")) as f:
            geom = tuple(json.load(f).get("foot_geometry", geom))
    except (OSError, ValueError):
        pass
    rec = rr.RecordingStream("dcmwalk", recording_id=os.path.abspath(run_dir))
    rec.save(path, default_blueprint=_blueprint())
    rec.log("world", rr.ViewCoordinates.RIGHT_HAND_Z_UP, static=True)
    n_states = _log_robot(rec, rr, run_dir)
    _log_footsteps_and_support(rec, rr, log, steps, geom)
    _log_signals(rec, rr, log)
    rec.flush()
    rec.disconnect()
    return path, n_states


def entity_paths(path):
    """The entity paths of a recording file, read back with Rerun's own reader."""
    import rerun as rr
    return rr.chunk.RrdReader(path).stream().collect().schema().entity_paths()
