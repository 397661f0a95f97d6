"""`dcmwalk pushes`: the largest push each architecture survives, per direction and gait phase (issue 11).

A cell is (architecture, phase, direction). Its value is the largest force F (impulse F * 0.2 s) of a horizontal
push of PUSH_DURATION_S on the robot file's push body that the robot survives for every seed, found by a search
over F: first F = FORCE_START_N, doubled while it is survived (up to --force-max), then bisection of the bracket
[largest survived, smallest fallen] down to --tol. A force counts as survived only when every seed survives (the
seeds run in order, the first fall ends the trial). The bisection assumes that a robot that survives a force
survives every smaller one; pushes.csv lists every run, so a reader can see where that does not hold.

Directions are in the robot's heading frame at the push (the mean yaw of the feet's last planned footsteps,
forward = its +x, left = its +y); the force is applied in the world frame of the plant. Phases:
- standing: the robot stands from t = 0; the push starts at STAND_PUSH_S, the run goes on STAND_WINDOW_S after it,
  then a null velocity command (no footsteps, a 1 s rest plan) ends the run;
- single_support / double_support: walking straight at WALK_SPEED_MPS; the push starts PHASE_MARGIN_S after the
  first planned lift-off (single support) or touchdown (double support) at or after WALK_PUSH_AFTER_S of walking;
  the walk command lasts at least WALK_ON_AFTER_S past the push start, so the robot keeps walking through it, and
  the run ends with the plan (its stopping steps and final double support), stand_after = 0.
The phase times come from the plan of the run's own config (`_core.plan_json`, the planner the controller runs);
the closed-loop plan starts from the measured feet and its touchdowns differ by a few ms, hence the margin.
Survival: the plant's fall detector did not fire and the run did not fail, up to the end of the run.

Each cell also gets its LIP capture bound (simplified/capture_bound.hpp through `_core.capture_bound_json`): the
largest impulse the linear inverted pendulum with the robot's feet and the step adapter's limits could capture at
best with at most 0, 1 and 2 steps, from the state of the nominal plan at the push start, and what binds it. The
push acts at the pushed link's CoM, above the CoM: the bound counts its moment about the CoM (capture_bound.hpp,
push_lever = push height / CoM height; iCub's chest 0.783 / 0.530 m).

The runs are in-process calls of the C++ walk loop (`_core.walk_json`, as `dcmwalk walk` runs it) in --jobs worker
processes, one cell per task; each worker reuses one scratch run folder.
"""
import csv
import json
import math
import os
import shutil
import sys
import time

ARCHS = ["mpc+position", "mpc+velocity", "instantaneous+position", "instantaneous+velocity"]
DIRECTIONS = {"forward": 0.0, "backward": 180.0, "left": 90.0, "right": -90.0}  # [deg] in the heading frame
PHASES = ["standing", "single_support", "double_support"]

PUSH_DURATION_S = 0.2
WALK_SPEED_MPS = 0.2
WALK_PUSH_AFTER_S = 4.0   # the push starts in the first phase starting at or after this walk time
WALK_ON_AFTER_S = 2.0     # the walk command lasts at least this long past the push start
PHASE_MARGIN_S = 0.02     # the push starts this long after the planned phase start
STAND_BEFORE_S = 1.0      # walking runs: standing before the walk command (the scenario default)
STAND_PUSH_S = 2.0        # standing runs: push start
STAND_WINDOW_S = 4.0      # standing runs: the robot stands this long after the push start
FORCE_START_N = 40.0      # first force tried (8 N s)
FORCE_MAX_N = 300.0       # default highest force tried (60 N s)

# Fields the command sets for every run: a --set on one of them is refused.
SET_BY_COMMAND = ["dcm_controller.type", "wholebody.mode"] + [
    f"scenario.{k}" for k in ("mode", "speed", "yaw_rate_deg", "distance", "duration", "stand_before",
                              "stand_after", "seed", "push_time", "push_force", "push_duration", "change_time")]

# What the controller did in a run (summary.json counts): the columns of pushes.csv and the per-phase table of
# pushes.md at the largest force survived, e.g. whether a standing push was held with a recovery step.
ACTIONS = ["recovery_steps", "step_adjustments", "liftoff_delays", "tip_holds"]
CSV_FIELDS = ["arch", "phase", "direction", "seed", "force_N", "impulse_Ns", "survived", "fall_time_s",
              "push_time_s", "fall_reason", "wall_s", "cpu_s",
              "lip_bound_Ns", "lip_binding", "lip_strategy", "lip_bound_0_Ns", "lip_bound_1_Ns", "lip_bound_2_Ns",
              "lip_planned_1_Ns", "lip_planned_2_Ns"] + ACTIONS
