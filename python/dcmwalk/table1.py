"""`dcmwalk benchmark`: the paper's Table I, measured with our own tools.

For each of the four architectures, a bisection over the commanded forward speed finds the highest speed at
which the robot walks `distance` metres straight without falling under `nominal` realism. A bisection is sequential,
so the architectures search side by side (one client thread each) and each trial submits its seeds as parallel
walks; every walk is a task on the same Dask engine as `dcmwalk sweep` (a LocalCluster here, or `--scheduler`), run
by `sweep.run_walk` in its own folder trials/<architecture>-<speed>-s<seed>-<hash>, so a rerun with the same
options reuses the trials already walked.
"""
import concurrent.futures as cf
import csv
import hashlib
import json
import math
import os
import sys
import time

PAPER = {("mpc", "velocity"): 0.19, ("mpc", "position"): 0.20, ("instantaneous", "velocity"): 0.22,
         ("instantaneous", "position"): 0.41}


def _trial_walk(arch, speed, args, out, seed):
    """The run folder and overrides of one trial walk (those of `dcmwalk walk --dcm-controller D --wholebody W
    --speed V --distance L --realism nominal --seed S --set ...`)."""
    dcm, wb = arch
    from .robots import robot_override
    overrides = robot_override(getattr(args, "robot", None)) + [
                 "scenario.mode=velocity", f"scenario.speed={speed:.4f}", f"scenario.distance={args.distance}",
                 f"dcm_controller.type={dcm}", f"wholebody.mode={wb}", "sim.profile=nominal",
                 f"scenario.seed={seed}"] + list(args.set)
    config = [os.path.abspath(c) if os.path.exists(c) else c for c in args.config]  # or preset names
    h = hashlib.sha1(json.dumps([config, overrides]).encode()).hexdigest()[:8]
    return os.path.abspath(os.path.join(out, "trials", f"{dcm}-{wb}-{speed:.3f}-s{seed}-{h}")), config, overrides


def _why_not_walked(status, s, distance):
    """Why a trial's walk does not count, for the progress line and table1.md: the fall's reason, the safe stop's
    (a walk that stopped itself safely, e.g. on an F/T reading it took for a fault), or the distance short of the
    walk's, or the failure's (a walk that could not go on, e.g. a replan the planner refused)."""
    if s.get("fall_reason"):
        return s["fall_reason"]
    if status != "ok":
        return f"{status}: {s['failure']}" if s.get("failure") else status
    if s.get("safe_stop"):
        return (f"safe stop at {s.get('safe_stop_time_s', float('nan')):.2f} s ({s.get('safe_stop_reason', '')}) "
                f"after {s.get('distance_m', 0.0):.2f} m")
    return f"walked {s.get('distance_m', 0.0):.2f} m of {distance:g} m"


def _trial(arch, speed, args, out, client):
    """A speed counts as walked when the walk succeeds for every seed of --seed .. --seed + --seeds - 1; the seeds
    run as parallel tasks, and the first one that fails cancels the others."""
    from distributed import as_completed
    from .sweep import run_walk
    t0 = time.time()
    seeds = range(args.seed, args.seed + max(1, getattr(args, "seeds", 1)))
    futs = {}
    for seed in seeds:
        run_dir, config, overrides = _trial_walk(arch, speed, args, out, seed)
        futs[client.submit(run_walk, run_dir, config, overrides, pure=False)] = seed
    summaries = {}
    for f in as_completed(list(futs)):
        seed = futs[f]
        try:
            rec = f.result()
        except Exception as e:  # the task failed (a worker died): the trial did not walk
            rec = {"status": "crashed", "error": f"{type(e).__name__}: {e}", "summary": {}}
        s = {**(rec.get("summary") or {}), **(rec.get("timing") or {})}  # the table shows both (cycle_time_us)
        if rec["status"] == "error":
            s.setdefault("fell", True)
            s["fall_reason"] = "refused: " + rec.get("error", "")
        elif rec["status"] == "crashed":
            s["fall_reason"] = "crashed: " + rec.get("error", "")
        ok = rec["status"] == "ok" and not s.get("fell", True) and s.get("distance_m", 0.0) >= 0.95 * args.distance
        if not ok:
            for g in futs:
                g.cancel()
            return False, dict(s, fall_reason=f"seed {seed}: {_why_not_walked(rec['status'], s, args.distance)}"), \
                time.time() - t0
        summaries[seed] = s
    return True, summaries[seeds[-1]], time.time() - t0  # the errors reported: those of the last seed


def _search(arch, args, out, log, client):
    lo, hi = None, None
    best = None
    v = args.v_min
    # First the lowest speed: if it fails, the architecture has no admissible speed in range.
    ok, s, dt = _trial(arch, v, args, out, client)
    log(arch, v, ok, s, dt)
    if not ok:
        return None, s
    lo, best = v, s
    ok, s, dt = _trial(arch, args.v_max, args, out, client)
    log(arch, args.v_max, ok, s, dt)
    if ok:
        return args.v_max, s
    hi = args.v_max
    while hi - lo > args.tol:
        v = 0.5 * (lo + hi)
        ok, s, dt = _trial(arch, v, args, out, client)
        log(arch, v, ok, s, dt)
        if ok:
            lo, best = v, s
        else:
            hi = v
    return lo, best


FAST_GAIT = os.path.join(os.path.dirname(__file__), "data", "presets", "fast_gait.yaml")
# The robots fast_gait.yaml was measured on (its comments): its 0.5 s steps and 0.34 m step length are iCub's. Talos
# with it falls at 0.1 m/s in mpc+velocity (session 12, docs/pushes.md "Session 12: Talos ..."), so another robot's
# Table I walks its own robot file's gait, up to that gait's speed limit.
FAST_GAIT_ROBOTS = ("icub_v2_5",)


