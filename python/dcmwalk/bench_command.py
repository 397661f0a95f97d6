"""`dcmwalk bench command`: the real-time factor of the whole `dcmwalk walk --no-figures` command (issue 13's
25x goal), start-up included, beside a baseline measured in the same run.

Each repetition runs the command twice in a fresh Python process, once as configured and once with the baseline's
overrides (default `sim.mesh_shapes=full`: the meshes as decoded instead of their hulls), alternating so that a
change of the machine's load hits both. Wall time is the parent's clock around the process; CPU time is the child's
user + system time (getrusage). The real-time factor is the simulated time (`duration_s` of the run's summary)
over the wall time. One run of each variant before the repetitions fills the compiled-model cache and is not
counted. On a loaded machine the wall time says more about the load than about the code: read the CPU column, and
measure the wall time when the machine is idle (the load average is printed before and after).

Usage: dcmwalk bench command [--reps N] [--baseline "a=1;b=2"] [--set "a=1;b=2"] [--distance M]
"""
import argparse
import json
import os
import resource
import shutil
import statistics
import subprocess
import sys
import tempfile
import time

_RUN = "import sys; from dcmwalk.cli import main; sys.exit(main())"


def _load():
    try:
        return os.getloadavg()[0]
    except OSError:
        return float("nan")


def _one(out, sets, distance):
    """One `dcmwalk walk --no-figures` process: (wall [s], CPU [s], simulated [s])."""
    cmd = [sys.executable, "-c", _RUN, "walk", "--no-figures", "--quiet", "--distance", str(distance), "--out", out]
    for s in sets:
        cmd += ["--set", s]
    r0 = resource.getrusage(resource.RUSAGE_CHILDREN)
    t0 = time.perf_counter()
    p = subprocess.run(cmd, stdout=subprocess.DEVNULL, stderr=subprocess.PIPE, text=True)
    wall = time.perf_counter() - t0
    r1 = resource.getrusage(resource.RUSAGE_CHILDREN)
    if p.returncode != 0:
        raise RuntimeError(f"walk exited with {p.returncode}: {p.stderr.strip()[-400:]}")
    cpu = (r1.ru_utime - r0.ru_utime) + (r1.ru_stime - r0.ru_stime)
    with open(os.path.join(out, "summary.json")) as f:
        sim = json.load(f)["duration_s"]
    return wall, cpu, sim


def _split(text):
    return [s for s in (text or "").split(";") if s.strip()]


def _fmt(xs, f="{:.2f}"):
    return f"{f.format(statistics.median(xs))} ({f.format(min(xs))}-{f.format(max(xs))})"


def main(argv=()):
    ap = argparse.ArgumentParser(prog="dcmwalk bench command", description=__doc__.splitlines()[0])
    ap.add_argument("--reps", type=int, default=5, help="repetitions of each variant (default 5)")
    ap.add_argument("--baseline", default="sim.mesh_shapes=full",
                    help="overrides of the baseline, ';'-separated (default sim.mesh_shapes=full)")
    ap.add_argument("--set", default="", help="overrides of both variants, ';'-separated")
    ap.add_argument("--distance", type=float, default=2.0, help="walk distance [m] (default 2: the demo walk)")
    args = ap.parse_args(list(argv))
    if args.reps < 1:
        print(f"dcmwalk bench command: error: --reps: expected an integer >= 1, got {args.reps}", file=sys.stderr)
        return 2
    common = _split(args.set)
    variants = {"as configured": common, "baseline (" + args.baseline + ")": common + _split(args.baseline)}
    tmp = tempfile.mkdtemp(prefix="dcmwalk-bench-command-")
    res = {k: [] for k in variants}
    load0 = _load()
    try:
        for name, sets in variants.items():  # warm-up: fills the model cache
            _one(os.path.join(tmp, "warmup"), sets, args.distance)
        for rep in range(args.reps):
            for name, sets in variants.items():
                res[name].append(_one(os.path.join(tmp, f"r{rep}"), sets, args.distance))
            print(f"[bench command] repetition {rep + 1}/{args.reps}", file=sys.stderr)
    except RuntimeError as e:
        print(f"dcmwalk bench command: {e}", file=sys.stderr)
        return 1
    finally:
        shutil.rmtree(tmp, ignore_errors=True)
    load1 = _load()
    print(f"`dcmwalk walk --no-figures --distance {args.distance:g}`, {args.reps} alternating runs per variant, "
          f"load average {load0:.1f} before, {load1:.1f} after; median (min-max)")
    print("| variant | wall [s] | CPU [s] | real-time factor, wall | real-time factor, CPU |")
    print("|---|---|---|---|---|")
    summary = {"bench": "command", "reps": args.reps, "load_before": load0, "load_after": load1, "variants": {}}
    for name, rows in res.items():
        wall, cpu, sim = zip(*rows)
        rtf_wall = [s / w for s, w in zip(sim, wall)]
        rtf_cpu = [s / c for s, c in zip(sim, cpu)]
        print(f"| {name} | {_fmt(wall)} | {_fmt(cpu)} | {_fmt(rtf_wall, '{:.1f}')} | {_fmt(rtf_cpu, '{:.1f}')} |")
        summary["variants"][name] = {"simulated_s": sim[0], "wall_s": list(wall), "cpu_s": list(cpu),
                                     "rtf_wall_median": statistics.median(rtf_wall),
                                     "rtf_cpu_median": statistics.median(rtf_cpu)}
    print(json.dumps(summary))
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
