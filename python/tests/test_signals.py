"""Ctrl-C (SIGINT) and SIGTERM stop `dcmwalk walk` and `dcmwalk sim` the same way: the loop stops at its next
signal check, the log is flushed up to the last tick, summary.json says interrupted, the exit status is 130."""
import csv
import json
import signal
import subprocess
import sys
import time

import pytest

DCMWALK = [sys.executable, "-m", "dcmwalk.cli"]

# A 300 s simulated walk / a 600 s stand: far longer than the wall time the loop takes to see the signal.
COMMANDS = {
    "walk": ["walk", "--speed", "0.1", "--distance", "30", "--no-figures"],
    "sim": ["sim", "--stand", "600"],
}


def sigint_as_in_a_terminal():
    """The child's SIGINT as in a terminal's foreground process. A test run started in the background by a
    script (no job control: `cmd &`, `(cmd &)`) inherits SIGINT ignored, which Python and so dcmwalk respect
    (Ctrl-C cannot reach such a process anyway); the test is about the foreground case."""
    signal.signal(signal.SIGINT, signal.SIG_DFL)


def _interrupt(cmd, sig, out):
    proc = subprocess.Popen(DCMWALK + COMMANDS[cmd] + ["--out", str(out)], stdout=subprocess.PIPE,
                            stderr=subprocess.PIPE, text=True, preexec_fn=sigint_as_in_a_terminal)
    seen = []
    for line in proc.stderr:  # the first progress line is printed once the loop runs; EOF if it exits first
        seen.append(line)
        if line.startswith(f"[{cmd}]"):
            break
    assert seen and seen[-1].startswith(f"[{cmd}]"), "".join(seen)
    time.sleep(0.5)
    proc.send_signal(sig)
    _, err = proc.communicate(timeout=120)
    return proc.returncode, "".join(seen) + err


@pytest.mark.parametrize("sig", [signal.SIGINT, signal.SIGTERM], ids=["SIGINT", "SIGTERM"])
@pytest.mark.parametrize("cmd", ["walk", "sim"])
def test_a_signal_stops_the_run_flushes_the_log_and_the_summary_says_interrupted(tmp_path, cmd, sig):
    out = tmp_path / "run"
    status, err = _interrupt(cmd, sig, out)
    assert status == 130, err
    assert "Traceback" not in err, err
    assert "interrupted (" + ("SIGTERM" if sig == signal.SIGTERM else "Ctrl-C") in err, err
    s = json.load(open(out / "summary.json"))
    assert s["interrupted"] is True, s
    with open(out / "log.csv") as f:
        rows = list(csv.reader(f))
    header, body = rows[0], rows[1:]
    assert len(body) > 10 and all(len(r) == len(header) for r in body)  # whole rows only
    t_last = float(body[-1][0])
    # Flushed up to the tick the run stopped at: the last row is within a tick of the summary's duration (the walk
    # logs before it steps the plant, the stand after).
    dt = 0.01
    if cmd == "walk":
        assert abs(t_last - (s["duration_s"] - dt)) <= dt + 1e-6, (t_last, s["duration_s"])
    else:
        assert abs(t_last - s["duration_s"]) <= 1e-6, (t_last, s["duration_s"])
