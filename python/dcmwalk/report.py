"""Figures and reports of a run directory (reads what the C++ core wrote; computes nothing of the controller).

A run directory holds log.csv (one row per controller tick, columns <signal>_<axis>_des / _meas),
summary.json, timing.json (wall clock), footsteps.csv, and optionally model.mjb + qpos.csv for the video.
"""
import json
import os

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

DES = dict(color="tab:blue", lw=1.2, label="desired")
MEAS = dict(color="tab:orange", lw=1.0, label="measured (estimator frame)")
REF = dict(color="0.5", lw=0.8, ls="--", label="planned")


def read_csv(path):
    """Reads a CSV with a header into a dict of numpy arrays (text columns stay strings)."""
    with open(path) as f:
        header = f.readline().strip().split(",")
        rows = [line.rstrip("\n").split(",") for line in f if line.strip()]
    cols = {}
    for i, name in enumerate(header):
        vals = [r[i] if i < len(r) else "" for r in rows]
        try:
            cols[name] = np.array([float(v) for v in vals])
        except ValueError:
            cols[name] = np.array(vals)
    return cols


def _has(log, *names):
    return all(n in log for n in names)


def _pair(ax, log, base, ylabel, ref=None):
    t = log["t"]
    if ref and ref in log:
        ax.plot(t, log[ref], **REF)
    if base + "_des" in log:
        ax.plot(t, log[base + "_des"], **DES)
    if base + "_meas" in log:
        ax.plot(t, log[base + "_meas"], **MEAS)
    ax.set_ylabel(ylabel)
    ax.grid(alpha=0.3)


def _finish(fig, axes, path, title):
    axes[-1].set_xlabel("time [s]")
    axes[0].legend(loc="best", fontsize=8)
    fig.suptitle(title)
    return _save(fig, path)


def figure_pairs(log, out, name, title, rows):
    """rows: list of (column base, y label, optional planned column)."""
    rows = [r for r in rows if _has(log, r[0] + "_des") or _has(log, r[0] + "_meas")]
    if not rows:
        return None
    fig, axes = plt.subplots(len(rows), 1, figsize=(8, 2.3 * len(rows)), sharex=True, squeeze=False)
    axes = axes[:, 0]
    for ax, r in zip(axes, rows):
        _pair(ax, log, r[0], r[1], r[2] if len(r) > 2 else None)
    return _finish(fig, axes, os.path.join(out, name), title)


def figure_zmp(log, out):
    if not _has(log, "t", "zmp_x_meas"):
        return None
    fig, axes = plt.subplots(2, 1, figsize=(8, 4.6), sharex=True)
    t = log["t"]
    for ax, a in zip(axes, "xy"):
        if _has(log, f"support_{a}_min", f"support_{a}_max"):
            ax.fill_between(t, log[f"support_{a}_min"], log[f"support_{a}_max"], color="0.85",
                            step="post", label="support polygon")
        _pair(ax, log, f"zmp_{a}", f"ZMP {a} [m]", ref=f"zmp_{a}_ref")
    return _finish(fig, axes, os.path.join(out, "zmp.png"), "ZMP: desired (layer 2) vs measured (F/T)")


