"""The `dcmwalk` command.

Exit status: 0 success; 1 the run failed (the robot fell, a solver failed for good); 2 bad input (a config
field out of range, an unknown robot or frame, a goal or speed the planner cannot reach); 130 interrupted.
"""
import argparse
import json
import os
import shutil
import subprocess
import sys
import threading
import time

from . import _core, __version__, robots

ARCHS = [("mpc", "velocity"), ("mpc", "position"), ("instantaneous", "velocity"), ("instantaneous", "position")]

# The command line's own defaults, below the architecture presets, config files and --set (`dcmwalk config` marks
# them "command default"): runs are `nominal` unless asked otherwise, as in the demo, the README and Table I.
COMMAND_DEFAULTS = {"sim.profile": "nominal"}


def _command_defaults():
    return [f"{k}={v}" for k, v in COMMAND_DEFAULTS.items()]


_FIELDS = None


def config_fields():
    """Every config field (key -> unit, range, doc, default) from the C++ schema that validates and dumps them."""
    global _FIELDS
    if _FIELDS is None:
        _FIELDS = {f["key"]: f for f in json.loads(_core.config_fields_json())}
        for k, v in COMMAND_DEFAULTS.items():
            _FIELDS[k] = dict(_FIELDS[k], default=v)
    return _FIELDS


def field_default(key):
    return config_fields()[key]["default"]


def field_help(key, text=None):
    """Help of an option that stands for a config field: its description, unit and default, from the schema."""
    f = config_fields()[key]
    unit = f" [{f['unit']}]" if f["unit"] and f["unit"] != "-" else ""
    return f"{text or f['doc']}{unit} (default {f['default']}; config field {key})"


def field_choices(key):
    return [c.strip() for c in config_fields()[key]["range"].split("|")]


def _add_config_args(p):
    p.add_argument("--config", action="append", default=[], metavar="FILE",
                   help="YAML config file, or the name of a preset (`dcmwalk config --list-presets`); repeatable, "
                        "later files override earlier ones. `dcmwalk config` prints every field in force with its "
                        "unit, range and origin.")
    p.add_argument("--preset", action="append", dest="config", metavar="NAME",
                   help="a preset by name, e.g. --preset fast_gait (the same as --config NAME, in the same order)")
    p.add_argument("--set", action="append", default=[], metavar="KEY=VALUE",
                   help="override one field, e.g. --set planner.step_length_max=0.3 (repeatable)")
    robots.add_robot_arg(p)


def _overrides(args, extra=()):
    return robots.robot_override(getattr(args, "robot", None)) + list(extra) + list(args.set)


def _out_dir(path):
    """The output folder, created; an empty or unusable path is bad input naming --out (found by the fuzz test)."""
    if not path:
        raise UsageError("--out: expected a folder, got ''")
    try:
        os.makedirs(path, exist_ok=True)
    except OSError as e:
        raise UsageError(f"--out: expected a folder that can be created, got '{path}' ({e.strerror})") from None
    return path


def _wrote(out, since):
    """The files of `out` written since `since` (wall time), for the "wrote ..." line."""
    names = sorted(n for n in os.listdir(out)
                   if os.path.isfile(os.path.join(out, n)) and os.path.getmtime(os.path.join(out, n)) >= since - 1)
    return f"wrote {out}/: " + ", ".join(names)


def _progress(prefix):
    """A progress callback for long C++ runs: one line, rewritten in place on a terminal; when not on a terminal
    (a log, a pipe), the first and the last line only."""
    tty = sys.stderr.isatty()
    last = [0.0]
    started = [False]

    def cb(t, total, text=""):
        now = time.time()
        if now - last[0] < 0.5 and t < total:
            return
        last[0] = now
        msg = f"{prefix} {t:6.1f}/{total:.1f} s simulated {text}"
        if tty:
            print("\r" + msg + " " * 8, end="" if t < total else "\n", file=sys.stderr, flush=True)
        elif t >= total or not started[0]:
            print(msg, file=sys.stderr, flush=True)
        started[0] = True
    return cb


