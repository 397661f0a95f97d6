"""`dcmwalk robustness`: the parameters users change, one at a time over their useful range.

For each parameter of GRID (CoM height, swing height, step duration, double-support ratio, step width, speed,
yaw rate) and each of its values, every other field at its default, every architecture and seed walks the scenario
of the README's examples: 2 m at 0.2 m/s under `nominal` realism (a speed of 0 steps in place and the yaw-rate
points turn at 0.2 m/s, both for the 10 s of that walk). Where a value lowers the gait's speed limit below 0.2 m/s
(a long step or a wide one), the walk goes at 95 % of that limit for the same 10 s (the table gives the speed).

Each value is either inside the documented range (the schema's range and the robot's gait limits), where every walk
must walk, or outside it, where the config check must refuse it naming the field (`expect: refused`): the table
marks a walk that falls inside the range, and a value outside it that is accepted, as failures of the defaults.

Walks run in-process (`_core.walk_json`, as `dcmwalk walk` does) in `--jobs` worker processes, each in its own
folder DIR/runs/<param>-<value>-<architecture>-s<seed> (the default point: DIR/runs/default-<architecture>-s<seed>,
one walk for every parameter's row). `--set KEY=VALUE` adds an override to every walk (e.g. an off switch). Writes DIR/robustness.csv (one row per walk) and
DIR/robustness.md (walked / fell per value and architecture, with the fall distance), and a progress line.
"""
import concurrent.futures as cf
import csv
import json
import math
import os
import shutil
import sys
import time

ARCHS = ["mpc+position", "mpc+velocity", "instantaneous+position", "instantaneous+velocity"]
SPEED = 0.2       # m/s, the README's walk
DISTANCE = 2.0    # m
DURATION = DISTANCE / SPEED  # s, the walks that do not cover 2 m at 0.2 m/s last as long
# iCub's gait limits (robot file): the speed limit is sqrt(step_length_max^2 - width^2) / step_duration_min.
STEP_LENGTH_MAX = 0.20
WIDTH = 0.16
YAW_MAX_DEG = 15.0


def _limit(width=WIDTH, t_min=0.55):
    l2 = STEP_LENGTH_MAX ** 2 - width ** 2
    return math.sqrt(l2) / t_min if l2 > 0 else 0.0


def _at_speed(v, extra=()):
    """Overrides of a walk at v m/s: 2 m, or 10 s if v is not 0.2 m/s (0: stepping in place)."""
    if v == SPEED:
        return [f"scenario.speed={v}", f"scenario.distance={DISTANCE}"] + list(extra)
    return [f"scenario.speed={v:.4f}", "scenario.distance=0", f"scenario.duration={DURATION}"] + list(extra)


def _capped(limit, extra):
    return _at_speed(SPEED if limit >= SPEED else round(0.95 * limit, 4), extra)


def _step_duration(t):
    """A step of t s: nominal t, admissible [t - 0.1, t + 0.1] (the robot file's 0.65 in [0.55, 0.75])."""
    lo = round(t - 0.1, 3)
    return _capped(_limit(t_min=lo), [f"planner.step_duration_nominal={t}", f"planner.step_duration_min={lo}",
                                      f"planner.step_duration_max={round(t + 0.1, 3)}"])


def _step_width(w):
    return _capped(_limit(width=w), [f"planner.step_width_nominal={w}", f"planner.step_width_min={min(w, 0.14)}"])


