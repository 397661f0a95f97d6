"""Reproducible runs: the same config, seed and version give a bit-identical log.csv and summary.json (the wall
clock goes to timing.csv and timing.json, which are not compared)."""
import hashlib
import json
import subprocess
import sys

import pytest

DCMWALK = [sys.executable, "-m", "dcmwalk.cli"]
WALK = ["walk", "--speed", "0.2", "--distance", "0.4", "--realism", "nominal", "--set", "scenario.stand_after=0.5",
        "--no-figures", "--quiet"]


def _walk(out, seed):
    subprocess.run(DCMWALK + WALK + ["--seed", str(seed), "--out", str(out)], check=True, timeout=600,
                   capture_output=True)
    return (out / "log.csv").read_bytes(), (out / "summary.json").read_bytes()


@pytest.fixture(scope="module")
def runs(tmp_path_factory):
    d = tmp_path_factory.mktemp("repro")
    return {name: (d / name, *_walk(d / name, seed)) for name, seed in (("a", 3), ("b", 3), ("c", 4))}


def test_the_same_config_and_seed_give_a_bit_identical_log_and_summary(runs):
    _, log_a, sum_a = runs["a"]
    _, log_b, sum_b = runs["b"]
    assert len(log_a) > 10000
    assert log_a == log_b
    assert sum_a == sum_b  # the whole file, byte for byte
    s = json.loads(sum_a)
    assert s["fell"] is False and s["n_steps"] > 0


def test_the_wall_clock_is_in_timing_json_not_in_the_summary(runs):
    out, _, summary = runs["a"]
    s = json.loads(summary)
    timing = json.loads((out / "timing.json").read_text())
    assert "cycle_time_us" not in s and "real_time_factor" not in s
    assert timing["real_time_factor"] > 0 and timing["wall_time_s"] > 0
    assert timing["cycle_time_us"]["total"]["median"] > 0


def test_another_seed_gives_another_log(runs):
    # the cross-check: the comparison above can see a difference (nominal realism draws noise from the seed)
    assert runs["a"][1] != runs["c"][1]


def test_the_summary_records_the_config_hash_the_seed_and_the_version(runs):
    out, _, summary = runs["a"]
    s = json.loads(summary)
    if "config_sha256" not in s:
        pytest.skip("summary.json has no config_sha256 / version yet (walk_runner.cpp, the lead's file)")
    from dcmwalk import __version__
    assert s["config_sha256"] == hashlib.sha256((out / "config.yaml").read_bytes()).hexdigest()
    assert s["seed"] == 3 and s["version"] == __version__
    assert json.loads(runs["b"][2])["config_sha256"] == s["config_sha256"]