class UsageError(Exception):
    """Options that contradict each other (exit status 2)."""


# ------------------------------------------------------------------------------------------------ commands
def _list_presets():
    folder = os.path.join(os.environ["DCMWALK_DATA_DIR"], "presets")
    rows = []
    for name in sorted(os.listdir(folder)):
        if name.endswith(".yaml"):
            with open(os.path.join(folder, name)) as f:
                first = next((ln for ln in f if ln.startswith("#")), "# ")
            rows.append((name[:-5], first.lstrip("# ").strip().rstrip(":")))
    return rows


def cmd_config(args):
    if args.markdown:
        from . import docs
        print(docs.config_markdown(list(config_fields().values())), end="")
        return 0
    if args.list_presets:
        for name, purpose in _list_presets():
            print(f"{name:20s} {purpose}")
        print("use one with --preset NAME (or --config NAME) on any command")
        return 0
    print(_core.resolve_config(args.config, _overrides(args, _architecture_overrides(args)), _command_defaults()),
          end="")
    return 0


def _command_overrides(args):
    """Scenario fields from the command-line flags shared by plan and walk."""
    distance = getattr(args, "distance", None)
    velocity = [n for n, v in (("--speed", args.speed), ("--yaw-rate", args.yaw_rate), ("--duration", args.duration),
                               ("--distance", distance)) if v is not None]
    if args.goal is not None and velocity:
        raise UsageError(f"--goal walks to a pose (at the planner's nominal speed); {', '.join(velocity)} "
                         "command a velocity walk: give one or the other")
    if args.duration is not None and distance is not None:
        raise UsageError("--distance sets the duration (distance / speed): give --distance or --duration, not both")
    o = []
    if args.goal is not None:
        x, y, yaw = args.goal
        o += ["scenario.mode=goal", f"scenario.goal_x={x}", f"scenario.goal_y={y}", f"scenario.goal_yaw_deg={yaw}"]
    elif velocity:
        o.append("scenario.mode=velocity")
    if args.speed is not None:
        o.append(f"scenario.speed={args.speed}")
    if args.yaw_rate is not None:
        o.append(f"scenario.yaw_rate_deg={args.yaw_rate}")
    if args.duration is not None:
        o.append(f"scenario.duration={args.duration}")
        o.append("scenario.distance=0")  # the duration sets the walk, not the default distance
    if distance is not None:
        o.append(f"scenario.distance={distance}")
    return o


def cmd_plan(args):
    from . import report
    out = _out_dir(args.out)
    t0 = time.time()
    info = json.loads(_core.plan_json(args.config, _overrides(args, _command_overrides(args)), out,
                                      _command_defaults()))
    report.plan_figure(out, tuple(info["foot_geometry"]))
    print(f"planned {info['n_steps']} steps over {info['duration_s']:.2f} s "
          f"(planning took {info['plan_time_us']:.0f} us); {_wrote(out, t0)}")
    return 0


def cmd_sim(args):
    out = _out_dir(args.out)
    extra = [f"scenario.seed={args.seed}"] if args.seed is not None else []
    if args.realism:
        extra.append(f"sim.profile={args.realism}")
    summary = json.loads(_core.stand_json(args.config, _overrides(args, extra), args.stand, args.servo, out,
                                          _progress("[sim]"), _command_defaults()))
    print(json.dumps(summary, indent=2))
    return 1 if summary.get("fell") else 0


def _architecture_overrides(args):
    """--dcm-controller, --wholebody and --realism as config overrides (walk and config --dump share them)."""
    o = []
    if args.dcm_controller:
        o.append(f"dcm_controller.type={args.dcm_controller}")
    if args.wholebody:
        o.append(f"wholebody.mode={args.wholebody}")
    if args.realism:
        o.append(f"sim.profile={args.realism}")
    return o


def _walk_overrides(args):
    o = _command_overrides(args) + _architecture_overrides(args)
    if args.seed is not None:
        o.append(f"scenario.seed={args.seed}")
    if args.video or getattr(args, "rerun", False):
        o.append("scenario.save_replay=true")  # model.mjb and qpos.csv, for the video or the Rerun recording
    return _overrides(args, o)


