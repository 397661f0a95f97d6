"""Sweeps on Dask distributed: a LocalCluster of 2 workers and an explicitly started scheduler with 2 workers.

Each walk is short (0.3 m at 0.2 m/s, no figures: about 2 s); the whole file runs in well under a minute."""
import contextlib
import json
import os
import socket
import subprocess
import sys
import time

import pandas as pd
import pytest

DCMWALK = [sys.executable, "-m", "dcmwalk.cli"]
SHORT = "scenario: {speed: 0.2, distance: 0.3}\n"


def _sweep(spec_path, out, *extra, timeout=300):
    return subprocess.run(DCMWALK + ["sweep", str(spec_path), "--out", str(out)] + list(extra),
                          capture_output=True, text=True, timeout=timeout)


def _summary(out, run_id):
    with open(os.path.join(out, "runs", run_id, "summary.json")) as f:
        return json.load(f)


def test_a_local_sweep_tabulates_every_walk_records_refused_ones_and_resumes(tmp_path):
    spec = tmp_path / "spec.yaml"
    # 2 architectures x a valid and an out-of-range CoM gain: 2 walks and 2 refusals (ConfigError, exit 2).
    spec.write_text(SHORT + "architectures: [mpc+position, instantaneous+velocity]\n"
                            "seeds: [0]\ngrid:\n  wholebody.com_kp: [30, -1]\n")
    out = tmp_path / "sweep"
    p = _sweep(spec, out, "--workers", "2")
    assert p.returncode == 1, p.stderr  # some walks were refused: status 1, but the sweep ran to its end
    assert "LocalCluster with 2 workers" in p.stderr
    assert "4/4 done (0 resumed), 2 failed, 0 fallen" in p.stderr

    df = pd.read_parquet(out / "results.parquet")
    csv = pd.read_csv(out / "results.csv")
    assert len(df) == len(csv) == 4 and list(df.columns) == list(csv.columns)
    assert sorted(df["architecture"]) == ["instantaneous+velocity"] * 2 + ["mpc+position"] * 2
    ok, refused = df[df["status"] == "ok"], df[df["status"] == "error"]
    assert sorted(ok["wholebody.com_kp"]) == [30, 30] and sorted(refused["wholebody.com_kp"]) == [-1, -1]
    assert (refused["rc"] == 2).all() and refused["error"].str.contains("com_kp").all()
    # The table holds every summary key, flattened, with the values of each walk's summary.json.
    for r in ok.itertuples():
        s = _summary(out, r.run_id)
        row = df[df["run_id"] == r.run_id].iloc[0]
        assert row["dcm_error_max_m"] == pytest.approx(s["dcm_error_max_m"])
        timing = json.load(open(out / "runs" / r.run_id / "timing.json"))  # the wall clock, beside the summary
        assert row["cycle_time_us.total.median"] == pytest.approx(timing["cycle_time_us"]["total"]["median"])
        assert row["architecture.dcm_controller"] == s["architecture"]["dcm_controller"] == \
            row["architecture"].split("+")[0]
        assert not s["fell"] and s["distance_m"] > 0.25
        # the simulator states (50 MB per walk) are dropped unless the spec keeps them
        assert not (out / "runs" / r.run_id / "model.mjb").exists()
    assert (out / "figures" / "wholebody.com_kp.png").exists() and (out / "sweep.md").exists()

    # A rerun skips the finished walks (their summaries are not rewritten) and retries the refused ones.
    stamps = {r.run_id: os.stat(out / "runs" / r.run_id / "summary.json").st_mtime_ns for r in ok.itertuples()}
    p = _sweep(spec, out, "--workers", "2")
    assert "4 walks, 2 already finished, 2 to run" in p.stderr, p.stderr
    assert "4/4 done (2 resumed), 2 failed, 0 fallen" in p.stderr
    assert stamps == {k: os.stat(out / "runs" / k / "summary.json").st_mtime_ns for k in stamps}
    df2 = pd.read_parquet(out / "results.parquet")
    assert df2.drop(columns=["wall_s", "worker"]).equals(df.drop(columns=["wall_s", "worker"]))


