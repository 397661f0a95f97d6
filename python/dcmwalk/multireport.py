"""`dcmwalk report RUN_DIR...`: several run folders side by side in one report.

The paper's figures compare architectures on the same walk; this overlays the runs on shared axes: for the DCM, the
ZMP and the CoM, the desired (dashed) and measured (solid) x and y of every run, in one colour per run, and the norm
of the tracking error (desired - measured, horizontal) over time. The summary metrics of all runs make one table
(every key of summary.json, then of timing.json, flattened with dots, so keys added later show up without a change
here). Reads only what `dcmwalk walk` wrote (log.csv, summary.json, timing.json).
"""
import json
import os

import numpy as np

import matplotlib

matplotlib.use("Agg")
import matplotlib.pyplot as plt  # noqa: E402

SIGNALS = (("dcm", "DCM"), ("zmp", "ZMP"), ("com", "CoM"))


class ReportError(ValueError):
    """A folder that is not a run folder (no log.csv) or labels that do not match the runs."""


def _flatten(d, prefix=""):
    out = {}
    for k, v in d.items():
        if isinstance(v, dict):
            out.update(_flatten(v, f"{prefix}{k}."))
        else:
            out[f"{prefix}{k}"] = v
    return out


def _fmt(v):
    if v is None:
        return ""
    if isinstance(v, bool):
        return str(v).lower()
    if isinstance(v, float):
        return f"{v:.4g}"
    if isinstance(v, (list, tuple)):
        return "[" + ", ".join(_fmt(x) for x in v) + "]"
    return str(v).replace("|", "\\|")


def _labels(run_dirs, labels):
    if labels:
        if len(labels) != len(run_dirs):
            raise ReportError(f"--label: expected one per run ({len(run_dirs)}), got {len(labels)}")
        return list(labels)
    names = [os.path.basename(os.path.normpath(d)) for d in run_dirs]
    if len(set(names)) < len(names):  # same folder names under different parents: add the parent
        names = [os.path.join(os.path.basename(os.path.dirname(os.path.normpath(d))), n)
                 for d, n in zip(run_dirs, names)]
    return names


def figure_signal(runs, sig, title, path):
    """Rows x, y: desired (dashed) and measured (solid) per run; last row: |desired - measured| (horizontal)."""
    rows = [a for a in "xy" if any(f"{sig}_{a}_meas" in log for _, log, _ in runs)]
    if not rows:
        return None
    fig, axes = plt.subplots(len(rows) + 1, 1, figsize=(9, 2.4 * (len(rows) + 1)), sharex=True)
    colors = plt.rcParams["axes.prop_cycle"].by_key()["color"]
    for i, (label, log, _) in enumerate(runs):
        c = colors[i % len(colors)]
        t = log["t"]
        for ax, a in zip(axes, rows):
            if f"{sig}_{a}_des" in log:
                ax.plot(t, log[f"{sig}_{a}_des"], color=c, lw=0.9, ls="--")
            if f"{sig}_{a}_meas" in log:
                ax.plot(t, log[f"{sig}_{a}_meas"], color=c, lw=1.1, label=label)
        if all(f"{sig}_{a}_{k}" in log for a in rows for k in ("des", "meas")):
            err = np.hypot(*[log[f"{sig}_{a}_des"] - log[f"{sig}_{a}_meas"] for a in rows]) if len(rows) == 2 else \
                np.abs(log[f"{sig}_{rows[0]}_des"] - log[f"{sig}_{rows[0]}_meas"])
            axes[-1].plot(t, 100 * err, color=c, lw=1.0, label=label)
    for ax, a in zip(axes, rows):
        ax.set_ylabel(f"{title} {a} [m]")
        ax.grid(alpha=0.3)
    axes[-1].set_ylabel(f"{title} error [cm]")
    axes[-1].grid(alpha=0.3)
    axes[-1].set_xlabel("time [s]")
    axes[0].legend(fontsize=8, loc="best", title="solid: measured, dashed: desired", title_fontsize=7)
    fig.suptitle(f"{title} tracking, {len(runs)} runs")
    fig.tight_layout()
    fig.savefig(path, dpi=100)
    plt.close(fig)
    return path


def metrics_table(runs):
    """(keys, {label: flattened summary}): every key of any run's summary.json, in first-seen order."""
    flat = {label: _flatten(s) for label, _, s in runs}
    keys = []
    for f in flat.values():
        keys += [k for k in f if k not in keys]
    return keys, flat


def write_report(run_dirs, out, labels=None):
    """Writes out/report.md (+ dcm.png, zmp.png, com.png, metrics.csv); returns the report's path."""
    from .report import read_csv
    names = _labels(run_dirs, labels)
    runs = []
    for name, d in zip(names, run_dirs):
        if not os.path.exists(os.path.join(d, "log.csv")):
            raise ReportError(f"{d}: expected a run folder of `dcmwalk walk` (with log.csv), got none")
        try:
            with open(os.path.join(d, "summary.json")) as f:
                summary = json.load(f)
        except (OSError, ValueError):
            summary = {}
        from .runfiles import read_timing
        summary.update({k: v for k, v in read_timing(d).items() if k not in summary})  # the wall clock apart
        runs.append((name, read_csv(os.path.join(d, "log.csv")), summary))
    os.makedirs(out, exist_ok=True)
    figs = [figure_signal(runs, sig, title, os.path.join(out, f"{sig}.png")) for sig, title in SIGNALS]
    keys, flat = metrics_table(runs)
    with open(os.path.join(out, "metrics.csv"), "w") as f:
        f.write(",".join(["metric"] + [f'"{n}"' for n in names]) + "\n")
        for k in keys:
            f.write(",".join([k] + [json.dumps(flat[n].get(k)) if isinstance(flat[n].get(k), (list, str))
                                    else _fmt(flat[n].get(k)) for n in names]) + "\n")
    lines = [f"# {len(runs)} runs side by side", "",
             "| run | folder |", "|---|---|"] + [f"| {n} | `{os.path.abspath(d)}` |" for n, d in zip(names, run_dirs)]
    lines += ["", "## Tracking", "", "Solid: measured, dashed: desired, one colour per run; the last panel is the "
              "norm of the horizontal tracking error.", ""]
    lines += [f"![{os.path.basename(p)}]({os.path.basename(p)})" for p in figs if p]
    lines += ["", "## Summary metrics", "", "| metric | " + " | ".join(names) + " |",
              "|---|" + "---|" * len(names)]
    for k in keys:
        lines.append(f"| {k} | " + " | ".join(_fmt(flat[n].get(k)) for n in names) + " |")
    path = os.path.join(out, "report.md")
    with open(path, "w") as f:
        f.write("\n".join(lines) + "\n")
    return path