BOUND_STEPS = (0, 1, 2)


# ------------------------------------------------------------------------------------------------ phase times
def _swing_intervals(trajectory_csv):
    """[(foot, t_liftoff, t_touchdown)] of a planned trajectory.csv: the spans over which a foot moves."""
    import numpy as np
    d = np.genfromtxt(trajectory_csv, delimiter=",", names=True)
    t = d["t"]
    out = []
    for foot in ("lfoot", "rfoot"):
        p = np.stack([d[f"{foot}_x"], d[f"{foot}_y"], d[f"{foot}_z"]], axis=1)
        moving = np.linalg.norm(np.diff(p, axis=0), axis=1) > 1e-7  # sample k -> k + 1
        k = 0
        while k < len(moving):
            if moving[k]:
                j = k
                while j + 1 < len(moving) and moving[j + 1]:
                    j += 1
                out.append((foot[0], float(t[k]), float(t[j + 1])))
                k = j + 1
            else:
                k += 1
    return sorted(out, key=lambda s: s[1])


def _heading(footsteps_csv, t):
    """Mean yaw [rad] of the last planned footstep of each foot landed by time t (0: the start stance)."""
    yaw = {}
    with open(footsteps_csv) as f:
        for r in csv.DictReader(f):
            if float(r["t_touchdown"]) <= t:
                yaw[r["foot"]] = float(r["yaw"])
    if len(yaw) < 2:
        return 0.0
    return math.atan2(sum(math.sin(y) for y in yaw.values()), sum(math.cos(y) for y in yaw.values()))


def _probe_overrides():
    """The walk whose plan gives the phase times (and the LIP bound's state at the push)."""
    return ["scenario.mode=velocity", f"scenario.speed={WALK_SPEED_MPS}", "scenario.distance=0",
            f"scenario.duration={WALK_PUSH_AFTER_S + 4.0}"]


def capture_bound(files, base_overrides, defaults, phase, sched, direction, cop_margin=0.0, width_min=float("nan")):
    """The LIP capture bound of a cell (simplified/capture_bound.hpp): {n: {"J_max_Ns", "J_at_most_Ns", "binding",
    ...}} for n in BOUND_STEPS, "planned": {n: ...} with the plan's own steps (walking), plus the model's numbers
    (omega, mass_kg, kappa_m_per_Ns, xi0, step times). The state at the push start is the nominal plan's (the plan
    of the phase times; standing: its initial double support, the DCM at rest over the middle of the feet).
    cop_margin [m], width_min [m] (NaN: the config's; < 0: crossing steps): what-ifs beyond the config."""
    from . import _core
    t = sched.get("t_walk_s", 0.0)
    b = json.loads(_core.capture_bound_json(files, list(base_overrides) + _probe_overrides(), phase, t,
                                            math.radians(DIRECTIONS[direction]), PUSH_DURATION_S, defaults,
                                            cop_margin, width_min))
    for n in BOUND_STEPS:
        b[n] = b.pop(f"steps_{n}")
    b["planned"] = {n: b.pop(f"planned_{n}") for n in (1, 2) if f"planned_{n}" in b}
    return b


def headline_bound(b):
    """(J [N s] or None, what binds, which strategies) of the bound that applies to the cell's config: at most two
    adjusted steps where the config adjusts steps (standing: takes recovery steps), else the better of the ankle
    alone and the plan's own steps (walking) or the ankle alone (standing)."""
    adjusts = b["standing_recovery"] if not b["planned"] else b["step_adjustment_enabled"]
    if adjusts:
        return b[2]["J_at_most_Ns"], _binding_of(b, 2), "at most 2 adjusted steps"
    cands = [(b[0]["J_max_Ns"], b[0]["binding"], "ankle alone")] + [
        (b["planned"][n]["J_max_Ns"], b["planned"][n]["binding"], f"{n} planned step{'s' if n > 1 else ''}")
        for n in sorted(b["planned"])]
    cands = [c for c in cands if c[0] is not None]
    return max(cands, key=lambda c: c[0]) if cands else (None, "no capturing strategy", "")


