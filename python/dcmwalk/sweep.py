"""`dcmwalk sweep`: many closed-loop walks as tasks of a Dask distributed cluster.

A sweep spec (YAML) names what every walk shares and what varies:

    config: [presets/fast_gait.yaml]       # config files of every walk (relative to the spec's folder)
    set: {sim.profile: nominal}            # fixed field overrides of every walk
    scenario: {speed: 0.2, distance: 2}    # scenario.<field> of every walk
    architectures: [mpc+position, instantaneous+velocity]   # or "all" (default: the config's own)
    robots: [icub_v2_5]                    # robot names or files (default: the config's own)
    seeds: 3                               # seeds 0, 1, 2 (or a list: [0, 5, 7])
    grid:                                  # every combination of these values
      zmp_com.kp_zmp: [1.0, 2.0]
    random:                                # samples drawn uniformly, reproducibly from `seed`
      samples: 4
      seed: 0
      fields:
        dcm_controller.mpc.zmp_weight: [0.1, 10.0]           # [low, high]
        wholebody.foot_kp: {low: 30, high: 90, log: false, integer: true}
    metrics: [dcm_error_max_m, com_error_max_m]              # y axes of the summary figures
    keep_states: false      # write and keep model.mjb + qpos.csv of each walk (scenario.save_replay; for
                            # `dcmwalk view` with the robot's meshes; ~50 MB each)
    figures: false          # draw each walk's own figures and report.md
    timeout_s: 0            # per-walk wall-time limit (0: none)

The walks are the product architectures x robots x seeds x grid points x random samples. Each walk is one Dask
task that runs `dcmwalk walk` in a child process (the C++ core holds the GIL for the whole walk, and a child
process keeps a crash or a MuJoCo error from taking the worker down) in its own folder DIR/runs/<id>, where <id>
is derived from the walk's config files and overrides, so that a rerun of the same spec finds the finished walks
(summary.json complete: written at the end and not interrupted) and skips them. A walk refused for bad input
(exit status 2, e.g. a field out of range) or that crashed is a row with its status and message; the sweep goes on.

Outputs: DIR/results.parquet and DIR/results.csv (one row per walk: id, status, the swept values, and every key
of summary.json and timing.json flattened with dots, e.g. `dcm_error_max_m`, `cycle_time_us.total.median`), DIR/figures/<field>.png (each metric
against each swept field, one series per architecture) and DIR/sweep.md.
"""
import hashlib
import itertools
import json
import math
import os
import shutil
import subprocess
import sys
import time

from .runfiles import read_timing

ARCHS = ["mpc+velocity", "mpc+position", "instantaneous+velocity", "instantaneous+position"]
DEFAULT_METRICS = ["dcm_error_max_m", "com_error_max_m", "zmp_error_rms_m", "zmp_in_polygon_ratio", "distance_m"]
SPEC_KEYS = {"config", "set", "scenario", "realism", "architectures", "robots", "seeds", "grid", "random",
             "metrics", "keep_states", "figures", "timeout_s", "name"}


class SpecError(ValueError):
    """A sweep spec that cannot be run; the message names the key, what was expected and what was given."""


# ------------------------------------------------------------------------------------------------ spec
def _value_text(v):
    """A Python value as the text of a --set override."""
    if isinstance(v, bool):
        return "true" if v else "false"
    if isinstance(v, (list, tuple)):
        return "[" + ",".join(_value_text(x) for x in v) + "]"
    if isinstance(v, float):
        return repr(v)
    return str(v)


def _as_list(v, key):
    if isinstance(v, (list, tuple)):
        if not v:
            raise SpecError(f"{key}: expected a non-empty list, got []")
        return list(v)
    return [v]