def figure_joints(log, out):
    names = [c[2:-4] for c in log if c.startswith("s_") and c.endswith("_des")]
    legs = [n for n in names if any(k in n for k in ("hip", "knee", "ankle"))][:12] or names[:12]
    if not legs:
        return None
    ncol = 2
    nrow = (len(legs) + 1) // 2
    fig, axes = plt.subplots(nrow, ncol, figsize=(10, 1.9 * nrow), sharex=True, squeeze=False)
    t = log["t"]
    for k, n in enumerate(legs):
        ax = axes[k % nrow, k // nrow]
        ax.plot(t, np.degrees(log[f"s_{n}_des"]), **DES)
        if f"s_{n}_meas" in log:
            ax.plot(t, np.degrees(log[f"s_{n}_meas"]), **MEAS)
        ax.set_title(n, fontsize=8)
        ax.grid(alpha=0.3)
    axes[0, 0].legend(fontsize=7)
    for ax in axes[-1, :]:
        ax.set_xlabel("time [s]")
    fig.suptitle("Joint tracking [deg]")
    return _save(fig, os.path.join(out, "joints.png"), dpi=100)


def _footprint(ax, x, y, yaw, geom, color, label=None):
    L, W, ox, oy = geom
    c, s = np.cos(yaw), np.sin(yaw)
    corners = np.array([[ox + L / 2, oy + W / 2], [ox - L / 2, oy + W / 2], [ox - L / 2, oy - W / 2],
                        [ox + L / 2, oy - W / 2], [ox + L / 2, oy + W / 2]])
    R = np.array([[c, -s], [s, c]])
    p = corners @ R.T + np.array([x, y])
    ax.plot(p[:, 0], p[:, 1], color=color, lw=1, label=label)


def _save(fig, path, dpi=110):
    fig.tight_layout()
    fig.savefig(path, dpi=dpi)
    plt.close(fig)
    return path


def _draw_steps(ax, steps, geom):
    """Footprints (green: left, red: right) from a footsteps.csv table."""
    labelled = set()
    for f, x, y, yaw in zip(steps["foot"], steps["x"], steps["y"], steps["yaw"]):
        oy = geom[3] if f == "left" else -geom[3]
        label = None if f in labelled else f"{f} foot"
        labelled.add(f)
        _footprint(ax, x, y, yaw, (geom[0], geom[1], geom[2], oy), "tab:green" if f == "left" else "tab:red", label)


def _goal(out):
    """(x, y, yaw [rad]) of the run's goal from its config.yaml in goal mode, else None."""
    path = os.path.join(out, "config.yaml")
    if not os.path.exists(path):
        return None
    import yaml
    with open(path) as f:
        sc = (yaml.safe_load(f) or {}).get("scenario", {})
    if sc.get("mode") != "goal":
        return None
    return float(sc.get("goal_x", 0.0)), float(sc.get("goal_y", 0.0)), np.radians(float(sc.get("goal_yaw_deg", 0.0)))


def _draw_goal(ax, goal):
    x, y, yaw = goal
    ax.plot([x], [y], marker="*", ms=14, color="tab:purple", ls="none", label="goal")
    ax.annotate("", xy=(x + 0.15 * np.cos(yaw), y + 0.15 * np.sin(yaw)), xytext=(x, y),
                arrowprops=dict(arrowstyle="->", color="tab:purple"))


def _ground_axes(ax, title):
    ax.set_aspect("equal", adjustable="datalim")
    ax.set_xlabel("x [m]")
    ax.set_ylabel("y [m]")
    ax.grid(alpha=0.3)
    ax.legend(fontsize=8, loc="best")
    ax.set_title(title)


def topview_axes(ax, log, steps=None, geom=(0.16, 0.072, 0.0265, 0.0), goal=None):
    """The top view of a walk on `ax`: footprints (green left, red right, in the legend), the goal pose (goal
    mode), desired and measured DCM and CoM, the true base path."""
    if steps is not None and "x" in steps:
        _draw_steps(ax, steps, geom)
    if goal is not None:
        _draw_goal(ax, goal)
    for base, color, lab in (("dcm", "tab:blue", "DCM"), ("com", "k", "CoM")):
        if _has(log, f"{base}_x_des", f"{base}_y_des"):
            ax.plot(log[f"{base}_x_des"], log[f"{base}_y_des"], color=color, lw=1, ls="--", label=f"{lab} desired")
        if _has(log, f"{base}_x_meas", f"{base}_y_meas"):
            ax.plot(log[f"{base}_x_meas"], log[f"{base}_y_meas"], color=color, lw=1, label=f"{lab} measured",
                    alpha=0.7)
    if _has(log, "base_x_true", "base_y_true"):
        ax.plot(log["base_x_true"], log["base_y_true"], color="tab:orange", lw=1, label="base path (ground truth)")
    _ground_axes(ax, "Top view: footsteps (green: left, red: right), DCM and CoM" +
                 (", goal" if goal is not None else ""))


def figure_topview(out, log, steps=None, geom=(0.16, 0.072, 0.0265, 0.0)):
    """topview.png of a walk (topview_axes), with the goal read from the run's config.yaml."""
    fig, ax = plt.subplots(figsize=(9, 5))
    topview_axes(ax, log, steps, geom, _goal(out))
    return _save(fig, os.path.join(out, "topview.png"))


def plan_figure(out, geom):
    """plan.png of `dcmwalk plan`: footprints and trajectories from above, DCM and ZMP against time."""
    plan = read_csv(os.path.join(out, "trajectory.csv"))
    steps = read_csv(os.path.join(out, "footsteps.csv"))
    fig = plt.figure(figsize=(10, 8))
    ax = fig.add_subplot(2, 1, 1)
    if "x" in steps:
        _draw_steps(ax, steps, geom)
    ax.plot(plan["dcm_x"], plan["dcm_y"], color="tab:blue", lw=1.2, label="DCM")
    ax.plot(plan["zmp_x"], plan["zmp_y"], color="tab:purple", lw=0.9, label="ZMP")
    ax.plot(plan["com_x"], plan["com_y"], color="k", lw=1.0, label="CoM")
    _ground_axes(ax, "Plan seen from above (green: left foot, red: right foot)")
    for k, a in enumerate("xy"):
        axa = fig.add_subplot(4, 1, 3 + k)
        axa.plot(plan["t"], plan[f"dcm_{a}"], color="tab:blue", label="DCM")
        axa.plot(plan["t"], plan[f"zmp_{a}"], color="tab:purple", label="ZMP")
        axa.plot(plan["t"], plan[f"com_{a}"], color="k", lw=0.8, label="CoM")
        axa.set_ylabel(f"{a} [m]")
        axa.grid(alpha=0.3)
        if k == 0:
            axa.legend(fontsize=8, ncol=3)
    axa.set_xlabel("time [s]")
    return _save(fig, os.path.join(out, "plan.png"))


def walk_figures(out, geom=(0.16, 0.072, 0.0265, 0.0)):
    """All figures of a walk, as the paper draws them. Returns the list of files written."""
    log = read_csv(os.path.join(out, "log.csv"))
    if "t" not in log or len(log["t"]) < 2:
        return []
    figs = [
        figure_pairs(log, out, "dcm.png", "DCM: desired vs measured",
                     [("dcm_x", "DCM x [m]"), ("dcm_y", "DCM y [m]")]),
        figure_pairs(log, out, "com.png", "CoM: desired vs measured",
                     [("com_x", "CoM x [m]"), ("com_y", "CoM y [m]"), ("com_z", "CoM z [m]")]),
        figure_zmp(log, out),
        figure_pairs(log, out, "left_foot.png", "Left foot position: desired vs measured",
                     [("lfoot_x", "x [m]"), ("lfoot_y", "y [m]"), ("lfoot_z", "z [m]")]),
        figure_joints(log, out),
    ]
    steps_path = os.path.join(out, "footsteps.csv")
    steps = read_csv(steps_path) if os.path.exists(steps_path) else None
    figs.append(figure_topview(out, log, steps=steps, geom=geom))
    return [f for f in figs if f]


def write_report(out, figures, video=None):
    with open(os.path.join(out, "summary.json")) as f:
        s = json.load(f)
    lines = ["# dcmwalk run", ""]
    arch = s.get("architecture", {})
    if arch:
        lines += [f"Architecture: DCM controller **{arch.get('dcm_controller')}**, whole-body "
                  f"**{arch.get('wholebody')}**; robot {s.get('robot', '?')}; realism {s.get('realism', '?')}, "
                  f"seed {s.get('seed', '?')}.", ""]
    lines += ["| quantity | value |", "|---|---|"]
    for k in ("fell", "fall_reason", "fall_time_s", "duration_s", "distance_m", "commanded_speed_mps",
              "mean_speed_mps", "dcm_error_rms_m", "dcm_error_max_m", "com_error_rms_m", "com_error_max_m",
              "zmp_error_rms_m", "foot_error_rms_m", "zmp_in_polygon_ratio"):
        if k in s:
            v = s[k]
            lines.append(f"| {k} | {v:.4g} |" if isinstance(v, float) else f"| {k} | {v} |")
    from .runfiles import read_timing
    timing = read_timing(out)  # the wall clock: timing.json
    if "real_time_factor" in timing:
        lines.append(f"| real_time_factor (wall clock) | {timing['real_time_factor']:.4g} |")
    ct = timing.get("cycle_time_us", {})
    if ct:
        lines += ["", "Controller cycle time [us]:", "", "| part | median | p99 |", "|---|---|---|"]
        for part, v in ct.items():
            if isinstance(v, dict):
                lines.append(f"| {part} | {v.get('median', float('nan')):.1f} | {v.get('p99', float('nan')):.1f} |")
    lines.append("")
    for fpath in figures:
        lines.append(f"![{os.path.basename(fpath)}]({os.path.basename(fpath)})")
    if video:
        lines += ["", f"Video: [{os.path.basename(video)}]({os.path.basename(video)})"]
    path = os.path.join(out, "report.md")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path