def walking_schedule(files, base_overrides, defaults, scratch):
    """{phase: {push_time_s (run time), t_walk_s, duration_s (walk command), heading_rad, stance, ...}} of the two
    walking phases, from the plan of the run's config."""
    from . import _core
    phases = {}
    probe = base_overrides + _probe_overrides()
    _core.plan_json(files, probe, scratch, defaults)
    swings = _swing_intervals(os.path.join(scratch, "trajectory.csv"))
    eps = 1e-6
    ss = next((s for s in swings if s[1] >= WALK_PUSH_AFTER_S - eps), None)
    ds = next((s for s in swings if s[2] >= WALK_PUSH_AFTER_S - eps), None)
    if ss is None or ds is None:
        raise _usage(f"planner: expected footsteps after {WALK_PUSH_AFTER_S} s of walking at {WALK_SPEED_MPS} m/s, "
                     f"got swings {swings}")
    for phase, t_event, stance in (("single_support", ss[1], "right" if ss[0] == "l" else "left"),
                                   ("double_support", ds[2], "both")):
        t_walk = t_event + PHASE_MARGIN_S
        duration = math.ceil(2.0 * (t_walk + WALK_ON_AFTER_S)) / 2.0
        phases[phase] = {"t_walk_s": t_walk, "push_time_s": STAND_BEFORE_S + t_walk, "duration_s": duration,
                         "heading_rad": _heading(os.path.join(scratch, "footsteps.csv"), t_walk), "stance": stance,
                         "planned_event_s": t_event}
    return phases


class PushesError(ValueError):
    """Bad input to `dcmwalk pushes` (exit status 2); the message names the option, what was expected and what was
    given."""


def _usage(msg):
    return PushesError(msg)


def run_overrides(cell, force, seed):
    """The overrides of one run of a cell (after the cell's base overrides)."""
    ph = cell["schedule"]
    ang = ph["heading_rad"] + math.radians(DIRECTIONS[cell["direction"]])
    fx, fy = force * math.cos(ang), force * math.sin(ang)
    o = list(cell["base_overrides"])
    if cell["phase"] == "standing":
        o += ["scenario.mode=velocity", "scenario.speed=0", "scenario.distance=0", "scenario.duration=0.1",
              f"scenario.stand_before={STAND_PUSH_S + STAND_WINDOW_S}"]
    else:
        o += ["scenario.mode=velocity", f"scenario.speed={WALK_SPEED_MPS}", "scenario.distance=0",
              f"scenario.duration={ph['duration_s']}", f"scenario.stand_before={STAND_BEFORE_S}"]
    o += ["scenario.stand_after=0", f"scenario.push_time={ph['push_time_s']:.4f}",
          f"scenario.push_force=[{fx:.4f},{fy:.4f},0]", f"scenario.push_duration={PUSH_DURATION_S}",
          f"scenario.seed={seed}"]
    return o


# ------------------------------------------------------------------------------------------------ the search
_SCRATCH = None


def _worker_init(scratch_root):
    import signal
    global _SCRATCH
    signal.signal(signal.SIGINT, signal.SIG_IGN)  # the parent handles Ctrl-C and terminates the pool
    _SCRATCH = os.path.join(scratch_root, f"w{os.getpid()}")


def run_once(cell, force, seed, scratch):
    """One closed-loop run in this process; its CSV row."""
    from . import _core
    t0, c0 = time.time(), time.process_time()
    row = {"arch": cell["arch"], "phase": cell["phase"], "direction": cell["direction"], "seed": seed,
           "force_N": round(force, 4), "impulse_Ns": round(force * PUSH_DURATION_S, 4),
           "push_time_s": round(cell["schedule"]["push_time_s"], 4)}
    try:
        s = json.loads(_core.walk_json(cell["files"], run_overrides(cell, force, seed), scratch, None,
                                       cell["defaults"]))
        fell, failed = bool(s.get("fell")), bool(s.get("failed"))
        row.update(survived=not fell and not failed,
                   fall_time_s=s.get("fall_time_s") if fell else float("nan"),
                   fall_reason=s.get("fall_reason", "") if fell else (s.get("failure", "") if failed else ""))
        row.update({k: int(s.get(k, 0)) for k in ACTIONS})
    except (_core.InternalError, _core.RunError) as e:  # a run that broke: not survived, and the reason says why
        row.update(survived=False, fall_time_s=float("nan"), fall_reason=f"run failed: {type(e).__name__}: {e}")
    row["wall_s"] = round(time.time() - t0, 3)
    row["cpu_s"] = round(time.process_time() - c0, 3)
    return row