def _random_field(name, r):
    """A random range as (low, high, log, integer)."""
    key = f"random.fields.{name}"
    if isinstance(r, (list, tuple)) and len(r) == 2:
        lo, hi, log, integer = r[0], r[1], False, False
    elif isinstance(r, dict) and "low" in r and "high" in r:
        unknown = set(r) - {"low", "high", "log", "integer"}
        if unknown:
            raise SpecError(f"{key}: expected keys low, high, log, integer, got {sorted(unknown)}")
        lo, hi, log, integer = r["low"], r["high"], bool(r.get("log", False)), bool(r.get("integer", False))
    else:
        raise SpecError(f"{key}: expected [low, high] or {{low, high, log, integer}}, got {r!r}")
    try:
        lo, hi = float(lo), float(hi)
    except (TypeError, ValueError):
        raise SpecError(f"{key}: expected numbers low <= high, got {r!r}") from None
    if not (math.isfinite(lo) and math.isfinite(hi) and lo <= hi) or (log and lo <= 0):
        raise SpecError(f"{key}: expected finite low <= high{' > 0 (log)' if log else ''}, got [{lo}, {hi}]")
    return lo, hi, log, integer


def _config_path(c, base):
    """A config file of the spec as an absolute path: relative to the spec's folder, or a preset's name."""
    path = c if os.path.isabs(c) else os.path.join(base, c)
    if os.path.exists(path):
        return path
    preset = os.path.join(os.path.dirname(os.path.abspath(__file__)), "data", "presets", f"{c}.yaml")
    if os.sep not in c and os.path.exists(preset):
        return preset
    raise SpecError(f"config: expected an existing config file or a preset name, got {c}")


def load_spec(path):
    """Reads and checks a sweep spec; config paths become absolute (relative to the spec's folder)."""
    import yaml
    try:
        with open(path) as f:
            spec = yaml.safe_load(f) or {}
    except OSError as e:
        raise SpecError(f"{path}: cannot read the sweep spec ({e.strerror})") from None
    except yaml.YAMLError as e:
        raise SpecError(f"{path}: not valid YAML ({e})") from None
    if not isinstance(spec, dict):
        raise SpecError(f"{path}: expected a mapping of sweep keys, got {type(spec).__name__}")
    unknown = set(spec) - SPEC_KEYS
    if unknown:
        raise SpecError(f"{path}: unknown keys {sorted(unknown)}; expected some of {sorted(SPEC_KEYS)}")
    base = os.path.dirname(os.path.abspath(path))
    spec["config"] = [_config_path(c, base) for c in _as_list(spec["config"], "config")] if spec.get("config") else []
    for key in ("set", "scenario", "grid"):
        if not isinstance(spec.get(key, {}) or {}, dict):
            raise SpecError(f"{key}: expected a mapping field: value, got {spec[key]!r}")
        spec[key] = spec.get(key) or {}
    for k, v in spec["grid"].items():
        spec["grid"][k] = _as_list(v, f"grid.{k}")
    archs = spec.get("architectures")
    if archs in (None, "config"):
        spec["architectures"] = [None]
    else:
        archs = ARCHS if archs == "all" else _as_list(archs, "architectures")
        for a in archs:
            if a not in ARCHS:
                raise SpecError(f"architectures: expected 'all' or some of {ARCHS}, got {a!r}")
        spec["architectures"] = archs
    spec["robots"] = _as_list(spec["robots"], "robots") if spec.get("robots") else [None]
    seeds = spec.get("seeds")
    if seeds is None:
        spec["seeds"] = [None]
    elif isinstance(seeds, int) and not isinstance(seeds, bool):
        if seeds < 1:
            raise SpecError(f"seeds: expected a count >= 1 or a list of seeds, got {seeds}")
        spec["seeds"] = list(range(seeds))
    else:
        spec["seeds"] = [int(s) for s in _as_list(seeds, "seeds")]
    rnd = spec.get("random") or {}
    if rnd:
        if not isinstance(rnd, dict) or "fields" not in rnd or not isinstance(rnd["fields"], dict):
            raise SpecError(f"random: expected {{samples, seed, fields: {{field: [low, high]}}}}, got {rnd!r}")
        n = rnd.get("samples", 1)
        if not isinstance(n, int) or n < 1:
            raise SpecError(f"random.samples: expected an integer >= 1, got {n!r}")
        rnd = {"samples": n, "seed": int(rnd.get("seed", 0)),
               "fields": {k: _random_field(k, v) for k, v in rnd["fields"].items()}}
    spec["random"] = rnd
    spec["metrics"] = _as_list(spec.get("metrics") or DEFAULT_METRICS, "metrics")
    spec["keep_states"] = bool(spec.get("keep_states", False))
    spec["figures"] = bool(spec.get("figures", False))
    spec["timeout_s"] = float(spec.get("timeout_s", 0) or 0)
    return spec


