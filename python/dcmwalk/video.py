"""Video of a run: replays the simulated states that the C++ plant logged (model.mjb, qpos.csv) with MuJoCo's
renderer (headless EGL, or OSMesa) and encodes them with the ffmpeg shipped by imageio-ffmpeg."""
import os


def _grid(scene, cx, cy, half=3.0, step=0.5):
    """Adds grid lines on the floor around (cx, cy) to the scene, so that progress is visible."""
    import numpy as np
    import mujoco
    x0, y0 = np.floor((cx - half) / step) * step, np.floor((cy - half) / step) * step
    for k in range(int(2 * half / step) + 1):
        for a, b in (((x0 + k * step, y0, 0.001), (x0 + k * step, y0 + 2 * half, 0.001)),
                     ((x0, y0 + k * step, 0.001), (x0 + 2 * half, y0 + k * step, 0.001))):
            if scene.ngeom >= scene.maxgeom:
                return
            g = scene.geoms[scene.ngeom]
            mujoco.mjv_initGeom(g, mujoco.mjtGeom.mjGEOM_LINE, np.zeros(3), np.zeros(3), np.zeros(9),
                                np.array([0.3, 0.3, 0.35, 1.0], dtype=np.float32))
            mujoco.mjv_connector(g, mujoco.mjtGeom.mjGEOM_LINE, 2.0, np.array(a), np.array(b))
            scene.ngeom += 1


def _progress_line(k, n, t_sim, start):
    """[video] progress on stderr: rewritten in place on a terminal, else the first and the last line."""
    import sys
    import time
    tty = sys.stderr.isatty()
    if not (tty or k in (0, n)):
        return
    msg = f"[video] frame {k}/{n} ({t_sim:.1f} s simulated, {time.time() - start:.0f} s)"
    if tty:
        print("\r" + msg + " " * 8, end="\n" if k == n else "", file=sys.stderr, flush=True)
    else:
        print(msg, file=sys.stderr, flush=True)


def render_video(run_dir, fps=25, width=640, height=480, path=None, progress=False):
    model_path = os.path.join(run_dir, "model.mjb")
    qpos_path = os.path.join(run_dir, "qpos.csv")
    if not (os.path.exists(model_path) and os.path.exists(qpos_path)):
        return None
    os.environ.setdefault("MUJOCO_GL", "egl")
    import numpy as np
    import mujoco
    import imageio.v2 as imageio

    model = mujoco.MjModel.from_binary_path(model_path)
    # Looks only: a lit scene and a light floor with a 0.5 m grid drawn from the logged positions below.
    model.vis.headlight.ambient[:] = [0.45, 0.45, 0.45]
    model.vis.headlight.diffuse[:] = [0.6, 0.6, 0.6]
    floor = mujoco.mj_name2id(model, mujoco.mjtObj.mjOBJ_GEOM, "dcm_floor")
    if floor >= 0:
        model.geom_rgba[floor] = [0.82, 0.84, 0.86, 1.0]
    data = mujoco.MjData(model)
    qpos = np.loadtxt(qpos_path, delimiter=",", skiprows=1, ndmin=2)
    if qpos.shape[0] == 0:
        return None
    t = qpos[:, 0]
    frames_t = np.arange(t[0], t[-1], 1.0 / fps)
    model.vis.global_.offwidth = max(model.vis.global_.offwidth, width)
    model.vis.global_.offheight = max(model.vis.global_.offheight, height)
    renderer = mujoco.Renderer(model, height, width)
    cam = mujoco.MjvCamera()
    cam.type = mujoco.mjtCamera.mjCAMERA_FREE
    cam.distance, cam.elevation, cam.azimuth = 2.2, -15.0, 120.0
    path = path or os.path.join(run_dir, "video.mp4")
    writer = imageio.get_writer(path, fps=fps, codec="libx264", quality=7, macro_block_size=8)
    try:
        import time
        j = 0
        start = time.time()
        last = 0.0
        for k, tf in enumerate(frames_t):
            if progress and (k == 0 or time.time() - last > 0.5):
                last = time.time()
                _progress_line(k, len(frames_t), tf, start)
            while j + 1 < len(t) and t[j + 1] <= tf:
                j += 1
            data.qpos[:] = qpos[j, 1:1 + model.nq]
            mujoco.mj_forward(model, data)
            cam.lookat[:] = [data.qpos[0], data.qpos[1], 0.45]
            renderer.update_scene(data, camera=cam)
            _grid(renderer.scene, data.qpos[0], data.qpos[1])
            writer.append_data(renderer.render())
        if progress:
            _progress_line(len(frames_t), len(frames_t), frames_t[-1] if len(frames_t) else 0.0, start)
    finally:
        writer.close()
        renderer.close()
    return path