def search_cell(cell, scratch=None):
    """The search of one cell: {cell keys, lo_N (largest force survived), hi_N (smallest fallen, None: --force-max
    survived), unpushed_fell, runs: [rows]}."""
    scratch = scratch or _SCRATCH
    os.makedirs(scratch, exist_ok=True)
    runs = []

    def trial(force):
        for seed in cell["seeds"]:
            r = run_once(cell, force, seed, scratch)
            runs.append(r)
            if not r["survived"]:
                return False
        return True

    tol, fmax = cell["tol"], cell["force_max"]
    lo, hi = 0.0, None
    f = min(FORCE_START_N, fmax)
    while True:  # bracket: double until a fall (or the cap)
        if trial(f):
            lo = f
            if f >= fmax:
                break
            f = min(2.0 * f, fmax)
        else:
            hi = f
            break
    while hi is not None and hi - lo > tol:
        mid = round(0.5 * (lo + hi), 2)
        if trial(mid):
            lo = mid
        else:
            hi = mid
    unpushed_fell = False
    if lo == 0.0:  # nothing survived: does the robot survive the run without a push?
        unpushed_fell = not trial(0.0)
    out = {k: cell[k] for k in ("arch", "phase", "direction")}
    out.update(lo_N=lo, hi_N=hi, unpushed_fell=unpushed_fell, runs=runs, schedule=cell["schedule"],
               bound=cell["bound"])
    return out


def _search_task(cell):
    return search_cell(cell)


# ------------------------------------------------------------------------------------------------ outputs
def cell_text(r):
    imp = r["lo_N"] * PUSH_DURATION_S
    if r["unpushed_fell"]:
        return "falls unpushed"
    if r["hi_N"] is None:
        return f">= {imp:.1f} ({r['lo_N']:.0f} N)"
    if r["lo_N"] == 0.0:
        return f"0 (falls at {r['hi_N']:.1f} N)"
    return f"{imp:.1f} ({r['lo_N']:.1f} N)"


def _ns(j):
    return "-" if j is None or j < 0 else f"{j:.1f}"


def bound_text(b, n):
    """A bound of at most n steps [N s] as a table entry ("-": no capturing strategy along the push)."""
    return _ns(b[n]["J_at_most_Ns"])


def _binding_of(b, n):
    """What binds the bound of at most n steps: the binding of the step count that reaches it."""
    best = b[n]["J_at_most_Ns"]
    k = min((m for m in BOUND_STEPS if m <= n and b[m]["J_max_Ns"] is not None and
             abs(b[m]["J_max_Ns"] - best) < 1e-9), default=n)
    return b[k]["binding"] if k == n else f"{b[k]['binding']} (as with {k} step{'s' if k != 1 else ''})"


def _phase_title(phase, sched):
    if phase == "standing":
        return (f"standing (push at {STAND_PUSH_S:.2f} s of standing; the run stands {STAND_WINDOW_S:.1f} s after "
                f"it, then ends with a 1 s rest plan)")
    what = "lift-off" if phase == "single_support" else "touchdown"
    return (f"{phase.replace('_', ' ')} while walking at {WALK_SPEED_MPS} m/s (push at walk time "
            f"{sched['t_walk_s']:.2f} s = run time {sched['push_time_s']:.2f} s, {PHASE_MARGIN_S * 1000:.0f} ms "
            f"after the planned {what} at {sched['planned_event_s']:.2f} s; stance: {sched['stance']}; walk command "
            f"{sched['duration_s']:.1f} s, the run ends with the plan)")


def actions_at_limit(r):
    """{action: [count per seed]} of the runs at a cell's largest force survived (empty when none survived)."""
    runs = [x for x in r["runs"] if x["survived"] and r["lo_N"] > 0.0 and abs(x["force_N"] - r["lo_N"]) < 1e-6]
    return {k: [x.get(k, 0) for x in sorted(runs, key=lambda x: x["seed"])] for k in ACTIONS} if runs else {}