def _random_samples(rnd):
    """The random samples as a list of {field: value}, drawn from rnd['seed'] alone (reproducible)."""
    if not rnd:
        return [{}]
    import numpy as np
    rng = np.random.default_rng(rnd["seed"])
    samples = []
    for _ in range(rnd["samples"]):
        s = {}
        for name, (lo, hi, log, integer) in rnd["fields"].items():
            x = math.exp(rng.uniform(math.log(lo), math.log(hi))) if log else rng.uniform(lo, hi)
            s[name] = int(round(x)) if integer else float(x)
        samples.append(s)
    return samples


def expand(spec):
    """The walks of a spec: a list of dicts {id, swept: {column: value}, config: [files], overrides: [k=v]}."""
    fixed = [f"{k}={_value_text(v)}" for k, v in spec["set"].items()]
    if spec.get("realism"):
        fixed.append(f"sim.profile={spec['realism']}")
    if spec["keep_states"]:
        fixed.append("scenario.save_replay=true")  # model.mjb + qpos.csv, for `dcmwalk view` and videos
    for k, v in spec["scenario"].items():
        fixed.append(f"{k if k.startswith('scenario.') else 'scenario.' + k}={_value_text(v)}")
    if any(k in spec["scenario"] for k in ("speed", "distance", "duration", "yaw_rate_deg")) and \
            "mode" not in spec["scenario"]:
        fixed.insert(0, "scenario.mode=velocity")
    grid_keys = list(spec["grid"])
    walks = []
    for arch, robot, seed, point, sample in itertools.product(
            spec["architectures"], spec["robots"], spec["seeds"],
            itertools.product(*[spec["grid"][k] for k in grid_keys]), enumerate(_random_samples(spec["random"]))):
        swept, o = {}, list(fixed)
        if arch is not None:
            dcm, wb = arch.split("+")
            swept.update({"architecture": arch})
            o += [f"dcm_controller.type={dcm}", f"wholebody.mode={wb}"]
        if robot is not None:
            swept["robot"] = robot
            o.append(f"robot={robot}")
        if seed is not None:
            swept["scenario.seed"] = seed
            o.append(f"scenario.seed={seed}")
        for k, v in zip(grid_keys, point):
            swept[k] = v
            o.append(f"{k}={_value_text(v)}")
        if spec["random"]:
            swept["random_sample"] = sample[0]
            for k, v in sample[1].items():
                swept[k] = v
                o.append(f"{k}={_value_text(v)}")
        walks.append({"id": walk_id(swept, spec["config"], o), "swept": swept, "config": list(spec["config"]),
                      "overrides": o})
    ids = [w["id"] for w in walks]
    if len(set(ids)) != len(ids):
        raise SpecError("grid/random: expected distinct walks, got the same walk twice (a value repeated?)")
    return walks


def walk_id(swept, config, overrides):
    """A folder name for a walk: readable parts and a hash of everything that defines the walk."""
    h = hashlib.sha1(json.dumps([sorted(config), overrides]).encode()).hexdigest()[:10]
    parts = []
    if "architecture" in swept:
        parts.append(swept["architecture"].replace("+", "-"))
    if "robot" in swept:
        parts.append(os.path.splitext(os.path.basename(str(swept["robot"])))[0])
    if "scenario.seed" in swept:
        parts.append(f"s{swept['scenario.seed']}")
    return "-".join(parts + [h])


