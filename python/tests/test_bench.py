"""Benchmarks as a user runs them: the installed executables start from site-packages, and the OSQP column solves
the same DCM MPC instances as ours to the same first ZMP (two independent solvers, one answer)."""
import json
import subprocess
import sys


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
