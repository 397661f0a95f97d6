"""Fuzz test of the configuration and the command line, built from the config schema (_core.config_fields_json, the
schema `dcmwalk config --dump` prints): wrong types, out-of-range values, NaN and Inf, huge and tiny numbers,
missing and unknown fields, empty and broken YAML, bad robot files and paths, bad option values and combinations.

Every case must end in a valid run (status 0, or 1 for a walk whose robot fell) or a clear error naming the field
(status 2, one "dcmwalk: error:" / argparse line); never a crash, a hang (every case has a timeout), a traceback
(an exception escaping cli.main), status 1 from `config` or `plan`, or a NaN or Inf in a joint command (the
s_*_des columns of log.csv of the walks that ran).

The default run has FUZZ_CASES cases (a few hundred, mostly `dcmwalk config`, some `plan`, a few short walks);
DCMWALK_LONG_TESTS=1 runs FUZZ_CASES_LONG (>= 10,000). The cases come from a seeded generator (DCMWALK_FUZZ_SEED,
default 0): a failure names its case, which python/tests/test_fuzz.py::case(seed, i) rebuilds.
"""
import json
import math
import os
import random
import re
import selectors
import subprocess
import sys
import tempfile
import time

import pytest

LONG = os.environ.get("DCMWALK_LONG_TESTS") == "1"
FUZZ_CASES = 300
FUZZ_CASES_LONG = 10500
WALKS = 4            # short walks among the default cases
WALKS_LONG = 60
TIMEOUT_S = 60.0     # one `config` / `plan` case (the slowest take ~1 s)
TIMEOUT_WALK_S = 300.0
DRIVER = os.path.join(os.path.dirname(__file__), "fuzz_driver.py")
MARK = "@@FUZZ@@ "

from dcmwalk import _core  # noqa: E402

FIELDS = json.loads(_core.config_fields_json())
SECTIONS = sorted({f["key"].split(".")[0] for f in FIELDS if "." in f["key"]})
ROBOT_FILE = os.path.join(os.path.dirname(_core.__file__), "data", "robots", "icub_v2_5.yaml")
if not os.path.exists(ROBOT_FILE):
    ROBOT_FILE = os.path.join(os.path.dirname(__file__), "..", "dcmwalk", "data", "robots", "icub_v2_5.yaml")
ROBOT_TEXT = open(ROBOT_FILE).read()


# ------------------------------------------------------------------------------------------------ the schema
def kind_of(f):
    d, r = f["default"], f["range"]
    if "|" in r:
        return "choice"
    if d in ("true", "false"):
        return "bool"
    if d.startswith("["):
        return "vec"
    try:
        float(d)
        return "num"
    except ValueError:
        return "text"


def bounds(r):
    """(lo, lo_closed, hi, hi_closed) of a range text such as 'in (0, 1]', '>= 0', '> 0', ''."""
    m = re.match(r"in ([\[(])\s*([-\d.e+]+),\s*([-\d.e+]+)([\])])", r)
    if m:
        return float(m.group(2)), m.group(1) == "[", float(m.group(3)), m.group(4) == "]"
    m = re.match(r"(>=?)\s*([-\d.e+]+)", r)
    if m:
        return float(m.group(2)), m.group(1) == ">=", math.inf, False
    m = re.match(r"(<=?)\s*([-\d.e+]+)", r)
    if m:
        return -math.inf, False, float(m.group(2)), m.group(1) == "<="
    return -math.inf, False, math.inf, False


def num_text(x):
    if math.isnan(x):
        return ".nan"
    if math.isinf(x):
        return ".inf" if x > 0 else "-.inf"
    return repr(float(x)) if abs(x) >= 1e16 or (x != 0 and abs(x) < 1e-4) else f"{x:.12g}"


def out_of_range(f, rng):
    lo, lo_c, hi, hi_c = bounds(f["range"])
    vals = []
    if math.isfinite(lo):
        vals += [lo - 1.0 - rng.random() * 10, lo - abs(lo) * 1e-6 - 1e-9, -1e308]
        if not lo_c:
            vals.append(lo)
    if math.isfinite(hi):
        vals += [hi + 1.0 + rng.random() * 10, hi + abs(hi) * 1e-6 + 1e-9, 1e308]
        if not hi_c:
            vals.append(hi)
    return vals


