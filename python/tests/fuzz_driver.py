"""Runs fuzz cases of the `dcmwalk` command in one process (python/tests/test_fuzz.py starts it and watches it).

Reads one JSON case a line on stdin: {"id", "argv", "files": {name: text}}; "{dir}" in argv and in file texts
stands for a fresh folder of the case, where the files are written. Calls dcmwalk.cli.main(argv) with stdout and
stderr captured and answers one line on stdout, prefixed with MARK: {"id", "status", "stderr", "traceback"} where
status is main's return value (or SystemExit's code: argparse) and traceback the text of an exception that escaped
main (a bug: the user would have seen it). A crash or a hang is seen by the watcher (no answer in time).
"""
import contextlib
import io
import json
import os
import shutil
import sys
import tempfile
import traceback

MARK = "@@FUZZ@@ "


def run_case(case, root):
    from dcmwalk import cli
    d = os.path.join(root, str(case["id"]))
    os.makedirs(d, exist_ok=True)
    for name, text in case.get("files", {}).items():
        with open(os.path.join(d, name), "w", encoding="utf-8", errors="surrogateescape") as f:
            f.write(text.replace("{dir}", d))
    argv = [a.replace("{dir}", d) for a in case["argv"]]
    out, err = io.StringIO(), io.StringIO()
    tb = None
    try:
        with contextlib.redirect_stdout(out), contextlib.redirect_stderr(err):
            try:
                status = cli.main(argv)
            except SystemExit as e:
                status = e.code if isinstance(e.code, int) else (0 if e.code is None else 2)
    except BaseException:  # noqa: B036 — anything that escaped main is what the user would see as a traceback
        status = None
        tb = traceback.format_exc()
    res = {"id": case["id"], "status": status, "stderr": err.getvalue()[-4000:], "traceback": tb}
    if case.get("check_log"):
        res["log"] = check_log(os.path.join(d, "out"))
    shutil.rmtree(d, ignore_errors=True)
    return res


def check_log(out):
    """For a walk that ran: the number of rows of log.csv and the non-finite values in its s_*_des columns."""
    import csv
    import math
    path = os.path.join(out, "log.csv")
    if not os.path.exists(path):
        return {"rows": 0, "bad": []}
    bad, rows = [], 0
    with open(path) as f:
        r = csv.reader(f)
        header = next(r)
        cols = [i for i, h in enumerate(header) if h.startswith("s_") and h.endswith("_des")]
        for row in r:
            rows += 1
            for i in cols:
                try:
                    v = float(row[i])
                except (ValueError, IndexError):
                    v = float("nan")
                if not math.isfinite(v) and len(bad) < 5:
                    bad.append((rows, header[i], row[i] if i < len(row) else None))
    return {"rows": rows, "bad": bad, "n_des_cols": len(cols)}


def main():
    os.environ.pop("DCMWALK_TRACEBACK", None)
    root = tempfile.mkdtemp(prefix="dcmwalk_fuzz_")
    proto = sys.stdout
    try:
        for line in sys.stdin:
            if not line.strip():
                continue
            res = run_case(json.loads(line), root)
            proto.write(MARK + json.dumps(res) + "\n")
            proto.flush()
    finally:
        shutil.rmtree(root, ignore_errors=True)


if __name__ == "__main__":
    main()