def default_config(args):
    """--config when none is given: fast_gait for the robots it was measured on; else none, with --v-max lowered to
    the robot's own gait limit (to the 0.1 mm/s below), so that the search tries no speed the config check refuses.
    The limit itself walks since session 13 (the planner pulls a step a few mm too long back to the limit; before,
    the first replan at Talos's 0.3531 m/s found "no admissible impact time" and the search stopped at 99 %)."""
    from .robustness import _limit, gait
    robot = getattr(args, "robot", None)
    if robot is None or os.path.splitext(os.path.basename(robot))[0] in FAST_GAIT_ROBOTS:
        return [FAST_GAIT]
    limit = math.floor(_limit(gait(robot)) * 1e4) / 1e4
    args.v_max = min(args.v_max, limit)
    return []


def run(args):
    from .cli import ARCHS
    out = args.out
    if not args.config:  # planner limits that admit the whole speed range of the search (up to 0.6 m/s)
        args.config = default_config(args)
    os.makedirs(out, exist_ok=True)
    archs = [a for a in ARCHS if not args.arch or f"{a[0]}+{a[1]}" in args.arch]
    t0 = time.time()

    def log(arch, v, ok, s, dt):
        why = "" if ok else f" ({s.get('fall_reason', 'failed')})"
        print(f"[{time.time() - t0:6.0f} s] {arch[0]:>13s} + {arch[1]:<8s} v = {v:.3f} m/s: "
              f"{'walked' if ok else 'failed'}{why}  [{dt:.0f} s]", file=sys.stderr, flush=True)

    from .sweep import SpecError, connect, close
    try:
        client, cluster = connect(getattr(args, "scheduler", None), getattr(args, "workers", None) or args.jobs)
    except SpecError as e:
        print(f"dcmwalk: error: {e}", file=sys.stderr)
        return 2
    n_workers = len(client.scheduler_info(n_workers=-1)["workers"])
    print(f"[benchmark] {len(archs)} searches on Dask "
          f"{'scheduler ' + args.scheduler if getattr(args, 'scheduler', None) else 'LocalCluster'} with "
          f"{n_workers} workers", file=sys.stderr, flush=True)
    results = {}
    try:
        with cf.ThreadPoolExecutor(max_workers=len(archs)) as ex:  # client threads: they only wait on tasks
            futs = {ex.submit(_search, a, args, out, log, client): a for a in archs}
            for f in cf.as_completed(futs):
                results[futs[f]] = f.result()
    finally:
        close(client, cluster)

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
            "dcm_error_true_max_m": s.get("dcm_error_true_max_m", float("nan")),
            "com_error_true_max_m": s.get("com_error_true_max_m", float("nan")),
            # the true error split: tracking in the true stance sole's frame, and the whole robot's drift from the
            # plan (the stance feet's slip, which the odometry cannot see)
            "dcm_error_stance_true_rms_m": s.get("dcm_error_stance_true_rms_m", float("nan")),
            "dcm_error_stance_true_max_m": s.get("dcm_error_stance_true_max_m", float("nan")),
            "drift_true_m": s.get("drift_true_m", float("nan")),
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
        f"config {', '.join(os.path.basename(c) for c in args.config) or 'none (the robot file gait)'}, "
        f"seeds {args.seed}..{args.seed + max(1, getattr(args, 'seeds', 1)) - 1} (all must walk); "
        f"tracking errors and cycle times at the highest speed walked: errors in the estimator frame (the "
        f"controller's estimate against its plan, as in the paper) and, marked true, against the simulator's ground "
        f"truth: world frame, and split into the tracking error in the true stance sole's frame (stance) and the "
        f"drift of the true feet from the plan over the walk (the stance feet's slip, which the leg odometry cannot "
        f"see). "
        f"Paper: Romualdi et al., Humanoids 2018, Table I (real iCub).", "",
        "| DCM controller | whole-body | max speed [m/s] | paper [m/s] | DCM err RMS / max [cm] | CoM err RMS [cm] | "
        "ZMP err RMS [cm] | foot err RMS [cm] | true DCM / CoM err max [cm] | true stance DCM err RMS / max [cm] | "
        "true drift [cm] | cycle median / p99 [us] |",
        "|---|---|---|---|---|---|---|---|---|---|---|---|"]
    for r in rows:
        lines.append(
            f"| {r['dcm_controller']} | {r['wholebody']} | {r['max_speed_mps']:.3f} | {r['paper_max_speed_mps']:.2f} | "
            f"{100 * r['dcm_error_rms_m']:.2f} / {100 * r['dcm_error_max_m']:.2f} | {100 * r['com_error_rms_m']:.2f} | "
            f"{100 * r['zmp_error_rms_m']:.2f} | {100 * r['foot_error_rms_m']:.2f} | "
            f"{100 * r['dcm_error_true_max_m']:.2f} / {100 * r['com_error_true_max_m']:.2f} | "
            f"{100 * r['dcm_error_stance_true_rms_m']:.2f} / {100 * r['dcm_error_stance_true_max_m']:.2f} | "
            f"{100 * r['drift_true_m']:.1f} | "
            f"{r['cycle_median_us']:.0f} / {r['cycle_p99_us']:.0f} |")
    lines += ["", f"Total wall time: {time.time() - t0:.0f} s on {n_workers} Dask workers."]
    with open(os.path.join(out, "table1.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    print("\n".join(lines))
    return 0