def _file_stamp(path):
    """(inode, mtime_ns, size) of a file, None if absent: tells whether a run wrote it anew."""
    try:
        st = os.stat(path)
    except OSError:
        return None
    return (st.st_ino, st.st_mtime_ns, st.st_size)


def cmd_walk(args):
    out = _out_dir(args.out)
    t0 = time.time()
    overrides = _walk_overrides(args)
    before = _file_stamp(os.path.join(out, "summary.json"))  # a reused folder: the previous run's summary
    try:
        summary = json.loads(_core.walk_json(args.config, overrides, out,
                                             None if args.quiet else _progress("[walk]"), _command_defaults()))
    finally:
        # Figures, video and report are drawn from whatever the C++ side logged, also after a fall or Ctrl-C, but
        # only from this run's files: a config refused before the run leaves the previous run's files untouched.
        if os.path.exists(os.path.join(out, "log.csv")) and \
                _file_stamp(os.path.join(out, "summary.json")) not in (None, before):
            figs = []
            if not args.no_figures:
                from . import report  # matplotlib: imported only when drawing (about 0.6 s of CPU, issue 13)
                geom = tuple(json.load(open(os.path.join(out, "summary.json")))["foot_geometry"])  # robot file
                figs = report.walk_figures(out, geom)
            video = None
            if args.video:
                from . import video as vid
                try:
                    video = vid.render_video(out, progress=not args.quiet)
                except Exception as e:  # a missing GL stack must not lose the run's report
                    print(f"dcmwalk: warning: no video ({e})", file=sys.stderr)
            if not args.no_figures:
                report.write_report(out, figs, video)
            if getattr(args, "rerun", False):
                _write_rerun(out)
    # Why the run ends with status 1 is said also under --quiet, which silences progress and the summary only.
    if summary.get("fell"):
        print(f"[walk] fell at {summary.get('fall_time_s', 0):.2f} s: {summary.get('fall_reason')}", file=sys.stderr)
    if summary.get("failed"):
        print(f"[walk] run failed: {summary.get('failure')}", file=sys.stderr)
    if not args.quiet:
        keys = ("fell", "fall_reason", "distance_m", "mean_speed_mps",
                "dcm_error_rms_m", "dcm_error_max_m", "com_error_rms_m", "com_error_max_m",  # estimator frame
                "dcm_error_true_max_m", "com_error_true_max_m", "foot_placement_error_true_max_m",  # ground truth
                "drift_true_m", "goal_position_error_true_m", "zmp_error_rms_m", "foot_error_rms_m",
                "zmp_in_polygon_ratio")
        for k in keys:
            if k in summary:
                print(f"  {k:32s} {summary[k]}")
        from .runfiles import read_timing
        ct = read_timing(out).get("cycle_time_us", {}).get("total", {})
        if ct:
            print(f"  {'cycle_time_us':32s} median {ct['median']:.1f}  p99 {ct['p99']:.1f}")
        print(_wrote(out, t0))
    return 1 if summary.get("fell") or summary.get("failed") else 0


def _bin(name):
    here = os.path.join(os.path.dirname(__file__), "bin", f"dcmwalk-bench-{name}")
    if os.path.exists(here):
        return here
    return shutil.which(f"dcmwalk-bench-{name}")


BENCHES = {"planner": "time to plan a 20-step walk", "mpc": "DCM MPC solve time per backend (N = 200)",
           "ik": "whole-body IK tick per backend", "plant": "real-time factor of the MuJoCo plant alone",
           "tick": "full controller tick per architecture",
           "loop": "where a closed-loop walk's time goes: plant, controller (wall and CPU time), logging",
           "replay": "controller ticks of a recorded walk replayed in isolation: which ticks are slow, code or machine",
           "export": "write the DCM MPC and whole-body IK QPs of the bench walks as .npz files for qpsolvers (--out DIR)",
           "qp": "generic QP solvers on the files of `bench export` (DIR), each on its best formulation",
           "command": "real-time factor of the whole `dcmwalk walk --no-figures` command beside a baseline"}