def in_range(f, rng):
    lo, _, hi, _ = bounds(f["range"])
    d = float(f["default"]) if kind_of(f) == "num" else 1.0
    lo2 = lo if math.isfinite(lo) else min(d, 0.0) - 10.0
    hi2 = hi if math.isfinite(hi) else max(d, 1.0) * 10.0
    x = lo2 + (hi2 - lo2) * rng.random()
    if d == int(d) and rng.random() < 0.5:
        x = float(round(x))
    if not (lo < x < hi):
        x = d
    return x


BAD_TYPES = ["abc", "[1, 2]", "{a: 1}", "''", "true", "null", "~", "1.0.0", "0x1G", "'1e3'x", "[]", "{}", "!!binary aGk="]
SPECIAL_NUMS = [math.nan, math.inf, -math.inf, 1e308, -1e308, 1e-308, 5e-324, -5e-324, 0.0, -0.0, 1e999]


def field_values(f, rng):
    """(value text, must_fail) pairs for one field."""
    k = kind_of(f)
    if k == "num":
        v = [(num_text(x), True) for x in out_of_range(f, rng)]
        v += [(num_text(x), not math.isfinite(x)) for x in SPECIAL_NUMS if not math.isfinite(x)]
        v += [(num_text(x), False) for x in SPECIAL_NUMS if math.isfinite(x)]
        v += [(t, t not in ("true", "null", "~", "''", "[]", "{}")) for t in BAD_TYPES]
        v += [(num_text(in_range(f, rng)), False), ("1.5", False), ("1e3", False), ("-7", False)]
        return v
    if k == "bool":
        return [("maybe", True), ("2", True), ("[true]", True), ("{a: 1}", True), ("yes", False), ("0", False),
                ("''", False), (".nan", True), ("true", False), ("false", False)]
    if k == "choice":
        choices = [c.strip() for c in f["range"].split("|")]
        return [("bogus", True), ("1", True), ("''", True), ("[mpc]", True), (choices[0].upper(), False),
                (rng.choice(choices), False), (rng.choice(choices) + " ", False), ("{a: 1}", True)]
    if k == "vec":
        n = len(json.loads(f["default"]))
        lo, _, hi, _ = bounds(f["range"])
        good = lambda: num_text(in_range(dict(f, default="1"), rng))  # noqa: E731
        v = [("[" + ", ".join(good() for _ in range(max(n, 1))) + "]", False),
             ("[" + ", ".join([".nan"] + [good() for _ in range(max(n, 1) - 1)]) + "]", True),
             ("[" + ", ".join([".inf"] * max(n, 1)) + "]", True),
             ("[" + ", ".join(["abc"] * max(n, 1)) + "]", True),
             ("[1, 2, 3, 4, 5, 6, 7]", False), ("[1]", False), ("5", False), ("[[1, 2], [3]]", True),
             ("{x: 1}", True), ("[]", False), ("[1e308, -1e308, 0]", False)]
        if math.isfinite(lo):
            v.append(("[" + ", ".join([num_text(lo - 1.0)] * max(n, 1)) + "]", True))
        return v
    # text
    return [("''", False), ("/no/such/file.yaml", False), ("{dir}", False), ("[a, b]", True), ("{a: 1}", True),
            ("bogus_name", False), ("../../etc/passwd", False), ("x" * 5000, False), (".nan", False)]


def yaml_nest(key, value):
    parts = key.split(".")
    lines = []
    for i, p in enumerate(parts[:-1]):
        lines.append("  " * i + p + ":")
    lines.append("  " * (len(parts) - 1) + parts[-1] + ": " + value)
    return "\n".join(lines) + "\n"


def names_of(key):
    return [key, key.split(".")[-1]]


def typo(word, rng):
    if len(word) < 3:
        return word + "x"
    i = rng.randrange(len(word) - 1)
    ops = [word[:i] + word[i + 1] + word[i] + word[i + 2:], word[:i] + word[i + 1:], word + "s", word[:i] + "x" + word[i:]]
    t = rng.choice(ops)
    return t if t != word else word + "_"