# ------------------------------------------------------------------------------------------------ one walk
def _complete_summary(run_dir):
    """summary.json of a finished walk (written at its end, not interrupted), or None."""
    try:
        with open(os.path.join(run_dir, "summary.json")) as f:
            s = json.load(f)
    except (OSError, ValueError):
        return None
    if not isinstance(s, dict) or "fell" not in s or s.get("interrupted"):
        return None
    return s


def finished_record(run_dir):
    """The record of a walk finished by an earlier sweep, or None if it must run (again)."""
    s = _complete_summary(run_dir)
    if s is None:
        return None
    try:
        with open(os.path.join(run_dir, "sweep_status.json")) as f:
            st = json.load(f)
    except (OSError, ValueError):
        status = "fallen" if s.get("fell") else "failed" if s.get("failed") else "ok"
        st = {"rc": 0 if status == "ok" else 1, "status": status, "error": s.get("failure", "") or "",
              "wall_s": float("nan")}
    return dict(st, summary=s, timing=read_timing(run_dir), resumed=True)


def _worker_address():
    """The address of the Dask worker running the current task ('' outside a worker)."""
    try:
        from distributed import get_worker
        return get_worker().address
    except (ImportError, ValueError):
        return ""


def run_walk(run_dir, config, overrides, keep_states=False, figures=False, timeout_s=0.0):
    """One walk (a Dask task): `dcmwalk walk` in a child process; returns {status, rc, error, wall_s, summary,
    timing} (summary.json and timing.json of the walk).

    status: ok (walked to the end), fallen, failed (exit 1 without a fall: the run failed, e.g. a solver for good or
    a replan refused mid-walk; `error` holds summary.json's `failure`), error (exit 2:
    the config or the command was refused; `error` holds the message), crashed (killed by a signal, timed out or
    any other exit status)."""
    done = finished_record(run_dir)
    if done is not None:
        return done
    os.makedirs(run_dir, exist_ok=True)
    try:
        os.remove(os.path.join(run_dir, "summary.json"))  # an interrupted walk's summary: not this walk's result
    except OSError:
        pass
    cmd = [sys.executable, "-m", "dcmwalk.cli", "walk", "--quiet", "--out", run_dir]
    if not figures:
        cmd.append("--no-figures")
    for c in config:
        cmd += ["--config", c]
    for o in overrides:
        cmd += ["--set", o]
    t0 = time.time()
    try:
        p = subprocess.run(cmd, capture_output=True, text=True, timeout=timeout_s or None)
        rc, err = p.returncode, p.stderr.strip()
    except subprocess.TimeoutExpired as e:
        rc, err = -9, f"timed out after {timeout_s:g} s " + ((e.stderr or b"").decode(errors="replace")[-300:]
                                                           if isinstance(e.stderr, bytes) else "")
    wall = time.time() - t0
    summary = _complete_summary(run_dir) or {}
    if rc == 0:
        status = "ok"
    elif rc == 1:
        status = "fallen" if summary.get("fell") else "failed"
    elif rc == 2:
        status = "error"
    else:
        status = "crashed"
    lines = [ln for ln in err.splitlines() if ln.strip()]
    error = "" if status in ("ok", "fallen") else \
        (summary.get("failure") if status == "failed" and summary.get("failure") else
         lines[-1] if lines else f"exit status {rc}")
    if error.startswith("dcmwalk: error: "):
        error = error[len("dcmwalk: error: "):]
    if not keep_states:
        for name in ("model.mjb", "qpos.csv"):
            try:
                os.remove(os.path.join(run_dir, name))
            except OSError:
                pass
    st = {"rc": rc, "status": status, "error": error, "wall_s": wall, "worker": _worker_address(),
          "config": config, "overrides": overrides}
    with open(os.path.join(run_dir, "sweep_status.json"), "w") as f:
        json.dump(st, f, indent=1)
    return dict(st, summary=summary, timing=read_timing(run_dir), resumed=False)