def _actions_table(rs, meta):
    """The table of what the controller did at each cell's largest force survived, one value per seed."""
    lines = ["", "At the largest force survived, per seed: " + ", ".join(a.replace("_", " ") for a in ACTIONS) +
             " (summary.json of each run):", "",
             "| architecture | direction | " + " | ".join(a.replace("_", " ") for a in ACTIONS) + " |",
             "|---|---|" + "---|" * len(ACTIONS)]
    for arch in meta["archs"]:
        for d in meta["directions"]:
            r = next((r for r in rs if r["arch"] == arch and r["direction"] == d), None)
            acts = actions_at_limit(r) if r is not None else {}
            if acts:
                lines.append(f"| {arch} | {d} | " + " | ".join(", ".join(str(v) for v in acts[a]) for a in ACTIONS)
                             + " |")
    return lines


def write_markdown(path, results, meta):
    lines = ["# Largest push survived: `dcmwalk pushes`", "",
             f"Command: `{meta['command']}` ({meta['version']}). Robot {meta['robot']}, realism "
             f"`{meta['realism']}`, seeds {meta['seeds']} (a force counts only when every seed survives). A "
             f"{PUSH_DURATION_S} s horizontal push on `{meta['push_body']}` (the robot file's push body), its "
             f"direction in the robot's heading frame (the mean yaw of the planned feet at the push). Search over the "
             f"force: {FORCE_START_N:.0f} N, doubled while survived up to {meta['force_max']:g} N, then bisection to "
             f"{meta['tol']:g} N. Survived = no fall (the plant's fall detector) and no failed run until the end of "
             f"the run. Cells: largest impulse survived [N s] (force [N]) / the LIP capture bound [N s] that applies "
             f"to the architecture's config (the linear inverted pendulum with the robot's feet and step limits, from "
             f"the nominal plan at the push, pushed at {meta['push_height']:.3f} m, the push body's CoM, "
             f"{meta['push_lever']:.3f} times the CoM height: at most two adjusted steps where the config adjusts "
             f"steps, else the ankle or the plan's own steps; `-`: none).", ""]
    if meta.get("set"):
        lines += ["Overrides: " + ", ".join(f"`{s}`" for s in meta["set"]), ""]
    for phase in meta["phases"]:
        rs = [r for r in results if r["phase"] == phase]
        if not rs:
            continue
        lines += [f"## {_phase_title(phase, rs[0]['schedule'])}", "",
                  "| architecture | " + " | ".join(meta["directions"]) + " |",
                  "|---|" + "---|" * len(meta["directions"])]
        for arch in meta["archs"]:
            by_dir = {r["direction"]: r for r in rs if r["arch"] == arch}
            if by_dir:
                lines.append(f"| {arch} | " + " | ".join(
                    f"{cell_text(by_dir[d])} / {_ns(headline_bound(by_dir[d]['bound'])[0])}" if d in by_dir else ""
                    for d in meta["directions"]) + " |")
        lines += _actions_table(rs, meta)
        lines += ["", "LIP capture bound [N s] (docs/pushes.md, \"LIP capture bound\"): with at most 0 / 1 / 2 "
                  "adjusted steps, with the plan's 1 / 2 steps, the one the architecture's config applies (after "
                  "the `/` above) and what binds it:", "",
                  "| architecture | direction | 0 / 1 / 2 adjusted steps | 1 / 2 planned steps | applies | binding |",
                  "|---|---|---|---|---|---|"]
        rows = {}
        for arch in meta["archs"]:
            for d in meta["directions"]:
                r = next((r for r in rs if r["arch"] == arch and r["direction"] == d), None)
                if r is not None:
                    b = r["bound"]
                    j, binding, kind = headline_bound(b)
                    planned = " / ".join(_ns(b["planned"][n]["J_max_Ns"]) for n in sorted(b["planned"])) or "-"
                    rows.setdefault((d, " / ".join(bound_text(b, n) for n in BOUND_STEPS), planned,
                                     f"{_ns(j)} ({kind})", binding), []).append(arch)
        for key, archs in rows.items():
            who = "every architecture" if len(archs) == len(meta["archs"]) and len(archs) > 1 else ", ".join(archs)
            lines.append(f"| {who} | " + " | ".join(key) + " |")
        lines.append("")
    lines += [f"{meta['n_runs']} runs in {meta['wall_s']:.0f} s wall time on {meta['jobs']} worker processes "
              f"({meta['cpu_s']:.0f} CPU s in the runs; run wall times: median {meta['run_wall_median_s']:.2f} s; "
              f"uptime load average at the end {meta['load']}). Every run: pushes.csv; "
              f"figures: {', '.join(meta['figures'])}.", ""]
    with open(path, "w") as f:
        f.write("\n".join(lines))