def bench_tick(args):
    """Full controller tick (estimation, plan sampling, layer 2, layer 3) per architecture, as timed by the C++
    loop during a short closed-loop walk (the plant's own stepping is not included)."""
    import tempfile
    from .runfiles import read_timing
    rows = []
    for dcm, wb in ARCHS:
        out = tempfile.mkdtemp(prefix=f"dcmwalk-tick-{dcm}-{wb}-")
        s = json.loads(_core.walk_json([], [f"dcm_controller.type={dcm}", f"wholebody.mode={wb}", "scenario.speed=0.15",
                                            "scenario.distance=0.6", "scenario.log_joints=false"], out, None))
        ct = read_timing(out)["cycle_time_us"]
        rows.append((dcm, wb, ct, s))
    print("| DCM controller | whole-body | ticks | total median [us] | total p99 [us] | estimation | plan previews | "
          "DCM ctrl | ZMP-CoM | QP-IK | robot fell |")
    print("|---|---|---|---|---|---|---|---|---|---|---|")
    for dcm, wb, ct, s in rows:
        med = lambda k: ct[k]["median"]  # noqa: E731
        print(f"| {dcm} | {wb} | {int(round(s['duration_s'] / 0.01))} | {ct['total']['median']:.1f} | "
              f"{ct['total']['p99']:.1f} | {med('estimation'):.1f} | {med('planner'):.1f} | "
              f"{med('dcm_controller'):.1f} | {med('zmp_com'):.1f} | {med('wholebody'):.1f} | {s['fell']} |")
    print(json.dumps({"bench": "tick", "results": [
        {"dcm_controller": d, "wholebody": w, "median_us": c["total"]["median"], "p99_us": c["total"]["p99"]}
        for d, w, c, _ in rows]}))
    return 0


def cmd_bench(args):
    if args.name == "command":
        from . import bench_command
        return bench_command.main(args.extra)
    if args.name in ("export", "qp"):
        from . import bench_qp
        return bench_qp.main(["export" if args.name == "export" else "compare"] + args.extra)
    if args.name == "tick":
        if any(a in ("-h", "--help") for a in args.extra):
            print("usage: dcmwalk bench tick\n\n" + bench_tick.__doc__.strip())
            return 0
        if args.extra:
            print(f"dcmwalk bench tick: error: unrecognized arguments: {' '.join(args.extra)}", file=sys.stderr)
            return 2
        return bench_tick(args)
    exe = _bin(args.name)
    if exe is None:
        print(f"dcmwalk: error: benchmark executable dcmwalk-bench-{args.name} is not installed", file=sys.stderr)
        return 2
    rc = subprocess.call([exe] + args.extra)
    if rc == 0 and args.name == "mpc" and not any(a in ("-h", "--help") for a in args.extra):
        from . import bench_osqp  # OSQP exists only as a Python wheel: timed with its own solve-time counter
        rc = bench_osqp.main()  # its own status: 1 when the export run or an OSQP solve failed
    return rc


def cmd_benchmark(args):
    from . import table1
    return table1.run(args)


