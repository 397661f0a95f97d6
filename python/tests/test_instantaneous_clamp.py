"""iCub's instantaneous+velocity architecture clamps eq. 7's desired ZMP into the support polygon, 2 cm inside its
edges (data/robots/icub_v2_5.yaml, architectures.instantaneous_velocity: dcm_controller.instantaneous.clamp_to_polygon
with swing_zmp.polygon_margin 0.02, at most half the centroid's distance to an edge: 1.8 cm across iCub's 7.2 cm
sole); Talos's does not (it fell at 0.345 m/s with it)."""
import csv
import subprocess
import sys

DCMWALK = [sys.executable, "-m", "dcmwalk.cli"]
MARGIN = 0.018  # min(0.02, 0.5 * 0.036): the lateral cap on iCub's sole


def run(*args):
    p = subprocess.run(DCMWALK + list(args), capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, f"exit {p.returncode}\nstdout:\n{p.stdout}\nstderr:\n{p.stderr}"
    return p


def edge_distances(tmp_path, name, *extra):
    """Per tick of a 2 m walk at 0.2 m/s (seed 0): the desired ZMP's distance inside the planned support polygon's
    bounding box (negative: outside) and the DCM controller's status; a point m inside every edge of a convex polygon
    is m inside its bounding box too (the box's sides are supporting lines of the polygon)."""
    out = tmp_path / name
    run("walk", "--dcm-controller", "instantaneous", "--wholebody", "velocity", "--speed", "0.2", "--distance", "2",
        "--seed", "0", "--no-figures", "--quiet", "--out", str(out), *extra)
    d, status = [], []
    with open(out / "log.csv") as f:
        for r in csv.DictReader(f):
            x, y = float(r["zmp_x_des"]), float(r["zmp_y_des"])
            d.append(min(x - float(r["support_x_min"]), float(r["support_x_max"]) - x,
                         y - float(r["support_y_min"]), float(r["support_y_max"]) - y))
            status.append(int(float(r["dcm_status"])))
    return d, status


def test_instantaneous_velocity_desired_zmp_keeps_the_margin_inside_the_support_polygon(tmp_path):
    dump = run("config", "--dcm-controller", "instantaneous", "--wholebody", "velocity").stdout
    assert "clamp_to_polygon: true" in dump and "polygon_margin: 0.02" in dump
    on, s_on = edge_distances(tmp_path, "on")
    assert min(on) >= MARGIN - 5e-4, min(on)  # log.csv's rounding
    assert 1 in s_on  # DcmStatus::clamped: the clamp did act
    # Cross-check with the clamp off (the same walk): eq. 7's output then enters the margin and leaves the box
    # (measured: 6 % of the ticks within 1.7 cm of an edge, down to 5 mm outside), so the bound above is the clamp's.
    # Both with the session-8 DCM estimate (the gyro unfiltered, estimation.joint_velocity_cutoff_gyro=false): with
    # the filter (iCub's default since session 9) the estimate's noise is gone and on this walk eq. 7's output stays
    # 1.59 cm or more inside the box with the clamp off too, so no plain walk tells the clamp apart there.
    raw = ("--set", "estimation.joint_velocity_cutoff_gyro=false")
    on_raw, s_on_raw = edge_distances(tmp_path, "on_raw", *raw)
    assert min(on_raw) >= MARGIN - 5e-4 and 1 in s_on_raw, min(on_raw)
    off, s_off = edge_distances(tmp_path, "off", *raw, "--set", "dcm_controller.instantaneous.clamp_to_polygon=false")
    assert min(off) < MARGIN - 5e-3 and 1 not in s_off
    # The position architecture keeps eq. 7 unclamped (the clamp cost it a Table I bisection step).
    assert "clamp_to_polygon: false" in run("config", "--dcm-controller", "instantaneous",
                                            "--wholebody", "position").stdout
    assert "clamp_to_polygon: false" in run("config", "--robot", "talos", "--dcm-controller", "instantaneous",
                                            "--wholebody", "velocity").stdout