# ------------------------------------------------------------------------------------------------ cases
BROKEN_YAML = ["", "   \n", ":", "[", "{a: [1, 2", "planner: [", "planner:\n\tstep_length_max: 0.3\n", "a: b: c",
               "planner: 5\n", "- 1\n- 2\n", "'unterminated", "planner: {step_length_max: 0.3}}\n", "%YAML 9.9\n---\n",
               "planner:\n  step_length_max: &a 0.3\n  step_duration_min: *a\n", "planner:\n  step_length_max: *nope\n",
               "[" * 5000 + "]" * 5000, "{a: " * 3000 + "1" + "}" * 3000, "\x00\x01\x02", "\ufeffplanner: {}\n",
               "planner:\n  step_length_max: 0.3\n  step_length_max: 0.4\n", "? [a, b]\n: c\n", "!!python/object:os.system x",
               "planner: !!str 0.3\n", "scenario:\n  seed: 99999999999999999999\n", "robot: [icub_v2_5]\n",
               "robot:\n", "planner:\n", "sim: ~\n", "planner: []\n", "dcm_controller:\n  mpc: 3\n"]


def robot_file_cases(rng):
    """Robot files: missing, empty, broken, a field removed or changed, a description that does not exist."""
    lines = ROBOT_TEXT.splitlines()
    keys = [i for i, l in enumerate(lines) if re.match(r"^\s*[A-Za-z_]+:", l)]
    out = [("", True), ("robot: 1\n", True), ("[", True), (ROBOT_TEXT.replace("share://", "share://nope/"), True)]
    for _ in range(3):
        i = rng.choice(keys)
        out.append(("\n".join(lines[:i] + lines[i + 1:]) + "\n", False))  # one line removed
        l2 = list(lines)
        k, _, _ = l2[i].partition(":")
        l2[i] = k + ": " + rng.choice(["abc", ".nan", "-1", "[]", "1e308", "{a: 1}", ""])
        out.append(("\n".join(l2) + "\n", False))
    return out


OPTION_VALUES = ["nan", "inf", "-inf", "1e308", "-1", "0", "abc", "", "1e-320", "0.1", "-0.5", "1e6", "3"]
CMD_OPTIONS = {
    "--speed": 1, "--yaw-rate": 1, "--duration": 1, "--distance": 1, "--goal": 3, "--seed": 1,
    "--dcm-controller": 1, "--wholebody": 1, "--realism": 1, "--robot": 1, "--preset": 1, "--config": 1, "--set": 1,
}


def random_argv(rng):
    cmd = rng.choice(["config", "config", "plan"])
    argv = [cmd]
    opts = list(CMD_OPTIONS) if cmd == "plan" else ["--dcm-controller", "--wholebody", "--realism", "--robot",
                                                    "--preset", "--config", "--set"]
    for _ in range(rng.randint(1, 4)):
        o = rng.choice(opts + ["--bogus", "-x", "--set"])
        n = CMD_OPTIONS.get(o, rng.randint(0, 1))
        vals = []
        for _ in range(n if rng.random() < 0.9 else rng.randint(0, 3)):
            if o == "--set":
                f = rng.choice(FIELDS)
                v = rng.choice(["=", "", "==", "=" + rng.choice(OPTION_VALUES), "." + rng.choice(OPTION_VALUES)])
                vals.append(rng.choice([f["key"], typo(f["key"], rng), rng.choice(SECTIONS)]) + v)
            elif o in ("--dcm-controller", "--wholebody", "--realism"):
                vals.append(rng.choice(["mpc", "velocity", "nominal", "bogus", ""]))
            elif o in ("--robot", "--preset", "--config"):
                vals.append(rng.choice(["icub_v2_5", "fast_gait", "bogus", "", "/", "{dir}", "/dev/null",
                                        "{dir}/none.yaml"]))
            else:
                vals.append(rng.choice(OPTION_VALUES))
        argv += [o] + vals
    if cmd == "plan":
        argv += ["--out", "{dir}/out"] if rng.random() < 0.95 else ["--out", ""]
    return {"argv": argv, "names": [], "must_fail": False, "what": "argv"}