def build_parser():
    p = argparse.ArgumentParser(prog="dcmwalk", description=(
        "DCM-based walking for humanoid robots after Romualdi et al. (Humanoids 2018): unicycle footstep and "
        "DCM planning, DCM MPC or instantaneous DCM control, ZMP-CoM control, whole-body QP inverse kinematics "
        "(position or velocity controlled), on a MuJoCo plant of the robot (default: iCub v2.5)."),
        epilog="Exit status: 0 ok, 1 the robot fell or a run failed, 2 bad input.")
    p.add_argument("--version", action="version", version=f"dcmwalk {__version__}")
    sub = p.add_subparsers(dest="command", required=True, metavar="COMMAND")

    def add_arch_args(q):
        q.add_argument("--dcm-controller", choices=field_choices("dcm_controller.type"),
                       help=field_help("dcm_controller.type", "Layer 2 DCM controller"))
        q.add_argument("--wholebody", choices=field_choices("wholebody.mode"),
                       help=field_help("wholebody.mode", "Layer 3 whole-body QP variant"))

    def add_realism_args(q):
        q.add_argument("--realism", choices=field_choices("sim.profile"), help=field_help("sim.profile"))
        q.add_argument("--seed", type=int, help=field_help("scenario.seed"))

    c = sub.add_parser("config", help="print the config in force, each field with unit, range and origin",
                       description="Prints the config in force for the chosen architecture, files and --set: "
                                   "every field with its unit, range, description and where its value comes from "
                                   "(default, command default, architecture preset, FILE:LINE, command line). "
                                   "Runs the same checks as walk. The output reads back with --config and keeps "
                                   "the architecture presets in force (the fields they set are commented out).")
    c.add_argument("--dump", action="store_true",
                   help="the same output (kept for scripts): every field, documented, reading back as a config")
    c.add_argument("--list-presets", action="store_true", help="list the presets (--preset NAME) with their purpose")
    c.add_argument("--markdown", action="store_true",
                   help="the configuration reference (docs/configuration.md): one table per section, every field "
                        "with type, unit, range, schema default and description")
    add_arch_args(c)
    c.add_argument("--realism", choices=field_choices("sim.profile"), help=field_help("sim.profile"))
    _add_config_args(c)
    c.set_defaults(func=cmd_config)

    def add_command_args(q):
        q.add_argument("--goal", nargs=3, type=float, metavar=("X", "Y", "YAW_DEG"),
                       help="walk to this pose [m, m, deg] in the frame of the start pose, at the planner's "
                            f"nominal speed (default {field_default('scenario.goal_x')} "
                            f"{field_default('scenario.goal_y')} {field_default('scenario.goal_yaw_deg')} "
                            "in goal mode); not with --speed, --yaw-rate, --duration, --distance")
        q.add_argument("--speed", type=float, metavar="V", help=field_help("scenario.speed"))
        q.add_argument("--yaw-rate", type=float, metavar="W", help=field_help("scenario.yaw_rate_deg"))
        q.add_argument("--duration", type=float, metavar="T",
                       help=field_help("scenario.duration", "Duration of the velocity command, instead of "
                                                            "--distance"))

    pl = sub.add_parser("plan", help="plan footsteps, feet and DCM trajectories; write CSVs and plan.png")
    add_command_args(pl)
    pl.add_argument("--distance", type=float, metavar="D",
                    help=field_help("scenario.distance", "Walk length at --speed (sets the duration)"))
    pl.add_argument("--out", required=True, metavar="DIR", help="output folder")
    _add_config_args(pl)
    pl.set_defaults(func=cmd_plan)

    s = sub.add_parser("sim", help="run the simulated robot alone (standing in its home posture)")
    s.add_argument("--stand", type=float, default=10.0, metavar="SECONDS", help="how long to stand [s] (default 10)")
    s.add_argument("--servo", choices=["position", "velocity"], default="position",
                   help="low-level servo mode (default position)")
    add_realism_args(s)
    s.add_argument("--out", required=True, metavar="DIR", help="output folder")
    _add_config_args(s)
    s.set_defaults(func=cmd_sim)

    w = sub.add_parser("walk", help="one closed-loop walk; writes log.csv, summary.json, figures, report.md")
    add_arch_args(w)
    add_command_args(w)
    w.add_argument("--distance", type=float, metavar="D",
                   help=field_help("scenario.distance", "Walk length at --speed (sets the duration)"))
    add_realism_args(w)
    w.add_argument("--out", default="runs/walk", metavar="DIR", help="run folder (default runs/walk)")
    w.add_argument("--video", action="store_true", help="also render video.mp4 (headless MuJoCo; also with "
                                                        "--no-figures)")
    w.add_argument("--no-figures", action="store_true", help="skip figures and report (faster sweeps)")
    w.add_argument("--rerun", action="store_true", help="also write a Rerun recording run.rrd (as `dcmwalk view`)")
    w.add_argument("--quiet", action="store_true",
                   help="no progress, no summary printout (a fall or a failed run is still reported)")
    _add_config_args(w)
    w.set_defaults(func=cmd_walk)

    b = sub.add_parser("bench", help="micro-benchmarks: " + "; ".join(f"{k}: {v}" for k, v in BENCHES.items()))
    b.add_argument("name", choices=sorted(BENCHES))
    b.add_argument("extra", nargs=argparse.REMAINDER, help="arguments passed to the benchmark executable")
    b.set_defaults(func=cmd_bench)

    t = sub.add_parser("benchmark", help="reproduce the paper's Table I: maximum straight walking speed per "
                                         "architecture (bisection over speed, 10 m walks, nominal realism)",
                       formatter_class=argparse.ArgumentDefaultsHelpFormatter)
    t.add_argument("--out", default="runs/table1", metavar="DIR",
                   help="output folder (table1.csv, table1.md, one run folder per trial walk)")
    t.add_argument("--distance", type=float, default=10.0, help="walk length of each trial [m]")
    t.add_argument("--v-min", type=float, default=0.1, help="lowest speed tried [m/s]")
    t.add_argument("--v-max", type=float, default=0.6, help="highest speed tried [m/s]")
    t.add_argument("--tol", type=float, default=0.02, help="bisection resolution [m/s]")
    t.add_argument("--jobs", type=int, default=None, help="same as --workers (kept for old scripts)")
    t.add_argument("--workers", type=int, metavar="N",
                   help="Dask LocalCluster worker processes (default: one per core); with --scheduler: wait for N")
    t.add_argument("--scheduler", metavar="ADDRESS", help="a running Dask scheduler (default: a LocalCluster here)")
    t.add_argument("--seed", type=int, default=0, help="first seed of the plant's random draws")
    t.add_argument("--seeds", type=int, default=1,
                   help="a speed counts as walked only if the walk succeeds for this many seeds")
    t.add_argument("--arch", action="append", choices=[f"{a}+{b}" for a, b in ARCHS],
                   help="restrict to some architectures (repeatable; default: all four)")
    _add_config_args(t)
    t.set_defaults(func=cmd_benchmark)
    robots.add_parsers(sub, _add_config_args)
    _add_sweep(sub)
    from . import robustness  # `dcmwalk robustness`: python/dcmwalk/robustness.py
    robustness.add_parser(sub)
    from . import pushes  # `dcmwalk pushes`: python/dcmwalk/pushes.py
    pushes.add_parser(sub)
    _add_view(sub)
    _add_report(sub)
    return p