def write_csv(path, results):
    with open(path, "w", newline="") as f:
        w = csv.DictWriter(f, fieldnames=CSV_FIELDS)
        w.writeheader()
        for r in results:
            b = r.get("bound")
            extra = {}
            if b:
                j, extra["lip_binding"], extra["lip_strategy"] = headline_bound(b)
                extra["lip_bound_Ns"] = "" if j is None else round(j, 3)
                for n in BOUND_STEPS:
                    j = b[n]["J_at_most_Ns"]
                    extra[f"lip_bound_{n}_Ns"] = "" if j is None else round(j, 3)
                for n, pb in b["planned"].items():
                    extra[f"lip_planned_{n}_Ns"] = "" if pb["J_max_Ns"] is None else round(pb["J_max_Ns"], 3)
            for row in r["runs"]:
                w.writerow({k: row.get(k, extra.get(k, "")) for k in CSV_FIELDS})


def write_figures(out, results, meta):
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    names = []
    dirs = sorted(meta["directions"], key=lambda d: DIRECTIONS[d] % 360)
    for arch in meta["archs"]:
        rs = [r for r in results if r["arch"] == arch]
        if not rs:
            continue
        fig = plt.figure(figsize=(5.5, 5.5))
        ax = fig.add_subplot(projection="polar")
        ax.set_theta_zero_location("N")  # forward up, left on the left: a top view of the robot
        for phase in meta["phases"]:
            by_dir = {r["direction"]: r for r in rs if r["phase"] == phase}
            ds = [d for d in dirs if d in by_dir]
            if not ds:
                continue
            th = [math.radians(DIRECTIONS[d] % 360.0) for d in ds]
            imp = [by_dir[d]["lo_N"] * PUSH_DURATION_S for d in ds]
            if len(ds) > 1:
                th, imp = th + th[:1], imp + imp[:1]
            ax.plot(th, imp, "o-", label=phase.replace("_", " "))
        ax.set_thetalim(0.0, 2.0 * math.pi)
        ax.set_xticks([math.radians(DIRECTIONS[d] % 360.0) for d in dirs])
        ax.set_xticklabels(dirs)
        ax.set_rlim(0.0, None)
        ax.set_title(f"{arch}: largest impulse survived [N s]\n{meta['realism']}, seeds {meta['seeds']}, "
                     f"{PUSH_DURATION_S} s push", fontsize=10)
        ax.legend(loc="lower left", bbox_to_anchor=(-0.15, -0.15), fontsize=8)
        name = f"pushes_{arch.replace('+', '_')}.png"
        fig.savefig(os.path.join(out, name), dpi=110, bbox_inches="tight")
        plt.close(fig)
        names.append(name)
    return names


# ------------------------------------------------------------------------------------------------ command
def _check_args(args):
    if args.seeds < 1:
        raise _usage(f"--seeds: expected an integer >= 1, got {args.seeds}")
    if args.jobs is not None and args.jobs < 1:
        raise _usage(f"--jobs: expected an integer >= 1, got {args.jobs}")
    if not (math.isfinite(args.force_max) and args.force_max > 0):
        raise _usage(f"--force-max: expected a force > 0 [N], got {args.force_max:g}")
    if not (math.isfinite(args.tol) and 0 < args.tol < args.force_max):
        raise _usage(f"--tol: expected a force in (0, --force-max = {args.force_max:g}) [N], got {args.tol:g}")
    for s in args.set:
        key = s.split("=", 1)[0].strip()
        if key in SET_BY_COMMAND:
            raise _usage(f"--set {key}: expected a field dcmwalk pushes does not set itself (it sets "
                         f"{', '.join(SET_BY_COMMAND)}; choose architectures with --arch), got {s}")