def case(seed, i, walk=False):
    """Case i of the generator with this seed (deterministic)."""
    rng = random.Random(f"{seed}:{i}:{walk}")
    if walk:
        return walk_case(rng)
    r = rng.random()
    cmd = "plan" if rng.random() < 0.12 else "config"
    tail = ["--out", "{dir}/out"] if cmd == "plan" else []
    if r < 0.55:  # one field, one bad or odd value, by a file or --set
        f = rng.choice(FIELDS)
        value, must_fail = rng.choice(field_values(f, rng))
        if rng.random() < 0.5:
            c = {"argv": [cmd, "--config", "{dir}/c.yaml"] + tail, "files": {"c.yaml": yaml_nest(f["key"], value)}}
        else:
            c = {"argv": [cmd, "--set", f"{f['key']}={value}"] + tail}
        # a value that breaks the file's YAML is refused naming the file and line instead
        c.update(names=names_of(f["key"]) + ["c.yaml:"], must_fail=must_fail, what=f"{f['key']}={value[:60]}")
        return c
    if r < 0.65:  # an unknown field (a typo of a real one): refused, naming it
        f = rng.choice(FIELDS)
        parts = f["key"].split(".")
        j = rng.randrange(len(parts))
        parts[j] = typo(parts[j], rng)
        key = ".".join(parts)
        value = f["default"] if kind_of(f) != "text" else "icub_v2_5"
        if rng.random() < 0.5:
            c = {"argv": [cmd, "--config", "{dir}/c.yaml"] + tail, "files": {"c.yaml": yaml_nest(key, value)}}
        else:
            c = {"argv": [cmd, "--set", f"{key}={value}"] + tail}
        c.update(names=[parts[j]], must_fail=True, what=f"unknown {key}")
        return c
    if r < 0.72:  # broken or odd YAML files
        text = rng.choice(BROKEN_YAML)
        return {"argv": [cmd, "--config", "{dir}/c.yaml"] + tail, "files": {"c.yaml": text}, "names": ["c.yaml"],
                "must_fail": False, "what": f"yaml {text[:40]!r}"}
    if r < 0.78:  # the full config in force with lines missing (absent fields keep their defaults)
        dump = DUMP.splitlines()
        keep = [l for l in dump if rng.random() > 0.3]
        return {"argv": [cmd, "--config", "{dir}/c.yaml"] + tail, "files": {"c.yaml": "\n".join(keep) + "\n"},
                "names": [], "must_fail": False, "what": "dump with lines dropped"}
    if r < 0.85:  # bad robot files and paths
        text, _ = rng.choice(robot_file_cases(rng))
        if rng.random() < 0.2:
            arg = rng.choice(["/no/such/robot.yaml", "{dir}", "/dev/null", "bogus_robot", ""])
            return {"argv": [cmd, "--robot", arg] + tail, "names": ["robot"], "must_fail": arg != "",
                    "what": f"robot {arg}"}  # --robot '' is no --robot
        return {"argv": [cmd, "--robot", "{dir}/r.yaml"] + tail, "files": {"r.yaml": text}, "names": ["r.yaml", "robot"],
                "must_fail": False, "what": "robot file"}
    if r < 0.9:  # several fields at once
        fs = rng.sample(FIELDS, 4)
        sets = []
        for f in fs:
            v, _ = rng.choice(field_values(f, rng))
            sets += ["--set", f"{f['key']}={v}"]
        return {"argv": [cmd] + sets + tail, "names": [n for f in fs for n in names_of(f["key"])], "must_fail": False,
                "what": "4 fields"}
    return random_argv(rng)


def walk_case(rng):
    """A short walk (0.2 m goal) with one field set to a random value inside its range: runs or refuses."""
    nums = [f for f in FIELDS if kind_of(f) == "num" and not f["key"].startswith("scenario.")]
    f = rng.choice(nums)
    v = num_text(in_range(f, rng))
    argv = ["walk", "--goal", "0.2", "0", "0", "--set", "scenario.stand_before=0.3", "--set", "scenario.stand_after=0.3",
            "--set", f"{f['key']}={v}", "--no-figures", "--quiet", "--out", "{dir}/out"]
    return {"argv": argv, "names": names_of(f["key"]), "must_fail": False, "what": f"walk {f['key']}={v}",
            "check_log": True, "walk": True}


DUMP = _core.resolve_config([], [], [])