# ------------------------------------------------------------------------ sweeps, viewer, side-by-side reports
def cmd_sweep(args):
    from . import sweep
    try:
        df = sweep.run(args.spec, args.out, scheduler=args.scheduler, workers=args.workers, quiet=args.quiet)
    except sweep.SpecError as e:
        print(f"dcmwalk: error: {e}", file=sys.stderr)
        return 2
    counts = df["status"].value_counts().to_dict()
    print(f"{len(df)} walks: " + ", ".join(f"{v} {k}" for k, v in sorted(counts.items())) +
          f"; wrote {args.out}/results.parquet, {args.out}/results.csv, {args.out}/sweep.md")
    return 0 if set(counts) <= {"ok", "fallen"} else 1


def _add_sweep(sub):
    s = sub.add_parser("sweep", help="many walks from a sweep spec (grid and random values of config fields, seeds, "
                                     "architectures, robots) as tasks on Dask distributed; one results table",
                       description="Runs the walks of SPEC (see python/dcmwalk/sweep.py for its keys) as Dask tasks, "
                                   "each in DIR/runs/<id>; a rerun skips the walks already finished. Writes "
                                   "DIR/results.parquet, DIR/results.csv, DIR/figures/, DIR/sweep.md. Exit status 0 "
                                   "if every walk ran (walked or fell), 1 if some failed or were refused, 2 bad spec.")
    s.add_argument("spec", metavar="SPEC.yaml")
    s.add_argument("--out", required=True, metavar="DIR", help="sweep folder")
    s.add_argument("--scheduler", metavar="ADDRESS",
                   help="a running Dask scheduler, e.g. tcp://HEAD:8786 (default: a LocalCluster here)")
    s.add_argument("--workers", type=int, metavar="N",
                   help="LocalCluster: worker processes (default: one per core); with --scheduler: wait for N")
    s.add_argument("--quiet", action="store_true", help="no progress line")
    s.set_defaults(func=cmd_sweep)