def make_cells(archs, phases, dirs, files=(), overrides=(), robot=None, seeds=(0, 1), tol=2.5,
               force_max=FORCE_MAX_N, defaults=None, scratch=None):
    """Every cell (arch x phase x direction) with what its runs need; validates each architecture's config and
    plans its walk first (ConfigError / PlanError: exit 2)."""
    import tempfile
    from . import _core
    from .cli import _command_defaults
    from .robots import robot_override
    defaults = _command_defaults() if defaults is None else defaults
    files = [os.path.abspath(c) if os.path.exists(c) else c for c in files]
    if scratch is None:  # the plan's files are only read here: a folder of our own, removed on return
        with tempfile.TemporaryDirectory(prefix="dcmwalk-pushes-plan-") as tmp:
            return make_cells(archs, phases, dirs, files, overrides, robot, seeds, tol, force_max, defaults, tmp)
    os.makedirs(scratch, exist_ok=True)
    cells = []
    for arch in archs:
        dcm, wb = arch.split("+")
        base = robot_override(robot) + [f"dcm_controller.type={dcm}", f"wholebody.mode={wb}",
                                        "scenario.log_joints=false"] + list(overrides)
        cfg = _core.resolve_config(files, base, defaults)  # refuses a bad config before anything runs
        sched = walking_schedule(files, base, defaults, scratch) if set(phases) - {"standing"} else {}
        sched["standing"] = {"push_time_s": STAND_PUSH_S, "heading_rad": 0.0, "stance": "both"}
        for phase in phases:
            for d in dirs:
                cells.append({"arch": arch, "phase": phase, "direction": d, "files": files, "defaults": defaults,
                              "base_overrides": base, "schedule": sched[phase], "seeds": list(seeds),
                              "tol": tol, "force_max": force_max, "config_yaml": cfg,
                              "bound": capture_bound(files, base, defaults, phase, sched[phase], d)})
    return cells


def _cells(args, defaults):
    archs = [a for a in ARCHS if a in (args.arch or ARCHS)]
    phases = [p for p in PHASES if p in (args.phase or PHASES)]
    dirs = [d for d in DIRECTIONS if d in (args.direction or DIRECTIONS)]
    cells = make_cells(archs, phases, dirs, args.config, args.set, args.robot, range(args.seeds), args.tol,
                       args.force_max, defaults, os.path.join(args.out, ".scratch", "plan"))
    return cells, archs, phases, dirs


def _meta_from_config(cfg_yaml):
    """robot name, realism and push body of a resolved config (its YAML text, where the fields that follow the
    robot file are written commented out)."""
    import re

    def field(name):
        m = re.search(rf'^\s*#?\s*{name}:\s*"?([^"\s#]+)', cfg_yaml, re.M)
        return m.group(1) if m else "?"
    return field("robot"), field("profile"), field("push_body")