# ------------------------------------------------------------------------------------------------ engine
def connect(scheduler=None, workers=None):
    """A Dask client: on the scheduler at `scheduler` (waiting for `workers` workers if given), else on a
    LocalCluster of `workers` single-threaded worker processes (default: one per core) on 127.0.0.1."""
    from distributed import Client, LocalCluster
    if scheduler:
        try:
            client = Client(scheduler, timeout="30s")
        except (OSError, TimeoutError, ValueError) as e:
            raise SpecError(f"--scheduler: expected the address of a running Dask scheduler, got {scheduler} "
                            f"({type(e).__name__}: {e})") from None
        if workers:
            try:
                client.wait_for_workers(workers, timeout=120)
            except TimeoutError:
                n = len(client.scheduler_info(n_workers=-1)["workers"])
                client.close()
                raise SpecError(f"--workers: expected {workers} workers on {scheduler} within 120 s, got {n}") \
                    from None
        return client, None
    n = workers or os.cpu_count() or 1
    cluster = LocalCluster(n_workers=n, threads_per_worker=1, processes=True, host="127.0.0.1",
                           dashboard_address=None, silence_logs=40)
    return Client(cluster), cluster


def close(client, cluster):
    client.close()
    if cluster is not None:
        cluster.close()


class Progress:
    """One line: walks done (of which resumed), failed, fallen, elapsed and estimated time left."""

    def __init__(self, total, resumed, prefix="[sweep]", stream=None):
        self.total, self.resumed, self.prefix = total, resumed, prefix
        self.done, self.failed, self.fallen = resumed, 0, 0
        self.stream = stream or sys.stderr
        self.tty = self.stream.isatty()
        self.t0 = time.time()
        self.last = 0.0
        self.printed = None

    def add(self, rec):
        if rec["status"] == "fallen":
            self.fallen += 1
        elif rec["status"] != "ok":
            self.failed += 1
        if not rec.get("resumed"):
            self.done += 1
        self.show()

    def count_resumed(self, rec):
        if rec["status"] == "fallen":
            self.fallen += 1
        elif rec["status"] != "ok":
            self.failed += 1

    def line(self):
        el = time.time() - self.t0
        ran = self.done - self.resumed
        left = self.total - self.done
        eta = f"{el / ran * left:.0f} s" if ran else "?"
        return (f"{self.prefix} {self.done}/{self.total} done ({self.resumed} resumed), {self.failed} failed, "
                f"{self.fallen} fallen, {el:.0f} s elapsed, ETA {eta}")

    def show(self, final=False):
        now = time.time()
        if self.tty:
            if final or now - self.last > 0.2:
                print("\r" + self.line() + " " * 4, end="\n" if final else "", file=self.stream, flush=True)
                self.last = now
        elif (final and self.printed != (self.done, self.failed, self.fallen)) or now - self.last > 5.0 or \
                (self.done == self.total and not final):
            print(self.line(), file=self.stream, flush=True)
            self.last, self.printed = now, (self.done, self.failed, self.fallen)


def run_records(client, tasks, progress=None):
    """Submits run_walk tasks (dicts with the run_walk arguments) and yields (task, record) as they finish."""
    from distributed import as_completed
    futs = {}
    for t in tasks:
        f = client.submit(run_walk, t["run_dir"], t["config"], t["overrides"], t.get("keep_states", False),
                          t.get("figures", False), t.get("timeout_s", 0.0), pure=False)
        futs[f] = t
    for f in as_completed(futs):
        t = futs[f]
        try:
            rec = f.result()
        except Exception as e:  # the task itself failed (a worker died twice, ...): a row, not a crash
            rec = {"status": "crashed", "rc": -1, "error": f"{type(e).__name__}: {e}", "wall_s": float("nan"),
                   "summary": {}, "resumed": False}
        if progress:
            progress.add(rec)
        yield t, rec