# ------------------------------------------------------------------------------------------------ running
class Driver:
    """fuzz_driver.py in a subprocess; restarted after a crash or a hang. Its temporary folders go under tmp (the
    caller's, removed by it), so that a driver killed on a hang or at the end leaves nothing in the system's /tmp."""

    def __init__(self, tmp):
        self.p = None
        self.tmp = tmp

    def start(self):
        env = dict(os.environ)
        env.pop("DCMWALK_TRACEBACK", None)
        env.pop("DCMWALK_TEST_RAISE", None)
        env["TMPDIR"] = self.tmp
        self.p = subprocess.Popen([sys.executable, DRIVER], stdin=subprocess.PIPE, stdout=subprocess.PIPE,
                                  stderr=subprocess.DEVNULL, text=True, bufsize=1, env=env)
        self.sel = selectors.DefaultSelector()
        self.sel.register(self.p.stdout, selectors.EVENT_READ)

    def run(self, c, timeout):
        if self.p is None or self.p.poll() is not None:
            self.start()
        self.p.stdin.write(json.dumps(c) + "\n")
        self.p.stdin.flush()
        deadline = time.time() + timeout
        while True:
            left = deadline - time.time()
            if left <= 0 or not self.sel.select(left):
                self.kill()
                return {"status": "hang"}
            line = self.p.stdout.readline()
            if not line:  # EOF: the driver died in this case
                rc = self.p.wait()
                self.p = None
                return {"status": "crash", "returncode": rc}
            if line.startswith(MARK):
                return json.loads(line[len(MARK):])

    def kill(self):
        if self.p is not None:
            self.p.kill()
            self.p.wait()
            self.p = None


def judge(c, res):
    """The problem with a case's outcome, or None."""
    st = res.get("status")
    if st in ("hang", "crash"):
        return f"{st} {res}"
    if res.get("traceback"):
        return "traceback:\n" + res["traceback"]
    err = res.get("stderr", "")
    walk = c.get("walk", False)
    if st not in ((0, 1, 2) if walk else (0, 2)):
        return f"status {st}: {err[-800:]}"
    if st == 0 and c["must_fail"]:
        return "accepted a value that must be refused"
    if st == 2:
        lines = [l for l in err.strip().splitlines() if l.strip()]
        last = lines[-1] if lines else ""
        if not (last.startswith("dcmwalk: error: ") or re.match(r"dcmwalk( \w+)?: error: ", last)):
            return f"status 2 without an error line: {err[-800:]}"
        if c["must_fail"] and c["names"] and not any(n in err for n in c["names"]):
            return f"the error does not name {c['names']}: {last}"
    if walk and st in (0, 1):
        log = res.get("log") or {}
        if log.get("bad"):
            return f"non-finite joint command in log.csv: {log['bad']}"
        if not log.get("rows"):
            return "a walk that ran wrote no log rows"
    return None


def run_cases(n, n_walks, seed):
    with tempfile.TemporaryDirectory(prefix="dcmwalk_fuzz_") as tmp:
        return _run_cases(n, n_walks, seed, Driver(tmp))


def _run_cases(n, n_walks, seed, d):
    failures, stats = [], {"cases": 0, "status": {}, "walks": 0, "walk_rows": 0}
    t0 = time.time()
    try:
        plan = [(i, False) for i in range(n - n_walks)] + [(i, True) for i in range(n_walks)]
        for i, walk in plan:
            c = case(seed, i, walk)
            c["id"] = f"{seed}-{i}-{'w' if walk else 'c'}"
            res = d.run(c, TIMEOUT_WALK_S if walk else TIMEOUT_S)
            problem = judge(c, res)
            stats["cases"] += 1
            stats["status"][str(res.get("status"))] = stats["status"].get(str(res.get("status")), 0) + 1
            if walk and res.get("status") in (0, 1):
                stats["walks"] += 1
                stats["walk_rows"] += (res.get("log") or {}).get("rows", 0)
            if problem:
                failures.append(f"case({seed}, {i}, walk={walk}) [{c['what']}] argv={c['argv']}: {problem}")
    finally:
        d.kill()
    stats["wall_s"] = round(time.time() - t0, 1)
    return failures, stats


def test_fuzzed_configs_and_command_lines_end_in_a_run_or_a_clear_error():
    seed = int(os.environ.get("DCMWALK_FUZZ_SEED", "0"))
    n, walks = (FUZZ_CASES_LONG, WALKS_LONG) if LONG else (FUZZ_CASES, WALKS)
    failures, stats = run_cases(n, walks, seed)
    print(f"fuzz: {json.dumps(stats)}; {len(failures)} failures")
    assert not failures, f"{len(failures)} of {stats['cases']} cases failed:\n" + "\n\n".join(failures[:30])
    assert stats["walks"] >= 1  # some walks ran (and their joint commands were checked)