# name -> (what, unit, values, overrides(value), values outside the documented range: the check must refuse them)
GRID = {
    "planner.com_height": ("CoM height of the LIP (home posture 0.530 m)", "m",
                           [0.50, 0.52, 0.53, 0.54, 0.56, 0.57],
                           lambda v: _at_speed(SPEED, [f"planner.com_height={v}"]),
                           # outside the robot file's planner.com_height_min/max (0.52, 0.56 m)
                           (0.50, 0.57)),
    "planner.swing_height": ("swing apex height", "m", [0.01, 0.02, 0.03, 0.05, 0.07, 0.10],
                             lambda v: _at_speed(SPEED, [f"planner.swing_height={v}"]), ()),
    "planner.step_duration_nominal": ("step duration (min/max = nominal -/+ 0.1 s)", "s",
                                      [0.45, 0.55, 0.65, 0.75, 0.9, 1.1], _step_duration,
                                      # 1.1 s: a 1.0 s shortest step is slower than planner.backward_speed_max
                                      (1.1,)),
    "planner.double_support_ratio": ("double-support fraction of a step", "-", [0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
                                     lambda v: _at_speed(SPEED, [f"planner.double_support_ratio={v}"]), ()),
    "planner.step_width_nominal": ("step width (step_width_min = min(width, 0.14))", "m",
                                   [0.10, 0.12, 0.14, 0.16, 0.18, 0.19], _step_width,
                                   # >= planner.step_length_backward_max (0.18 m): no backward step has room
                                   (0.18, 0.19)),
    "scenario.speed": ("forward speed, 0 to the gait limit 0.218 m/s", "m/s", [0.0, 0.05, 0.1, 0.15, 0.2, 0.215],
                       lambda v: _at_speed(v), ()),
    "scenario.yaw_rate_deg": ("yaw rate at 0.2 m/s, up to the limit 27.3 deg/s", "deg/s", [0, 5, 10, 15, 20, 27],
                              lambda v: [f"scenario.speed={SPEED}", "scenario.distance=0",
                                         f"scenario.duration={DURATION}", f"scenario.yaw_rate_deg={v}"], ()),
}


DEFAULTS = {"planner.com_height": 0.53, "planner.swing_height": 0.02, "planner.step_duration_nominal": 0.65,
            "planner.double_support_ratio": 0.3, "planner.step_width_nominal": 0.16, "scenario.speed": 0.2,
            "scenario.yaw_rate_deg": 0}  # iCub's (robot file) and the schema's: these points share one walk


def points(params=None, values=None):
    """(param, value, expect) of the sweep; `values` (with one param) replaces that parameter's grid."""
    out = []
    for name, (_, _, grid, _, refused) in GRID.items():
        if params and name not in params:
            continue
        for v in (values if values is not None and params and len(params) == 1 else grid):
            out.append((name, v, "refused" if v in refused else "walks"))
    return out


def _walk_overrides(name, v, arch, seed, extra=()):
    dcm, wb = arch.split("+")
    base = _at_speed(SPEED) if v == DEFAULTS[name] else GRID[name][3](v)
    return base + [f"dcm_controller.type={dcm}", f"wholebody.mode={wb}", "sim.profile=nominal",
                   f"scenario.seed={seed}", "scenario.log_joints=false"] + list(extra)


def _speed_of(overrides):
    return float(next(o.split("=")[1] for o in overrides if o.startswith("scenario.speed=")))


# ------------------------------------------------------------------------------------------------ one walk
def run_one(run_dir, overrides):
    """One walk in this process; returns {status, error, summary, wall_s}. status: walked, fell, failed (the run
    failed without a fall), refused (ConfigError / PlanError: the message names the field), crashed."""
    from . import _core
    from .cli import _command_defaults
    shutil.rmtree(run_dir, ignore_errors=True)
    os.makedirs(run_dir)
    t0 = time.time()
    try:
        s = json.loads(_core.walk_json([], overrides, run_dir, None, _command_defaults()))
    except (_core.ConfigError, _core.PlanError) as e:
        return {"status": "refused", "error": str(e), "summary": {}, "wall_s": time.time() - t0}
    except Exception as e:  # noqa: BLE001 - a row of the table, not the end of the sweep
        return {"status": "crashed", "error": f"{type(e).__name__}: {e}", "summary": {}, "wall_s": time.time() - t0}
    for big in ("log.csv",):  # 2-10 MB a walk; the summary holds what the table needs
        try:
            os.remove(os.path.join(run_dir, big))
        except OSError:
            pass
    status = "fell" if s.get("fell") else "failed" if s.get("failed") else "walked"
    return {"status": status, "error": s.get("failure") or "" if status == "failed" else "", "summary": s,
            "wall_s": time.time() - t0}


# ------------------------------------------------------------------------------------------------ tables
CSV_KEYS = ["param", "value", "expect", "architecture", "seed", "speed_mps", "status", "ok", "distance_m",
            "fall_time_s", "fall_reason", "dcm_error_true_max_m", "com_error_true_max_m", "error", "wall_s"]


def _row(name, v, expect, arch, seed, overrides, rec):
    s = rec["summary"]
    ok = rec["status"] == "walked" if expect == "walks" else rec["status"] == "refused"
    return {"param": name, "value": v, "expect": expect, "architecture": arch, "seed": seed,
            "speed_mps": _speed_of(overrides), "status": rec["status"], "ok": ok,
            "distance_m": s.get("distance_m", ""), "fall_time_s": s.get("fall_time_s", "") if s.get("fell") else "",
            "fall_reason": s.get("fall_reason", "") or "", "dcm_error_true_max_m": s.get("dcm_error_true_max_m", ""),
            "com_error_true_max_m": s.get("com_error_true_max_m", ""), "error": rec.get("error", ""),
            "wall_s": round(rec["wall_s"], 2)}


def _cell(rows):
    """walked / fell at D m (each seed) / refused."""
    st = [r["status"] for r in rows]
    if all(x == "walked" for x in st):
        return "walked"
    if all(x == "refused" for x in st):
        return "refused"
    parts = []
    for r in rows:
        if r["status"] == "fell":
            parts.append(f"fell {float(r['distance_m']):.2f} m")
        else:
            parts.append(r["status"])
    return ", ".join(parts)


def write_tables(rows, out, archs, seeds, wall_s, header="", n_walks=None):
    with open(os.path.join(out, "robustness.csv"), "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_KEYS)
        w.writeheader()
        w.writerows(rows)
    n_bad = sum(1 for r in rows if not r["ok"])
    lines = ["# Parameter robustness", "",
             (header + " " if header else "") +
             f"{len(rows)} results of {n_walks or len(rows)} walks ({len(archs)} architectures x seeds "
             f"{', '.join(map(str, seeds))}; the default point is one walk for every parameter), {wall_s:.0f} s "
             f"wall time; {n_bad} not as expected. Each walk: 2 m at 0.2 m/s, `nominal` realism, every other field "
             "at its default (a speed of 0, the yaw-rate rows and a speed below 0.2 m/s: 10 s; `speed` is the "
             "commanded one). A cell is `walked` when every seed walked, else each seed's outcome (`fell D m`: "
             "fell after D m of base travel, ground truth). `!` marks a cell not as expected (inside the documented "
             "range every seed must walk; outside it the config check must refuse the value).", ""]
    head = ["parameter", "value", "speed [m/s]", "expect"] + archs
    lines += ["| " + " | ".join(head) + " |", "|" + "---|" * len(head)]
    keyed = {}
    for r in rows:
        keyed.setdefault((r["param"], r["value"]), []).append(r)
    for (name, v), rs in keyed.items():
        cells = []
        for a in archs:
            ar = [r for r in rs if r["architecture"] == a]
            c = _cell(ar) if ar else ""
            cells.append(("! " if ar and not all(r["ok"] for r in ar) else "") + c)
        lines.append(f"| {name} | {v:g} | {rs[0]['speed_mps']:g} | {rs[0]['expect']} | " + " | ".join(cells) + " |")
    reasons = sorted({(r["param"], r["value"], r["error"]) for r in rows if r["status"] in ("refused", "failed",
                                                                                           "crashed")})
    if reasons:
        lines += ["", "Refusals and failures (the message of the run):", ""]
        lines += [f"- {p} = {v:g}: {e}" for p, v, e in reasons]
    falls = sorted({(r["param"], r["value"], r["architecture"], r["seed"], r["fall_reason"],
                     r["fall_time_s"]) for r in rows if r["status"] == "fell"})
    if falls:
        lines += ["", "Falls (fall reason of the plant, time):", ""]
        lines += [f"- {p} = {v:g}, {a}, seed {s}: {why} at {t:.2f} s" for p, v, a, s, why, t in falls]
    with open(os.path.join(out, "robustness.md"), "w") as f:
        f.write("\n".join(lines) + "\n")
    return n_bad


# ------------------------------------------------------------------------------------------------ command
def run(out, params=None, values=None, archs=None, seeds=(0, 1), jobs=2, quiet=False, header="", extra=()):
    """Runs the sweep; returns (rows, number of walks not as expected)."""
    archs = archs or ARCHS
    os.makedirs(os.path.join(out, "runs"), exist_ok=True)
    tasks = []
    for name, v, expect in points(params, values):
        for a in archs:
            for seed in seeds:
                o = _walk_overrides(name, v, a, seed, extra)
                what = "default" if v == DEFAULTS[name] else f"{name.split('.')[-1]}-{v:g}"
                tasks.append((name, v, expect, a, seed, o, os.path.join(out, "runs", f"{what}-{a}-s{seed}")))
    walks = {}  # run folder -> the task indices it answers (the default point is one walk for every parameter)
    for i, t in enumerate(tasks):
        walks.setdefault(t[6], []).append(i)
    rows, t0, bad = [None] * len(tasks), time.time(), 0
    tty = sys.stderr.isatty()
    with cf.ProcessPoolExecutor(max_workers=max(1, jobs)) as pool:
        futs = {pool.submit(run_one, d, tasks[idx[0]][5]): d for d, idx in walks.items()}
        for k, f in enumerate(cf.as_completed(futs), 1):
            d = futs[f]
            try:
                rec = f.result()
            except Exception as e:  # noqa: BLE001 - a worker died (a crash in the core)
                rec = {"status": "crashed", "error": f"{type(e).__name__}: {e}", "summary": {}, "wall_s": 0.0}
            for i in walks[d]:
                name, v, expect, a, seed, o, _ = tasks[i]
                rows[i] = _row(name, v, expect, a, seed, o, rec)
                bad += not rows[i]["ok"]
            if not quiet:
                el = time.time() - t0
                msg = (f"[robustness] {k}/{len(walks)} walks, {bad} not as expected, {el:.0f} s elapsed, ETA "
                       f"{el / k * (len(walks) - k):.0f} s; last: {os.path.basename(d)} {rec['status']}")
                print(("\r" + msg + " " * 4) if tty else msg, end="" if tty and k < len(walks) else "\n",
                      file=sys.stderr, flush=True)
    n_bad = write_tables(rows, out, archs, list(seeds), time.time() - t0, header, len(walks))
    return rows, n_bad


def add_parser(sub):
    r = sub.add_parser("robustness", help="walk each architecture with one parameter at a time changed over its "
                                          "useful range (CoM height, swing height, step duration, double support, "
                                          "step width, speed, yaw rate); walked / fell table",
                       description=__doc__.split("\n\n")[1], formatter_class=__import__("argparse").
                       ArgumentDefaultsHelpFormatter)
    r.add_argument("--out", required=True, metavar="DIR", help="output folder (robustness.md, robustness.csv, runs/)")
    r.add_argument("--param", action="append", choices=list(GRID), help="only these parameters (repeatable)")
    r.add_argument("--values", type=float, nargs="+", metavar="V",
                   help="with one --param: these values instead of its grid")
    r.add_argument("--arch", action="append", choices=ARCHS, help="only these architectures (repeatable)")
    r.add_argument("--seeds", type=int, default=2, help="seeds 0 .. N-1")
    r.add_argument("--jobs", type=int, default=2, help="walks run at once (worker processes)")
    r.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override one field in every walk (repeatable), e.g. an off switch to compare against")
    r.add_argument("--note", default="", help="a sentence for the head of robustness.md (e.g. the commit)")
    r.add_argument("--quiet", action="store_true", help="no progress line")
    r.set_defaults(func=cmd_robustness)


def cmd_robustness(args):
    from .cli import _out_dir
    bad = ("--values: expected exactly one --param to apply to, got " f"{len(args.param or [])}"
           if args.values is not None and (not args.param or len(args.param) != 1) else
           f"--seeds: expected >= 1, got {args.seeds}" if args.seeds < 1 else None)
    if bad:  # bad input: one line, exit status 2 (as cli.main does for a UsageError)
        print(f"dcmwalk: error: {bad}", file=sys.stderr)
        return 2
    out = _out_dir(args.out)
    note = " ".join([args.note] + ([f"Every walk with --set {' '.join(args.set)}."] if args.set else []))
    rows, n_bad = run(out, args.param, args.values, args.arch, list(range(args.seeds)), args.jobs, args.quiet,
                      note.strip(), args.set)
    print(f"{len(rows)} results, {n_bad} not as expected; wrote {out}/robustness.md, {out}/robustness.csv")
    return 0 if n_bad == 0 else 1
