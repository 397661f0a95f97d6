"""The Rerun recording of a run (`dcmwalk walk --rerun`, `dcmwalk view`), read back with Rerun's own reader."""
import json
import subprocess
import sys

import numpy as np

DCMWALK = [sys.executable, "-m", "dcmwalk.cli"]


def _walk(out, *extra):
    subprocess.run(DCMWALK + ["walk", "--speed", "0.2", "--distance", "0.3", "--no-figures", "--quiet",
                              "--out", str(out)] + list(extra), check=True, timeout=300)


def test_walk_rerun_records_robot_meshes_footsteps_support_polygons_and_signals(tmp_path):
    import rerun as rr
    from dcmwalk import report
    out = tmp_path / "walk"
    _walk(out, "--rerun")
    rrd = out / "run.rrd"
    assert rrd.exists() and rrd.stat().st_size > 100_000
    reader = rr.chunk.RrdReader(str(rrd))
    assert len(reader.recordings()) == 1 and len(reader.blueprints()) == 1  # the layout the viewer opens with
    store = reader.stream().collect()
    paths = set(store.schema().entity_paths())
    for sig in ("dcm", "zmp", "com"):
        for kind in ("desired", "measured"):
            assert f"/world/{sig}/{kind}" in paths
            for a in ("x", "y"):
                assert f"/plots/{sig}/{a}/{kind}" in paths
    assert {"/world/footsteps", "/world/support_polygon", "/world/robot/root_link"} <= paths
    # every leg link is posed; each body's visual meshes sit below it
    for side in "lr":
        for link in ("hip_1", "upper_leg", "lower_leg", "ankle_2"):
            assert f"/world/robot/{side}_{link}" in paths
            assert any(p.startswith(f"/world/robot/{side}_{link}/geom_") for p in paths)
    summary = store.summary()
    n_states = sum(1 for _ in open(out / "qpos.csv")) - 1
    n_ticks = sum(1 for _ in open(out / "log.csv")) - 1
    lines = {ln.split()[0]: ln for ln in summary.splitlines()}
    assert f"rows={n_states}" in lines["/world/robot/root_link"] and "Transform3D:quaternion" in \
        lines["/world/robot/root_link"]
    assert f"rows={n_ticks}" in lines["/plots/dcm/x/measured"] and "Scalars:scalars" in lines["/plots/dcm/x/measured"]
    assert "Mesh3D:vertex_positions" in summary and "static=True" in lines["/world/footsteps"]

    # `dcmwalk view` writes the same recording from the run folder alone.
    rrd.unlink()
    p = subprocess.run(DCMWALK + ["view", str(out)], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0 and rrd.exists(), p.stderr
    assert set(rr.chunk.RrdReader(str(rrd)).stream().collect().schema().entity_paths()) == paths

    # The support polygons drawn contain the measured ZMP as often as the C++ core's own metric says.
    from dcmwalk import viewer
    log = report.read_csv(str(out / "log.csv"))
    s = json.load(open(out / "summary.json"))
    polys = viewer.support_polygons(log, report.read_csv(str(out / "footsteps.csv")), s["foot_geometry"], every=1)
    inside = []
    for k, (t, hull) in enumerate(polys):
        if hull is None:
            continue
        p = np.array([log["zmp_x_meas"][k], log["zmp_y_meas"][k]])
        edges = np.roll(hull, -1, axis=0) - hull
        cross = edges[:, 0] * (p[1] - hull[:, 1]) - edges[:, 1] * (p[0] - hull[:, 0])
        inside.append(bool((cross >= -1e-6).all()))
    assert len(inside) > 0.9 * len(polys)
    assert abs(np.mean(inside) - s["zmp_in_polygon_ratio"]) < 0.02, (np.mean(inside), s["zmp_in_polygon_ratio"])


def test_convex_hull_keeps_the_corners_and_drops_inner_points():
    from dcmwalk.viewer import convex_hull
    sq = [(0, 0), (1, 0), (1, 1), (0, 1)]
    h = convex_hull(sq + [(0.5, 0.5), (0.2, 0.7)])
    assert sorted(map(tuple, h)) == sorted(sq)
    area = 0.5 * np.sum(h[:, 0] * np.roll(h[:, 1], -1) - np.roll(h[:, 0], -1) * h[:, 1])
    assert area == 1.0  # counter-clockwise


def test_view_of_a_folder_without_a_log_fails_with_status_1(tmp_path):
    p = subprocess.run(DCMWALK + ["view", str(tmp_path)], capture_output=True, text=True, timeout=120)
    assert p.returncode == 1 and "no log.csv" in p.stderr
