"""`dcmwalk benchmark`: the paper's Table I, measured with our own tools.

For each of the four architectures, a bisection over the commanded forward speed finds the highest speed at
which the robot walks `distance` metres straight without falling under `nominal` realism. Each trial is one
`dcmwalk walk` in a subprocess (the C++ core does the work); trials of different architectures run in parallel.
"""
import concurrent.futures as cf
import csv
import json
import os
import subprocess
import sys
import time

PAPER = {("mpc", "velocity"): 0.19, ("mpc", "position"): 0.20, ("instantaneous", "velocity"): 0.22,
         ("instantaneous", "position"): 0.41}


def _trial_seed(arch, speed, args, out, seed):
    dcm, wb = arch
    run = os.path.join(out, "trials", f"{dcm}-{wb}-{speed:.3f}-s{seed}")
    cmd = [sys.executable, "-m", "dcmwalk.cli", "walk", "--quiet", "--no-figures", "--dcm-controller", dcm,
           "--wholebody", wb, "--speed", f"{speed:.4f}", "--distance", str(args.distance), "--realism", "nominal",
           "--seed", str(seed), "--out", run]
    for c in args.config:
        cmd += ["--config", c]
    for s in args.set:
        cmd += ["--set", s]
    p = subprocess.run(cmd, capture_output=True, text=True)
    summary = {}
    path = os.path.join(run, "summary.json")
    if os.path.exists(path):
        with open(path) as f:
            summary = json.load(f)
    if p.returncode == 2:
        summary.setdefault("fell", True)
        summary["fall_reason"] = "refused: " + p.stderr.strip().splitlines()[-1] if p.stderr.strip() else "refused"
    ok = p.returncode == 0 and not summary.get("fell", True) and \
        summary.get("distance_m", 0.0) >= 0.95 * args.distance
    return ok, summary


def _trial(arch, speed, args, out):
    """A speed counts as walked when the walk succeeds for every seed of --seed .. --seed + --seeds - 1."""
    t0 = time.time()
    summary = {}
    for seed in range(args.seed, args.seed + max(1, getattr(args, "seeds", 1))):
        ok, summary = _trial_seed(arch, speed, args, out, seed)
        if not ok:
            summary = dict(summary, fall_reason=f"seed {seed}: {summary.get('fall_reason', 'failed')}")
            return False, summary, time.time() - t0
    return True, summary, time.time() - t0


def _search(arch, args, out, log):
    lo, hi = None, None
    best = None
    v = args.v_min
    # First the lowest speed: if it fails, the architecture has no admissible speed in range.
    ok, s, dt = _trial(arch, v, args, out)
    log(arch, v, ok, s, dt)
    if not ok:
        return None, s
    lo, best = v, s
    ok, s, dt = _trial(arch, args.v_max, args, out)
    log(arch, args.v_max, ok, s, dt)
    if ok:
        return args.v_max, s
    hi = args.v_max
    while hi - lo > args.tol:
        v = 0.5 * (lo + hi)
        ok, s, dt = _trial(arch, v, args, out)
        log(arch, v, ok, s, dt)
        if ok:
            lo, best = v, s
        else:
            hi = v
    return lo, best


FAST_GAIT = os.path.join(os.path.dirname(__file__), "data", "presets", "fast_gait.yaml")


def run(args):
    from .cli import ARCHS
    out = args.out
    if not args.config:  # planner limits that admit the whole speed range of the search (up to 0.6 m/s)
        args.config = [FAST_GAIT]
    os.makedirs(out, exist_ok=True)
    archs = [a for a in ARCHS if not args.arch or f"{a[0]}+{a[1]}" in args.arch]
    t0 = time.time()

    def log(arch, v, ok, s, dt):
        why = "" if ok else f" ({s.get('fall_reason', 'failed')})"
        print(f"[{time.time() - t0:6.0f} s] {arch[0]:>13s} + {arch[1]:<8s} v = {v:.3f} m/s: "
              f"{'walked' if ok else 'failed'}{why}  [{dt:.0f} s]", file=sys.stderr, flush=True)

    results = {}
    with cf.ThreadPoolExecutor(max_workers=max(1, args.jobs)) as ex:
        futs = {ex.submit(_search, a, args, out, log): a for a in archs}
        for f in cf.as_completed(futs):
            results[futs[f]] = f.result()

    rows = []
    for a in archs:
        vmax, s = results[a]
        s = s or {}
        ct = s.get("cycle_time_us", {}).get("total", {})
        rows.append({
            "dcm_controller": a[0], "wholebody": a[1],
            "max_speed_mps": vmax if vmax is not None else float("nan"),
            "paper_max_speed_mps": PAPER[a],
            "mean_speed_mps": s.get("mean_speed_mps", float("nan")),
            "dcm_error_rms_m": s.get("dcm_error_rms_m", float("nan")),
            "dcm_error_max_m": s.get("dcm_error_max_m", float("nan")),
            "com_error_rms_m": s.get("com_error_rms_m", float("nan")),
            "zmp_error_rms_m": s.get("zmp_error_rms_m", float("nan")),
            "foot_error_rms_m": s.get("foot_error_rms_m", float("nan")),
            "cycle_median_us": ct.get("median", float("nan")),
            "cycle_p99_us": ct.get("p99", float("nan")),
        })
    with open(os.path.join(out, "table1.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=list(rows[0].keys()))
        w.writeheader()
        w.writerows(rows)
    lines = [
        f"# Table I: maximum straight walking speed ({args.distance:g} m, nominal realism)", "",
        f"Bisection over the commanded speed in [{args.v_min}, {args.v_max}] m/s, resolution {args.tol} m/s, "
        f"config {', '.join(os.path.basename(c) for c in args.config)}, seeds {args.seed}..{args.seed + max(1, getattr(args, 'seeds', 1)) - 1} (all must walk); "
        f"tracking errors and cycle times at the highest speed walked. Paper: Romualdi et al., Humanoids 2018, "
        "Table I (real iCub).", "",
        "| DCM controller | whole-body | max speed [m/s] | paper [m/s] | DCM err RMS / max [cm] | CoM err RMS [cm] | "
        "ZMP err RMS [cm] | foot err RMS [cm] | cycle median / p99 [us] |",
        "|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(
            f"| {r['dcm_controller']} | {r['wholebody']} | {r['max_speed_mps']:.3f} | {r['paper_max_speed_mps']:.2f} | "
            f"{100 * r['dcm_error_rms_m']:.2f} / {100 * r['dcm_error_max_m']:.2f} | {100 * r['com_error_rms_m']:.2f} | "
            f"{100 * r['zmp_error_rms_m']:.2f} | {100 * r['foot_error_rms_m']:.2f} | "
            f"{r['cycle_median_us']:.0f} / {r['cycle_p99_us']:.0f} |")
    lines += ["", f"Total wall time: {time.time() - t0:.0f} s with {args.jobs} parallel walks."]
    with open(os.path.join(out, "table1.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0
