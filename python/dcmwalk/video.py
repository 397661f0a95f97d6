"""Video of a run: replays the simulated states that the C++ plant logged (model.mjb, qpos.csv) with MuJoCo's
renderer (headless EGL, or OSMesa) and encodes them with the ffmpeg shipped by imageio-ffmpeg."""
import os


def render_video(run_dir, fps=25, width=640, height=480, path=None):
    model_path = os.path.join(run_dir, "model.mjb")
    qpos_path = os.path.join(run_dir, "qpos.csv")
    if not (os.path.exists(model_path) and os.path.exists(qpos_path)):
        return None
    os.environ.setdefault("MUJOCO_GL", "egl")
    import numpy as np
    import mujoco
    import imageio.v2 as imageio

    model = mujoco.MjModel.from_binary_path(model_path)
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
        j = 0
        for tf in frames_t:
            while j + 1 < len(t) and t[j + 1] <= tf:
                j += 1
            data.qpos[:] = qpos[j, 1:1 + model.nq]
            mujoco.mj_forward(model, data)
            cam.lookat[:] = [data.qpos[0], data.qpos[1], 0.45]
            renderer.update_scene(data, camera=cam)
            writer.append_data(renderer.render())
    finally:
        writer.close()
        renderer.close()
    return path