# ------------------------------------------------------------------------------------------------ table
def flatten(d, prefix=""):
    """Nested dicts as one level with dotted keys; lists as JSON text; None as NaN."""
    out = {}
    for k, v in d.items():
        key = f"{prefix}{k}"
        if isinstance(v, dict):
            out.update(flatten(v, key + "."))
        elif isinstance(v, (list, tuple)):
            out[key] = json.dumps(v)
        elif v is None:
            out[key] = float("nan")
        else:
            out[key] = v
    return out


def result_row(walk, rec):
    row = {"run_id": walk["id"], "status": rec["status"], "rc": rec["rc"], "error": rec.get("error", ""),
           "wall_s": rec.get("wall_s", float("nan")), "worker": rec.get("worker", "")}
    row.update(walk["swept"])
    for k, v in flatten(rec.get("summary") or {}).items():
        row[k if k not in row else f"summary.{k}"] = v
    for k, v in flatten(rec.get("timing") or {}).items():  # wall clock: cycle_time_us.*, real_time_factor
        row[k if k not in row else f"timing.{k}"] = v
    return row


def write_table(rows, out):
    """results.parquet and results.csv; columns that mix types (a grid of numbers and words) become text."""
    import pandas as pd
    df = pd.DataFrame(rows)
    for c in df.columns:
        if df[c].dtype == object:
            types = {type(v) for v in df[c] if v is not None and not (isinstance(v, float) and math.isnan(v))}
            if len(types) > 1 or (types and not types <= {str, bool}):
                df[c] = df[c].map(lambda v: "" if v is None or (isinstance(v, float) and math.isnan(v)) else str(v))
    df.to_parquet(os.path.join(out, "results.parquet"), index=False)
    df.to_csv(os.path.join(out, "results.csv"), index=False)
    return df


def figures(df, spec, out):
    """Each metric against each swept field, one series per architecture (mean over the other fields, every
    walk as a dot, a cross if it fell); fields with one value only are left out. Returns the figure paths."""
    import numpy as np
    import matplotlib
    matplotlib.use("Agg")
    import matplotlib.pyplot as plt
    fig_dir = os.path.join(out, "figures")
    os.makedirs(fig_dir, exist_ok=True)
    fields = [c for c in ["robot", "scenario.seed"] + list(spec["grid"]) + list((spec["random"] or {}).get("fields", {}))
              if c in df.columns and df[c].nunique() > 1]
    metrics = [m for m in spec["metrics"] if m in df.columns]
    if not fields or not metrics:
        return []
    walked = df[df["status"].isin(["ok", "fallen", "failed"])]
    groups = list(walked.groupby("architecture")) if "architecture" in walked.columns else [("config", walked)]
    paths = []
    for f in fields:
        fig, axes = plt.subplots(len(metrics), 1, figsize=(7, 2.2 * len(metrics)), sharex=True, squeeze=False)
        numeric = all(isinstance(v, (int, float, np.integer, np.floating)) and not isinstance(v, bool)
                      for v in df[f].dropna())
        cats = sorted(df[f].dropna().astype(str).unique())
        for ax, m in zip(axes[:, 0], metrics):
            for name, g in groups:
                g = g[np.isfinite(pd_numeric(g[m]))]
                if g.empty:
                    continue
                x = g[f].astype(float) if numeric else g[f].astype(str).map(cats.index)
                fell = g["fell"].astype(bool).to_numpy() if "fell" in g.columns else np.zeros(len(g), bool)
                pts = ax.plot(x[~fell], g[m].astype(float)[~fell], "o", ms=3, alpha=0.6)
                if fell.any():  # fallen walks: crosses in the series' colour
                    ax.plot(x[fell], g[m].astype(float)[fell], "x", ms=5, color=pts[0].get_color())
                mean = g.assign(_x=x).groupby("_x")[m].mean()
                ax.plot(mean.index, mean.values, "-", color=pts[0].get_color(), lw=1.2, label=name)
            ax.set_ylabel(m, fontsize=8)
            ax.grid(alpha=0.3)
        if not numeric:
            axes[-1, 0].set_xticks(range(len(cats)), cats, rotation=20, fontsize=8)
        axes[-1, 0].set_xlabel(f)
        axes[0, 0].legend(fontsize=7, loc="best")
        fig.suptitle(f"sweep: metrics against {f}")
        fig.tight_layout()
        path = os.path.join(fig_dir, f.replace("/", "_") + ".png")
        fig.savefig(path, dpi=100)
        plt.close(fig)
        paths.append(path)
    return paths


