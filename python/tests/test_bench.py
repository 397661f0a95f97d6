"""Benchmarks as a user runs them: the installed executables start from site-packages, and the OSQP column solves
the same DCM MPC instances as ours to the same first ZMP (two independent solvers, one answer)."""
import json
import subprocess
import sys

import pytest

from dcmwalk.cli import BENCHES, _bin

EXECUTABLES = ["planner", "mpc", "ik", "plant", "replay"]


def test_bench_planner_runs_from_the_installed_package():
    p = subprocess.run([sys.executable, "-m", "dcmwalk.cli", "bench", "planner"], capture_output=True, text=True,
                       timeout=300)
    assert p.returncode == 0, p.stderr
    line = [x for x in p.stdout.splitlines() if x.startswith("{")][-1]
    assert json.loads(line)["bench"] == "planner"


def test_osqp_solves_the_exported_mpc_instances_to_ours_first_zmp():
    p = subprocess.run([sys.executable, "-m", "dcmwalk.bench_osqp"], capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stdout + p.stderr
    s = json.loads([x for x in p.stdout.splitlines() if x.startswith('{"bench": "mpc_osqp"')][-1])
    assert s["ticks"] == 1000 and s["failed"] == 0
    assert s["max_r0_diff_m"] is not None and s["max_r0_diff_m"] < 1e-5, s


@pytest.mark.parametrize("name", EXECUTABLES)
def test_every_bench_executable_answers_help_and_refuses_a_bad_argument(name):
    exe = _bin(name)
    assert exe is not None, f"dcmwalk-bench-{name} is not installed"
    h = subprocess.run([exe, "--help"], capture_output=True, text=True, timeout=60)
    assert h.returncode == 0 and h.stdout.startswith(f"usage: dcmwalk-bench-{name}"), h
    assert "--help" in h.stdout and "default" in h.stdout
    for bad in (["--no-such-option"], ["17"]):
        b = subprocess.run([exe] + bad, capture_output=True, text=True, timeout=60)
        assert b.returncode == 2, (bad, b)
        assert "unrecognized argument" in b.stderr and bad[0] in b.stderr, b.stderr
        assert b.stdout == ""


def test_bench_option_values_are_checked_with_the_option_named():
    b = subprocess.run([_bin("mpc"), "--dense-ticks", "zero"], capture_output=True, text=True, timeout=60)
    assert b.returncode == 2 and "--dense-ticks" in b.stderr and "zero" in b.stderr, b.stderr
    b = subprocess.run([_bin("mpc"), "--backends", "ours,gurobi"], capture_output=True, text=True, timeout=60)
    assert b.returncode == 2 and "gurobi" in b.stderr, b.stderr
    b = subprocess.run([_bin("mpc"), "--export"], capture_output=True, text=True, timeout=60)
    assert b.returncode == 2 and "--export" in b.stderr, b.stderr


@pytest.mark.parametrize("name", sorted(BENCHES))
def test_dcmwalk_bench_passes_help_and_bad_arguments_through(name, tmp_path):
    h = subprocess.run([sys.executable, "-m", "dcmwalk.cli", "bench", name, "--help"], capture_output=True,
                       text=True, timeout=60)
    assert h.returncode == 0 and "usage" in h.stdout, h
    assert "OSQP" not in h.stdout  # the OSQP column does not run after a help text
    required = {"export": ["--out", str(tmp_path)], "qp": [str(tmp_path)]}.get(name, [])
    b = subprocess.run([sys.executable, "-m", "dcmwalk.cli", "bench", name] + required + ["--bogus"],
                       capture_output=True, text=True, timeout=60)
    assert b.returncode == 2 and "--bogus" in b.stderr, b


def test_exported_mpc_qps_load_in_qpsolvers_and_solve_to_ours_plan(tmp_path):
    """`dcmwalk bench export` writes files that qpsolvers.Problem.load reads; an independent solver (ProxQP through
    qpsolvers) on either formulation gives ours' plan, on ticks with and without active polygon rows; the same for
    the whole-body IK's QPs (ik/) and ours' IK answer."""
    np = pytest.importorskip("numpy")
    qpsolvers = pytest.importorskip("qpsolvers")
    p = subprocess.run([sys.executable, "-m", "dcmwalk.cli", "bench", "export", "--out", str(tmp_path), "--ticks",
                        "64", "--every", "4"], capture_output=True, text=True, timeout=900)
    assert p.returncode == 0, p.stderr
    s = json.loads([x for x in p.stdout.splitlines() if x.startswith('{"bench": "export"')][-1])
    assert s["first_step"]["files"] == 32 and s["horizon"]["files"] == 32
    checked = {0: 0, 1: 0}
    for mode in ("first_step", "horizon"):
        ours = np.load(tmp_path / mode / "ours.npz")
        N = int(ours["N"])
        for i, k in enumerate(ours["ticks"]):
            if k not in (0, 20, 52, 56, 60) and not (mode == "horizon" and k in (12, 48)):
                continue
            for form in ("sparse", "condensed"):
                pr = qpsolvers.Problem.load(str(tmp_path / mode / f"tick_{int(k):04d}.{form}.npz"))
                sol = qpsolvers.solve_problem(pr, solver="proxqp", eps_abs=1e-10, eps_rel=0)
                assert sol.found, (mode, k, form)
                r = (sol.x[2 * (N + 1):] if form == "sparse" else sol.x).reshape(N, 2)
                m = ours["r_plan"][i]
                rows = 1 if mode == "first_step" else N
                assert np.abs(r[:rows] - m[:rows]).max() < 1e-6, (mode, k, form)
            checked[int(ours["active"][i])] += 1
    assert checked[0] >= 2 and checked[1] >= 2, checked
    # The IK QPs (19): every 4th of the bench ik walk; ProxQP through qpsolvers gives ours' answer.
    assert s["ik"]["files"] >= 300
    ours = np.load(tmp_path / "ik" / "ours.npz")
    for i in (0, 50, len(ours["ticks"]) - 1):
        k = int(ours["ticks"][i])
        pr = qpsolvers.Problem.load(str(tmp_path / "ik" / f"tick_{k:04d}.npz"))
        sol = qpsolvers.solve_problem(pr, solver="proxqp", eps_abs=1e-10, eps_rel=0)
        assert sol.found, k
        assert np.abs(sol.x - ours["x"][i]).max() < 1e-6, k


def test_bench_command_times_the_walk_command_beside_its_baseline_and_refuses_bad_reps():
    p = subprocess.run([sys.executable, "-m", "dcmwalk.cli", "bench", "command", "--reps", "1", "--distance", "0.2"],
                       capture_output=True, text=True, timeout=600)
    assert p.returncode == 0, p.stderr
    s = json.loads([x for x in p.stdout.splitlines() if x.startswith('{"bench": "command"')][-1])
    assert len(s["variants"]) == 2
    for v in s["variants"].values():
        # the real-time factor is the simulated time over the process's own wall and CPU time
        assert v["simulated_s"] > 0 and len(v["wall_s"]) == 1 and v["cpu_s"][0] > 0
        assert abs(v["rtf_wall_median"] - v["simulated_s"] / v["wall_s"][0]) < 1e-9
    b = subprocess.run([sys.executable, "-m", "dcmwalk.cli", "bench", "command", "--reps", "0"],
                       capture_output=True, text=True, timeout=60)
    assert b.returncode == 2 and "--reps" in b.stderr, b.stderr