def _write_rerun(out):
    from . import viewer
    try:
        path, n_states = viewer.write_recording(out)
    except Exception as e:  # the run itself is on disk; a recording that cannot be written must not lose it
        print(f"dcmwalk: warning: no Rerun recording ({type(e).__name__}: {e})", file=sys.stderr)
        return None
    if not n_states:
        print(f"dcmwalk: warning: {out} has no model.mjb + qpos.csv: the recording has no robot meshes",
              file=sys.stderr)
    return path


def cmd_view(args):
    path = _write_rerun(args.run_dir)
    if path is None:
        return 1
    print(f"wrote {path} (open it with `rerun {path}`)")
    return 0


def _add_view(sub):
    v = sub.add_parser("view", help="write a Rerun recording of a run folder (RUN_DIR/run.rrd): robot meshes, "
                                    "footsteps, support polygons, DCM/ZMP/CoM in 3D and as time series")
    v.add_argument("run_dir", metavar="RUN_DIR")
    v.set_defaults(func=cmd_view)


def cmd_report(args):
    from . import multireport
    try:
        path = multireport.write_report(args.run_dirs, args.out, args.label)
    except multireport.ReportError as e:
        print(f"dcmwalk: error: {e}", file=sys.stderr)
        return 2
    print(f"wrote {path}")
    return 0


def _add_report(sub):
    r = sub.add_parser("report", help="several runs side by side in one report: DCM, ZMP and CoM tracking "
                                      "overlaid, the summary metrics as one table")
    r.add_argument("run_dirs", nargs="+", metavar="RUN_DIR")
    r.add_argument("--out", default="runs/compare", metavar="DIR", help="report folder (default runs/compare)")
    r.add_argument("--label", action="append", metavar="NAME",
                   help="name of each run in the legends, in order (default: the folder names)")
    r.set_defaults(func=cmd_report)


def _sigterm_as_interrupt(signum, frame):
    """SIGTERM takes the same path as Ctrl-C: the C++ loop sees it at its next signal check, stops, flushes the
    log and writes summary.json with interrupted: true."""
    raise KeyboardInterrupt("SIGTERM")


def main(argv=None):
    """Exit status: 0 success, 1 the robot fell or the run failed (an internal error, a file that cannot be
    written, any other exception), 2 bad input, 130 interrupted (Ctrl-C or SIGTERM). Never a traceback, unless
    DCMWALK_TRACEBACK=1."""
    import signal
    if threading.current_thread() is threading.main_thread():
        signal.signal(signal.SIGTERM, _sigterm_as_interrupt)
    args = build_parser().parse_args(argv)
    try:
        if os.environ.get("DCMWALK_TEST_RAISE"):  # hidden test hook (python/tests/test_errors.py)
            _core._raise_for_test(os.environ["DCMWALK_TEST_RAISE"])
        return args.func(args)
    except (_core.ConfigError, _core.PlanError, UsageError) as e:
        print(f"dcmwalk: error: {e}", file=sys.stderr)
        return 2
    except KeyboardInterrupt as e:
        what = "SIGTERM" if str(e) == "SIGTERM" else "Ctrl-C"
        print(f"\ndcmwalk: interrupted ({what}; the log written so far is kept)", file=sys.stderr)
        return 130
    except Exception as e:
        if os.environ.get("DCMWALK_TRACEBACK") == "1":
            raise
        if isinstance(e, _core.InternalError):
            print(f"dcmwalk: internal error (a bug, please report it): {e}", file=sys.stderr)
        else:
            print(f"dcmwalk: error: the run failed: {type(e).__name__}: {e}", file=sys.stderr)
        return 1


if __name__ == "__main__":
    sys.exit(main())