def test_a_bad_spec_is_refused_with_the_key_and_what_was_expected(tmp_path):
    spec = tmp_path / "bad.yaml"
    spec.write_text(SHORT + "architectures: [mpc+torque]\n")
    p = _sweep(spec, tmp_path / "out")
    assert p.returncode == 2 and "architectures: expected" in p.stderr and "mpc+torque" in p.stderr
    spec.write_text(SHORT + "random: {samples: 2, fields: {wholebody.com_kp: [50, 10]}}\n")
    p = _sweep(spec, tmp_path / "out")
    assert p.returncode == 2 and "random.fields.wholebody.com_kp: expected finite low <= high" in p.stderr
    spec.write_text(SHORT + "config: [no_such_preset]\n")
    p = _sweep(spec, tmp_path / "out")
    assert p.returncode == 2 and "config: expected an existing config file or a preset name, got no_such_preset" \
        in p.stderr


def test_random_samples_are_reproducible_from_their_seed_and_stay_in_range():
    from dcmwalk import sweep
    rnd = {"samples": 5, "seed": 3, "fields": {"a": (1.0, 2.0, False, False), "b": (0.1, 10.0, True, False),
                                                "c": (30, 90, False, True)}}
    s1, s2 = sweep._random_samples(rnd), sweep._random_samples(rnd)
    assert s1 == s2 and len(s1) == 5
    assert all(1 <= s["a"] <= 2 and 0.1 <= s["b"] <= 10 and 30 <= s["c"] <= 90 and isinstance(s["c"], int)
               for s in s1)
    assert sweep._random_samples(dict(rnd, seed=4)) != s1


def _free_port():
    with contextlib.closing(socket.socket(socket.AF_INET, socket.SOCK_STREAM)) as s:
        s.bind(("127.0.0.1", 0))
        return s.getsockname()[1]


def _dask(*args):
    return [sys.executable, "-m", "dask"] + list(args)


def _stop(procs):
    for p in procs:
        if p.poll() is None:
            p.terminate()
    for p in procs:
        try:
            p.wait(timeout=20)
        except subprocess.TimeoutExpired:
            p.kill()
            p.wait()


def test_a_sweep_runs_on_an_explicitly_started_scheduler_with_two_workers(tmp_path):
    port = _free_port()
    address = f"tcp://127.0.0.1:{port}"
    logs = [open(tmp_path / f"{n}.log", "w") for n in ("scheduler", "worker1", "worker2")]
    procs = [subprocess.Popen(_dask("scheduler", "--host", "127.0.0.1", "--port", str(port), "--no-dashboard"),
                              stdout=logs[0], stderr=subprocess.STDOUT)]
    try:
        time.sleep(1.0)
        for lg in logs[1:]:
            procs.append(subprocess.Popen(_dask("worker", address, "--host", "127.0.0.1", "--nthreads", "1",
                                                "--no-dashboard"), stdout=lg, stderr=subprocess.STDOUT))
        spec = tmp_path / "spec.yaml"
        spec.write_text(SHORT + "architectures: [mpc+position, instantaneous+position]\nseeds: 2\n")
        out = tmp_path / "sweep"
        p = _sweep(spec, out, "--scheduler", address, "--workers", "2")
        assert p.returncode == 0, p.stderr + "".join(open(tmp_path / f"{n}.log").read()[-2000:]
                                                     for n in ("scheduler", "worker1", "worker2"))
        assert f"scheduler {address} with 2 workers" in p.stderr
        df = pd.read_parquet(out / "results.parquet")
        assert len(df) == 4 and (df["status"] == "ok").all()
        assert sorted(zip(df["architecture"], df["scenario.seed"])) == [
            ("instantaneous+position", 0), ("instantaneous+position", 1), ("mpc+position", 0), ("mpc+position", 1)]
        # the 4 walks were shared by the 2 workers of that scheduler, each walk in its own run folder
        assert df["worker"].nunique() == 2 and df["worker"].str.startswith("tcp://127.0.0.1:").all()
        for r in df.itertuples():
            s = _summary(out, r.run_id)
            assert s["seed"] == df.loc[r.Index, "scenario.seed"] and s["fell"] is False
            assert df.loc[r.Index, "distance_m"] == pytest.approx(s["distance_m"])
    finally:
        _stop(procs[1:])
        _stop(procs[:1])
        for lg in logs:
            lg.close()


