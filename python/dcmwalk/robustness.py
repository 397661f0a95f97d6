"""`dcmwalk robustness`: the parameters users change, one at a time over their useful range.

For each parameter of PARAMS (CoM height, swing height, step duration, double-support ratio, step width, speed,
yaw rate) and each of its values, every other field at its default, every architecture and seed walks the scenario
of the README's examples: 2 m at 0.2 m/s under `nominal` realism (a speed of 0 steps in place and the yaw-rate
points turn at 0.2 m/s, both for the 10 s of that walk). Where a value lowers the gait's speed limit below 0.2 m/s
(a long step or a wide one), the walk goes at 95 % of that limit for the same 10 s (the table gives the speed).
The grid of each parameter is placed by the robot file's own gait (grid(): its CoM height and bounds, swing
height, step durations, width, step length and yaw limits), so `--robot NAME` sweeps another robot as is.

Each value is either inside the documented range (the schema's range, the robot file's bounds and the planner's
cross-field checks, written out again in expected_refusal()), where every walk must walk, or outside it, where the
config check must refuse it naming the field (`expect: refused`): the table marks a walk that falls inside the
range, and a value outside it that is accepted, as failures of the defaults.

Walks run in-process (`_core.walk_json`, as `dcmwalk walk` does) in `--jobs` worker processes, each in its own
folder DIR/runs/<param>-<value>-<architecture>-s<seed> (the default point: DIR/runs/default-<architecture>-s<seed>,
one walk for every parameter's row). `--set KEY=VALUE` adds an override to every walk (e.g. an off switch),
`--robot` picks the robot. Writes DIR/robustness.csv (one row per walk) and DIR/robustness.md (walked / fell per
value and architecture, with the fall distance), and a progress line.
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
# The planner fields the grid and its expectations are computed from (the robot file's values over the schema's).
GAIT_FIELDS = ("com_height", "com_height_min", "com_height_max", "swing_height", "swing_height_max",
               "step_duration_nominal", "step_duration_min", "step_duration_max", "step_duration_shortest",
               "double_support_ratio", "double_support_ratio_max", "step_width_nominal", "step_width_min",
               "step_length_max", "step_length_backward_max", "backward_speed_max", "step_yaw_max_deg",
               "unicycle_dt", "nominal_speed", "nominal_yaw_rate")


def gait(robot=None):
    """The robot's gait: each field of GAIT_FIELDS from its robot file's `planner` section, else the schema
    default (a field the core does not know is left out). robot: a bundled name or a robot file (None: the
    schema's default robot)."""
    import yaml
    from . import _core
    from .robots import robots_dir
    fields = {e["key"]: e["default"] for e in json.loads(_core.config_fields_json())}
    robot = robot or fields.get("robot", "icub_v2_5")
    path = robot if os.sep in robot or robot.endswith(".yaml") else os.path.join(robots_dir(), robot + ".yaml")
    with open(path) as f:
        planner = (yaml.safe_load(f) or {}).get("planner") or {}
    g = {}
    for k in GAIT_FIELDS:
        if k in planner:
            g[k] = float(planner[k])
        elif f"planner.{k}" in fields:
            g[k] = float(fields[f"planner.{k}"])
    return g


def _limit(g, **changed):
    """The gait's straight-walking speed limit sqrt(step_length_max^2 - width^2) / step_duration_min [m/s]."""
    g = dict(g, **changed)
    l2 = g["step_length_max"] ** 2 - g["step_width_nominal"] ** 2
    return math.sqrt(l2) / g["step_duration_min"] if l2 > 0 else 0.0


def _at_speed(v, extra=()):
    """Overrides of a walk at v m/s: 2 m, or 10 s if v is not 0.2 m/s (0: stepping in place)."""
    if v == SPEED:
        return [f"scenario.speed={v}", f"scenario.distance={DISTANCE}"] + list(extra)
    return [f"scenario.speed={v:.4f}", "scenario.distance=0", f"scenario.duration={DURATION}"] + list(extra)


def _capped(limit, extra):
    return _at_speed(SPEED if limit >= SPEED else round(0.95 * limit, 4), extra)


def _r(x, q=0.001):
    return round(round(x / q) * q, 6)


def turn_admissible(g, v, w_deg):
    """Whether the planner can place the steps of a steady turn at v m/s and w_deg deg/s with the gait g: the step
    of the foot on the outside of the turn (unicycle circle of radius |v| / |w|, feet w_n / 2 to its side) at the
    shortest step the planner tries turns at most step_yaw_max_deg, lands at least step_width_min to the side and at
    most step_length_max (step_length_backward_max behind) away. Written out again from PlannerParams::turnAdmissible
    (planner_params.hpp), which the config check applies to the scenario's command."""
    T = math.ceil(g["step_duration_min"] / g["unicycle_dt"] - 1e-9) * g["unicycle_dt"]
    w, h, tol = math.radians(abs(w_deg)), 0.5 * g["step_width_nominal"], 1e-12
    a = w * T
    if a > math.radians(g["step_yaw_max_deg"]) + tol:
        return False
    rs = abs(v) * T if a < 1e-9 else abs(v) * math.sin(a) / w
    rc = 0.0 if a < 1e-9 else abs(v) * (1 - math.cos(a)) / w
    side = h * (1 + math.cos(a)) - rc
    if side < g["step_width_min"] - tol:
        return False
    length, sgn = math.hypot(rs + h * math.sin(a), side), -1.0 if v < 0 else 1.0
    return all(length <= (g["step_length_backward_max"] if sgn * ahead < 0 else g["step_length_max"]) + tol
               for ahead in (rs + h * math.sin(a), rs - h * math.sin(a)))


def yaw_limit_deg(g, v):
    """The largest yaw rate [deg/s] turn_admissible() admits at v m/s (bisection), at most the step yaw limit."""
    lo, hi = 0.0, g["step_yaw_max_deg"] / g["step_duration_min"]
    if turn_admissible(g, v, hi):
        return hi
    while hi - lo > 1e-6:
        mid = 0.5 * (lo + hi)
        lo, hi = (mid, hi) if turn_admissible(g, v, mid) else (lo, mid)
    return lo


def expected_refusal(g):
    """Why the documented ranges refuse the gait g (the planner fields of one walk, and its `speed` and
    `yaw_rate_deg` when given), or None: the robot file's bounds and the cross-field rules of the planner's config
    check, and the scenario's turn (turn_admissible()), written out again here so that the sweep checks the check
    (planner_params.cpp, app/config.cpp)."""
    if "com_height_min" in g and not g["com_height_min"] - 1e-9 <= g["com_height"] <= g["com_height_max"] + 1e-9:
        return "planner.com_height"
    if g["swing_height"] > g.get("swing_height_max", math.inf) + 1e-9:
        return "planner.swing_height"
    if g["double_support_ratio"] > g.get("double_support_ratio_max", math.inf) + 1e-9:
        return "planner.double_support_ratio"
    if g["step_duration_min"] < g.get("step_duration_shortest", 0.0) - 1e-9:
        return "planner.step_duration_min"
    w = g["step_width_nominal"]
    if g["step_length_max"] <= w or g["step_length_backward_max"] <= w:
        return "planner.step_length_backward_max"
    if g["backward_speed_max"] > math.sqrt(g["step_length_backward_max"] ** 2 - w ** 2) / g["step_duration_min"] + 1e-9:
        return "planner.backward_speed_max"
    if g["unicycle_dt"] > 0.25 * g["step_duration_min"] + 1e-12:
        return "planner.unicycle_dt"
    if g["nominal_speed"] > _limit(g) + 1e-9:  # goal mode's speed and yaw rate within the gait's limits
        return "planner.nominal_speed"
    if g["nominal_yaw_rate"] * g["step_duration_min"] > math.radians(g["step_yaw_max_deg"]) + 1e-9:
        return "planner.nominal_yaw_rate"
    v, w = g.get("speed", SPEED), g.get("yaw_rate_deg", 0.0)
    if w != 0.0 and turn_admissible(g, v, 0.0) and not turn_admissible(g, v, w):  # a straight speed: speed's checks
        return "scenario.yaw_rate_deg"
    return None


def grid(g):
    """name -> (what, unit, values, overrides(value)) for the gait g of a robot (gait()): every range is placed by
    the robot file's own values, so that another robot needs no --values. CoM height: the robot file's
    [com_height_min, com_height_max], the middle of the home height and the top, and 2 % of the home height beyond
    each end, to the cm (no bounds: +-6 % of the home height); swing height 0.5-5 x the robot's; step duration the
    robot's -2 .. +4.5 half-widths of its [step_duration_min, step_duration_max] (min and max move with it);
    double-support fraction 0.1-0.6; step width the robot's -6 .. +3 cm; speed 0 to the gait limit (to the
    5 mm/s below); yaw rate to step_yaw_max_deg / step_duration_min (at 0.2 m/s a robot's turn may end before it,
    yaw_limit_deg(): the points above are then expected refused)."""
    h0, hs, t0, w0 = g["com_height"], g["swing_height"], g["step_duration_nominal"], g["step_width_nominal"]
    bounded = g.get("com_height_min", 0.0) > 0.05 + 1e-9 or g.get("com_height_max", 3.0) < 3.0 - 1e-9
    lo, hi = (g["com_height_min"], g["com_height_max"]) if bounded else (_r(0.94 * h0, 0.01), _r(1.06 * h0, 0.01))
    heights = sorted({_r(x, 0.01) for x in (lo - 0.02 * h0, 0.5 * (h0 + hi), hi + 0.02 * h0)} | {lo, h0, hi})
    dt_lo, dt_hi = t0 - g["step_duration_min"], g["step_duration_max"] - t0
    half = 0.5 * (dt_lo + dt_hi)

    def duration(t):
        lo_t, hi_t = _r(t - dt_lo), _r(t + dt_hi)
        return _capped(_limit(g, step_duration_min=lo_t), [f"planner.step_duration_nominal={t}",
                                                            f"planner.step_duration_min={lo_t}",
                                                            f"planner.step_duration_max={hi_t}"])

    def width(w):
        return _capped(_limit(g, step_width_nominal=w), [f"planner.step_width_nominal={w}",
                                                          f"planner.step_width_min={min(w, g['step_width_min'])}"])

    v_max = _limit(g)
    yaw_max = g["step_yaw_max_deg"] / g["step_duration_min"]
    plain = lambda key: (lambda v: _at_speed(SPEED, [f"planner.{key}={v}"]))  # noqa: E731
    return {
        "planner.com_height": (f"CoM height of the LIP (robot file {h0:g} m, walkable {lo:g}-{hi:g} m)" if bounded
                               else f"CoM height of the LIP (robot file {h0:g} m, no bounds)", "m", heights,
                               plain("com_height")),
        "planner.swing_height": ("swing apex height", "m", [_r(k * hs) for k in (0.5, 1, 1.5, 2.5, 3.5, 5)],
                                 plain("swing_height")),
        "planner.step_duration_nominal": (f"step duration (min/max = nominal -{dt_lo:g}/+{dt_hi:g} s)", "s",
                                          [_r(t0 + k * half) for k in (-2, -1, 0, 1, 2.5, 4.5)], duration),
        "planner.double_support_ratio": ("double-support fraction of a step", "-", [0.1, 0.2, 0.3, 0.4, 0.5, 0.6],
                                         plain("double_support_ratio")),
        "planner.step_width_nominal": (f"step width (step_width_min = min(width, {g['step_width_min']:g}))", "m",
                                       [_r(w0 + d) for d in (-0.06, -0.04, -0.02, 0, 0.02, 0.03)], width),
        "scenario.speed": (f"forward speed, 0 to the gait limit {v_max:.3f} m/s", "m/s",
                           sorted({v for v in (0.0, 0.05, 0.1, 0.15, 0.2) if v < v_max} |
                                  {_r(math.floor(v_max / 0.005 + 1e-9) * 0.005)}), lambda v: _at_speed(_r(v, 1e-4))),
        "scenario.yaw_rate_deg": (f"yaw rate at 0.2 m/s, up to the step yaw limit {yaw_max:.1f} deg/s (the turn's "
                                  f"limit at 0.2 m/s: {yaw_limit_deg(g, SPEED):.1f} deg/s)", "deg/s",
                                  sorted({y for y in (0, 5, 10, 15, 20) if y < yaw_max} | {math.floor(yaw_max)}),
                                  lambda v: [f"scenario.speed={SPEED}", "scenario.distance=0",
                                             f"scenario.duration={DURATION}", f"scenario.yaw_rate_deg={v}"]),
    }


def _planner_of(g, overrides):
    """The gait g with a walk's planner overrides applied (and its scenario speed and yaw rate, as `speed` and
    `yaw_rate_deg`)."""
    out = dict(g)
    for o in overrides:
        k, _, v = o.partition("=")
        if k.startswith("planner.") and k[8:] in GAIT_FIELDS:
            out[k[8:]] = float(v)
        elif k in ("scenario.speed", "scenario.yaw_rate_deg"):
            out[k[9:]] = float(v)
    return out


def defaults(g):
    """The default point of each parameter (one walk for every parameter's row)."""
    return {"planner.com_height": g["com_height"], "planner.swing_height": g["swing_height"],
            "planner.step_duration_nominal": g["step_duration_nominal"],
            "planner.double_support_ratio": g["double_support_ratio"],
            "planner.step_width_nominal": g["step_width_nominal"], "scenario.speed": SPEED,
            "scenario.yaw_rate_deg": 0.0}


# Names of the swept parameters (the --param choices), in the order of the table.
PARAMS = ["planner.com_height", "planner.swing_height", "planner.step_duration_nominal",
          "planner.double_support_ratio", "planner.step_width_nominal", "scenario.speed", "scenario.yaw_rate_deg"]


def points(g, params=None, values=None, extra=()):
    """(param, value, expect, overrides) of the sweep for the gait g; `values` (with one param) replaces that
    parameter's grid. expect: `refused` where expected_refusal() names a field for the walk's planner values
    (its overrides and `extra` applied to g), else `walks`."""
    out, gr, dflt = [], grid(g), defaults(g)
    for name in PARAMS:
        if params and name not in params:
            continue
        for v in (values if values is not None and params and len(params) == 1 else gr[name][2]):
            o = _at_speed(SPEED) if v == dflt[name] else gr[name][3](v)
            why = expected_refusal(_planner_of(g, list(o) + list(extra)))
            out.append((name, v, "refused" if why else "walks", o))
    return out


def _walk_overrides(base, arch, seed, robot=None, extra=()):
    dcm, wb = arch.split("+")
    return list(base) + ([f"robot={robot}"] if robot else []) + [
        f"dcm_controller.type={dcm}", f"wholebody.mode={wb}", "sim.profile=nominal", f"scenario.seed={seed}",
        "scenario.log_joints=false"] + list(extra)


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
def run(out, params=None, values=None, archs=None, seeds=(0, 1), jobs=2, quiet=False, header="", extra=(),
        robot=None):
    """Runs the sweep for a robot (a bundled name or a robot file; None: the default robot); returns (rows,
    number of walks not as expected)."""
    archs = archs or ARCHS
    os.makedirs(os.path.join(out, "runs"), exist_ok=True)
    g = gait(robot)
    dflt = defaults(g)
    tasks = []
    for name, v, expect, base in points(g, params, values, extra):
        for a in archs:
            for seed in seeds:
                o = _walk_overrides(base, a, seed, robot, extra)
                what = "default" if v == dflt[name] else f"{name.split('.')[-1]}-{v:g}"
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
    robot_note = f"Robot: {robot or 'the default robot'} (the grid from its robot file's gait)."
    header = " ".join(x for x in (header, robot_note) if x)
    n_bad = write_tables(rows, out, archs, list(seeds), time.time() - t0, header, len(walks))
    return rows, n_bad


def add_parser(sub):
    from .robots import add_robot_arg
    r = sub.add_parser("robustness", help="walk each architecture with one parameter at a time changed over its "
                                          "useful range (CoM height, swing height, step duration, double support, "
                                          "step width, speed, yaw rate); walked / fell table",
                       description=__doc__.split("\n\n")[1], formatter_class=__import__("argparse").
                       ArgumentDefaultsHelpFormatter)
    r.add_argument("--out", required=True, metavar="DIR", help="output folder (robustness.md, robustness.csv, runs/)")
    r.add_argument("--param", action="append", choices=PARAMS, help="only these parameters (repeatable)")
    r.add_argument("--values", type=float, nargs="+", metavar="V",
                   help="with one --param: these values instead of its grid")
    r.add_argument("--arch", action="append", choices=ARCHS, help="only these architectures (repeatable)")
    r.add_argument("--seeds", type=int, default=2, help="seeds 0 .. N-1")
    r.add_argument("--jobs", type=int, default=2, help="walks run at once (worker processes)")
    r.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override one field in every walk (repeatable), e.g. an off switch to compare against")
    add_robot_arg(r)
    r.add_argument("--note", default="", help="a sentence for the head of robustness.md (e.g. the commit)")
    r.add_argument("--quiet", action="store_true", help="no progress line")
    r.set_defaults(func=cmd_robustness)


def _robot_of(robot):
    """--robot as the config's `robot` value (a robot file path made absolute), or None."""
    from .robots import robot_override
    o = robot_override(robot)
    return o[0].split("=", 1)[1] if o else None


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
                      note.strip(), args.set, _robot_of(args.robot))
    print(f"{len(rows)} results, {n_bad} not as expected; wrote {out}/robustness.md, {out}/robustness.csv")
    return 0 if n_bad == 0 else 1