def run(args):
    from . import _core
    from .cli import _command_defaults, _out_dir
    _check_args(args)
    out = _out_dir(args.out)
    defaults = _command_defaults()
    t0 = time.time()
    cells, archs, phases, dirs = _cells(args, defaults)
    jobs = args.jobs or os.cpu_count() or 1
    # Walking cells first (the longer runs), so that the two workers finish together.
    cells.sort(key=lambda c: c["phase"] == "standing")
    n = len(cells)
    print(f"[pushes] {n} cells ({len(archs)} architectures x {len(phases)} phases x {len(dirs)} directions), "
          f"{args.seeds} seeds, tolerance {args.tol:g} N, on {min(jobs, n)} worker processes", file=sys.stderr,
          flush=True)
    results = []

    def done(r):
        results.append(r)
        el = time.time() - t0
        i = len(results)
        print(f"[pushes] cell {i}/{n} {r['arch']} {r['phase']} {r['direction']}: {cell_text(r)} "
              f"({len(r['runs'])} runs); {el:.0f} s elapsed, eta {el / i * (n - i):.0f} s", file=sys.stderr,
              flush=True)

    scratch_root = os.path.join(out, ".scratch")
    try:
        if jobs == 1 or n == 1:
            _worker_scratch = os.path.join(scratch_root, "w0")
            for c in cells:
                done(search_cell(c, _worker_scratch))
        else:
            import multiprocessing as mp
            ctx = mp.get_context("spawn")  # a fresh interpreter per worker: the C++ core loaded once in each
            pool = ctx.Pool(min(jobs, n), initializer=_worker_init, initargs=(scratch_root,))
            try:
                for r in pool.imap_unordered(_search_task, cells, chunksize=1):
                    done(r)
                pool.close()
            finally:
                pool.terminate()
                pool.join()
    except KeyboardInterrupt:
        write_csv(os.path.join(out, "pushes.csv"), results)  # the cells finished so far
        print(f"[pushes] interrupted: {len(results)}/{n} cells in {out}/pushes.csv", file=sys.stderr)
        raise
    finally:
        shutil.rmtree(scratch_root, ignore_errors=True)
    order = {(c["arch"], c["phase"], c["direction"]): i for i, c in
             enumerate(sorted(cells, key=lambda c: (archs.index(c["arch"]), phases.index(c["phase"]),
                                                    dirs.index(c["direction"]))))}
    results.sort(key=lambda r: order[(r["arch"], r["phase"], r["direction"])])
    robot, realism, push_body = _meta_from_config(cells[0]["config_yaml"])
    walls = sorted(row["wall_s"] for r in results for row in r["runs"])
    meta = {"command": "dcmwalk " + " ".join(getattr(args, "argv", None) or ["pushes", "--out", out]),
            "version": f"dcmwalk {_core.version()}", "robot": robot, "realism": realism, "push_body": push_body,
            "push_height": results[0]["bound"]["push_height_m"], "push_lever": results[0]["bound"]["push_lever"],
            "seeds": ", ".join(str(s) for s in range(args.seeds)), "tol": args.tol, "force_max": args.force_max,
            "archs": archs, "phases": phases, "directions": dirs, "set": list(args.set), "jobs": min(jobs, n),
            "n_runs": len(walls), "wall_s": time.time() - t0,
            "cpu_s": sum(row.get("cpu_s", 0.0) for r in results for row in r["runs"]),
            "run_wall_median_s": walls[len(walls) // 2] if walls else float("nan")}
    write_csv(os.path.join(out, "pushes.csv"), results)
    meta["figures"] = write_figures(out, results, meta)
    meta["wall_s"] = time.time() - t0
    meta["load"] = " / ".join(f"{x:.1f}" for x in os.getloadavg())
    write_markdown(os.path.join(out, "pushes.md"), results, meta)
    with open(os.path.join(out, "pushes.md")) as f:
        print(f.read(), end="")
    print(f"wrote {out}/: pushes.md, pushes.csv, {', '.join(meta['figures'])}", file=sys.stderr)
    return 0


def add_parser(sub):
    from .cli import _add_config_args
    p = sub.add_parser(
        "pushes", help="the largest push survived per architecture, direction and gait phase (bisection over the "
                       "force of a 0.2 s push, every seed must survive); pushes.md, pushes.csv, polar figures",
        description=__doc__.split("\n\n")[0] + " Writes DIR/pushes.md (a table per phase), DIR/pushes.csv (every "
                    "run) and DIR/pushes_<architecture>.png (impulse against direction, one trace per phase). "
                    "Runs under nominal realism unless --set sim.profile says otherwise. Exit status 0 done, "
                    "2 bad input, 130 interrupted.")
    p.add_argument("--out", default="runs/pushes", metavar="DIR", help="output folder (default runs/pushes)")
    p.add_argument("--arch", action="append", choices=ARCHS,
                   help="restrict to an architecture (repeatable; default: all four)")
    p.add_argument("--phase", action="append", choices=PHASES, help="restrict to a phase (repeatable; default: all)")
    p.add_argument("--direction", action="append", choices=list(DIRECTIONS),
                   help="restrict to a direction in the heading frame (repeatable; default: all four)")
    p.add_argument("--seeds", type=int, default=2,
                   help="seeds 0 .. N-1; a force counts as survived only when every seed survives (default 2)")
    p.add_argument("--jobs", type=int, metavar="N", help="worker processes (default: one per core)")
    p.add_argument("--tol", type=float, default=2.5, metavar="NEWTON",
                   help="bisection resolution of the force [N] (default 2.5, i.e. 0.5 N s)")
    p.add_argument("--force-max", type=float, default=FORCE_MAX_N, metavar="NEWTON",
                   help=f"highest force tried [N] (default {FORCE_MAX_N:g}, i.e. {FORCE_MAX_N * PUSH_DURATION_S:g} N s)")
    _add_config_args(p)
    p.set_defaults(func=_cmd, argv=None)
    return p


def _cmd(args):
    from . import cli
    args.argv = sys.argv[1:] if sys.argv and sys.argv[1:2] == ["pushes"] else None
    try:
        return run(args)
    except (PushesError, cli.UsageError) as e:  # `python -m dcmwalk.cli` runs cli as __main__: catch its errors here
        print(f"dcmwalk: error: {e}", file=sys.stderr)
        return 2