def test_benchmark_bisects_on_the_dask_engine_with_its_seeds_as_parallel_walks(tmp_path):
    out = tmp_path / "table1"
    p = subprocess.run(DCMWALK + ["benchmark", "--arch", "mpc+position", "--distance", "0.3", "--v-min", "0.1",
                                  "--v-max", "0.2", "--tol", "0.05", "--seeds", "2", "--workers", "2",
                                  "--out", str(out)], capture_output=True, text=True, timeout=300)
    assert p.returncode == 0, p.stderr
    assert "on Dask LocalCluster with 2 workers" in p.stderr
    table = pd.read_csv(out / "table1.csv")
    assert len(table) == 1 and table["max_speed_mps"][0] == pytest.approx(0.2)  # both ends walked: v_max
    trials = sorted(os.listdir(out / "trials"))
    # v_min and v_max, each with seeds 0 and 1, in their own folders
    assert [t.rsplit("-", 1)[0] for t in trials] == ["mpc-position-0.100-s0", "mpc-position-0.100-s1",
                                                     "mpc-position-0.200-s0", "mpc-position-0.200-s1"]
    for t in trials:
        s = json.load(open(out / "trials" / t / "summary.json"))
        assert s["fell"] is False and s["realism"] == "nominal"


def test_a_table1_trial_that_does_not_count_says_why_a_fall_a_safe_stop_or_a_short_walk():
    from dcmwalk.table1 import _why_not_walked
    assert _why_not_walked("ok", {"fell": True, "fall_reason": "base tilt 47 deg above 45 deg"}, 10.0) == \
        "base tilt 47 deg above 45 deg"
    stopped = {"fell": False, "fall_reason": "", "distance_m": 2.527, "safe_stop": True, "safe_stop_time_s": 7.06,
               "safe_stop_reason": "L_wrench unloaded in stance"}
    assert _why_not_walked("ok", stopped, 10.0) == "safe stop at 7.06 s (L_wrench unloaded in stance) after 2.53 m"
    assert _why_not_walked("ok", {"fell": False, "distance_m": 9.0}, 10.0) == "walked 9.00 m of 10 m"
    assert _why_not_walked("crashed", {"fall_reason": ""}, 10.0) == "crashed"
    assert _why_not_walked("failed", {"fell": False, "failed": True, "failure": "replan failed: no admissible impact "
                                      "time"}, 10.0) == "failed: replan failed: no admissible impact time"


def test_table1_walks_fast_gait_on_icub_and_another_robots_own_gait_up_to_its_speed_limit(tmp_path):
    """fast_gait.yaml was measured on iCub (Talos with it falls at 0.1 m/s in mpc+velocity, session 12): without
    --config the benchmark uses it for iCub only; Talos walks its robot file's gait, the search's top speed lowered
    to that gait's limit (the config check admits it, and refuses the limit plus 0.2 mm/s, naming scenario.speed);
    a walk at that top speed passes the first replans, where it failed before session 13 ("no admissible impact
    time" at 1.4 cm)."""
    import argparse
    from dcmwalk import _core, table1
    from dcmwalk.cli import _command_defaults
    for robot in (None, "icub_v2_5"):
        a = argparse.Namespace(robot=robot, v_max=0.6)
        assert table1.default_config(a) == [table1.FAST_GAIT] and a.v_max == 0.6
    a = argparse.Namespace(robot="talos", v_max=0.6)
    assert table1.default_config(a) == [] and 0.3 < a.v_max < 0.6
    at = ["robot=talos", "scenario.mode=velocity"]
    from dcmwalk.robustness import _limit, gait
    limit = _limit(gait("talos"))
    assert limit - 1e-4 <= a.v_max <= limit
    _core.resolve_config([], at + [f"scenario.speed={a.v_max}"], _command_defaults())
    _core.resolve_config([], at + [f"scenario.speed={limit - 1e-5:.5f}"], _command_defaults())
    with pytest.raises(Exception, match="scenario.speed"):
        _core.resolve_config([], at + [f"scenario.speed={limit + 2e-4}"], _command_defaults())
    a = argparse.Namespace(robot="talos", v_max=0.2)  # a lower --v-max stays
    assert table1.default_config(a) == [] and a.v_max == 0.2
    s = json.loads(_core.walk_json([], at + [f"scenario.speed={a.v_max}", "scenario.distance=0.6"], str(tmp_path),
                                   None, _command_defaults()))
    assert not s["failed"] and not s["fell"] and s["distance_m"] > 0.5, s.get("failure")