def pd_numeric(s):
    import pandas as pd
    return pd.to_numeric(s, errors="coerce").to_numpy(dtype=float)


def write_markdown(df, spec, out, figs, wall_s, engine):
    counts = df["status"].value_counts().to_dict()
    lines = [f"# Sweep {spec.get('name') or os.path.basename(os.path.abspath(out))}", "",
             f"{len(df)} walks ({', '.join(f'{v} {k}' for k, v in sorted(counts.items()))}), {wall_s:.0f} s wall "
             f"time on {engine}. One row per walk in `results.csv` / `results.parquet`; each walk's folder is "
             "`runs/<run_id>`.", ""]
    show = [c for c in ["run_id", "status", "architecture", "robot", "scenario.seed"] + list(spec["grid"]) +
            list((spec["random"] or {}).get("fields", {})) + spec["metrics"] if c in df.columns]
    lines += ["| " + " | ".join(show) + " |", "|" + "---|" * len(show)]
    for _, r in df[show].head(200).iterrows():
        lines.append("| " + " | ".join(f"{v:.4g}" if isinstance(v, float) else str(v) for v in r) + " |")
    errs = df[df["status"].isin(["error", "crashed", "failed"])]
    if len(errs):
        lines += ["", "Walks that did not run to a result:", ""]
        lines += [f"- `{r.run_id}` ({r.status}): {r.error}" for r in errs.itertuples()]
    lines += [""] + [f"![{os.path.basename(p)}](figures/{os.path.basename(p)})" for p in figs]
    with open(os.path.join(out, "sweep.md"), "w") as f:
        f.write("\n".join(lines) + "\n")


# ------------------------------------------------------------------------------------------------ command
def run(spec_path, out, scheduler=None, workers=None, quiet=False):
    """Runs (or resumes) a sweep; returns the results table (pandas DataFrame)."""
    spec = load_spec(spec_path)
    walks = expand(spec)
    os.makedirs(os.path.join(out, "runs"), exist_ok=True)
    if os.path.abspath(spec_path) != os.path.abspath(os.path.join(out, "spec.yaml")):
        shutil.copyfile(spec_path, os.path.join(out, "spec.yaml"))  # what produced the table, next to it
    records, todo = {}, []
    for w in walks:
        run_dir = os.path.abspath(os.path.join(out, "runs", w["id"]))
        rec = finished_record(run_dir)
        if rec is not None:
            records[w["id"]] = rec
        else:
            todo.append(dict(w, run_dir=run_dir, keep_states=spec["keep_states"], figures=spec["figures"],
                             timeout_s=spec["timeout_s"]))
    prog = Progress(len(walks), len(records), stream=open(os.devnull, "w") if quiet else None)
    for rec in records.values():
        prog.count_resumed(rec)
    t0 = time.time()
    engine = "nothing (all walks resumed)"
    if todo:
        client, cluster = connect(scheduler, workers)
        nw = len(client.scheduler_info(n_workers=-1)["workers"])
        engine = f"Dask {'scheduler ' + scheduler if scheduler else 'LocalCluster'} with {nw} workers"
        if not quiet:
            print(f"[sweep] {len(walks)} walks, {len(records)} already finished, {len(todo)} to run on {engine}",
                  file=sys.stderr, flush=True)
        prog.show()
        try:
            for t, rec in run_records(client, todo, prog):
                records[t["id"]] = rec
        finally:
            close(client, cluster)
    prog.show(final=True)
    df = write_table([result_row(w, records[w["id"]]) for w in walks], out)
    figs = figures(df, spec, out)
    write_markdown(df, spec, out, figs, time.time() - t0, engine)
    return df
