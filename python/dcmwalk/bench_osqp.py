"""OSQP column of `dcmwalk bench mpc`: the DCM MPC QP (paper eqs. 9-12) solved with the `osqp` wheel.

OSQP exists here only as a Python package, so it is timed with its own counters (`info.update_time +
info.solve_time`: the time of the per-tick `osqp_update_*` calls and of `osqp_solve` inside the C library, no
Python overhead), not with Python wall time: update + solve, as every other row of the comparison is timed
(issue 13). The solve alone is printed on the line below the row.

The instances come from the C++ bench (`dcmwalk-bench-mpc <ticks> <file>` exports them: measured DCM, previous
ZMP, support polygon and DCM references of each tick, plus ours' r_0). The QP is built here again from the
formulation of src/dcmwalk/simplified/dcm_mpc.hpp, in w = (xi_0..xi_N, r_0..r_{N-1}) (x, y interleaved):

    min  sum_{k<N} Q |xi_k - xi_ref_k|^2 + R |r_k - r_{k-1}|^2 + Q_N |xi_N - xi_ref_N|^2
    s.t. xi_0 = measured,  xi_{k+1} = F xi_k + G r_k  (F = e^{omega T}, G = 1 - F),  A r_0 <= b,

cost scaled by 1 / max weight like the generic C++ backends. It is set up once; every tick updates q, l, u
(and the polygon rows of A, whose sparsity pattern is fixed, only when the support polygon changes), warm
started from the previous solution.

Usage: python -m dcmwalk.bench_osqp [--instances FILE] [--json LINE] [--eps EPS]
  Without --instances, runs the installed C++ bench once to export the instances and to read ours' timing.
"""
import argparse
import json
import math
import os
import subprocess
import sys
import tempfile

import numpy as np
import scipy.sparse as sp

KMAX = 8  # rows reserved for the support polygon (HalfPlanes::kMax)


def read_instances(path):
    with open(path) as f:
        head = [float(x) for x in f.readline().split()]
        N, T, om = int(head[0]), head[1], head[2]
        if len(head) >= 9:
            q, r, qN = np.array(head[3:5]), np.array(head[5:7]), np.array(head[7:9])
        else:  # an old export without weights: the defaults of DcmMpcParams
            q, r, qN = np.full(2, 7500.0), np.full(2, 9e4), np.full(2, 7500.0)
        inst = []
        for line in f:
            v = [float(x) for x in line.split()]
            if not v:
                continue
            xi, r_prev, n = np.array(v[0:2]), np.array(v[2:4]), int(v[4])
            i = 5
            poly = np.array(v[i:i + 3 * n]).reshape(n, 3)
            i += 3 * n
            ref = np.array(v[i:i + 2 * (N + 1)]).reshape(N + 1, 2)
            i += 2 * (N + 1)
            r0 = np.array(v[i:i + 2]) if len(v) >= i + 2 else None
            inst.append({"xi": xi, "r_prev": r_prev, "A": poly[:, :2], "b": poly[:, 2], "ref": ref, "r0": r0})
    return {"N": N, "T": T, "omega": om, "q": q, "r": r, "q_final": qN}, inst


class OsqpMpc:
    """The full DCM MPC QP in OSQP form: l <= [equalities; polygon] w <= u."""

    def __init__(self, prm, eps):
        import osqp
        self.osqp = osqp
        N = self.N = prm["N"]
        self.n = n = 4 * N + 2
        self.ixi = lambda k: 2 * k
        self.ir = lambda k: 2 * (N + 1) + 2 * k
        q, r, qN = prm["q"], prm["r"], prm["q_final"]
        self.scale = s = 1.0 / max(q.max(), r.max(), qN.max())
        self.wq = np.array([2 * s * (q if k < N else qN) for k in range(N + 1)])  # (N+1, 2)
        self.wr = 2 * s * r
        # Hessian (upper triangle)
        rows, cols, vals = [], [], []
        for k in range(N + 1):
            for i in range(2):
                rows.append(self.ixi(k) + i), cols.append(self.ixi(k) + i), vals.append(self.wq[k, i])
        for k in range(N):
            for i in range(2):
                d = self.wr[i] * (2 if k + 1 < N else 1)
                rows.append(self.ir(k) + i), cols.append(self.ir(k) + i), vals.append(d)
                if k + 1 < N:
                    rows.append(self.ir(k) + i), cols.append(self.ir(k + 1) + i), vals.append(-self.wr[i])
        P = sp.csc_matrix(sp.coo_matrix((vals, (rows, cols)), shape=(n, n)))
        # Constraints: 2N + 2 equality rows, then KMAX polygon rows on r_0 (structural entries, all 2 KMAX kept).
        a = math.exp(prm["omega"] * prm["T"])
        g = 1.0 - a
        rows, cols, vals = [], [], []
        for i in range(2):
            rows.append(i), cols.append(self.ixi(0) + i), vals.append(1.0)
        for k in range(N):
            for i in range(2):
                row = 2 + 2 * k + i
                rows += [row, row, row]
                cols += [self.ixi(k + 1) + i, self.ixi(k) + i, self.ir(k) + i]
                vals += [1.0, -a, -g]
        self.n_eq = 2 * N + 2
        self.m = self.n_eq + KMAX
        poly_ids = []
        for j in range(KMAX):
            for i in range(2):
                poly_ids.append(len(vals))
                rows.append(self.n_eq + j), cols.append(self.ir(0) + i), vals.append(1.0)  # placeholder values
        # Entry ids through the CSC conversion give the positions of the polygon entries in A.data.
        ids = np.arange(1, len(vals) + 1, dtype=float)
        perm = sp.csc_matrix(sp.coo_matrix((ids, (rows, cols)), shape=(self.m, n))).data.astype(int) - 1
        self.A = sp.csc_matrix(sp.coo_matrix((vals, (rows, cols)), shape=(self.m, n)))
        assert self.A.nnz == len(vals)
        pos = np.empty(len(vals), dtype=int)
        pos[perm] = np.arange(len(vals))
        self.poly_idx = pos[np.array(poly_ids)]  # A.data index of polygon entry (j, i) at 2 j + i
        self.l = np.concatenate([np.zeros(self.n_eq), np.full(KMAX, -np.inf)])
        self.u = np.concatenate([np.zeros(self.n_eq), np.full(KMAX, np.inf)])
        self.qv = np.zeros(n)
        self.solver = osqp.OSQP()
        self.solver.setup(P, self.qv, self.A, self.l, self.u, eps_abs=eps, eps_rel=eps, max_iter=100000,
                          polishing=False, warm_starting=True, verbose=False)
        self.poly = None

    def solve(self, it):
        N = self.N
        self.qv[:2 * (N + 1)] = -(self.wq * it["ref"]).ravel()
        self.qv[2 * (N + 1):] = 0.0
        self.qv[self.ir(0):self.ir(0) + 2] = -self.wr * it["r_prev"]
        self.l[:2] = self.u[:2] = it["xi"]
        n = len(it["b"])
        self.u[self.n_eq:] = np.inf
        self.u[self.n_eq:self.n_eq + n] = it["b"]
        key = (it["A"].tobytes(), n)
        upd = {"q": self.qv, "l": self.l, "u": self.u}
        if key != self.poly:
            Ax = np.zeros(2 * KMAX)
            Ax[:2 * n] = it["A"].ravel()
            upd["Ax"], upd["Ax_idx"] = Ax, self.poly_idx
            self.poly = key
        self.solver.update(**upd)
        res = self.solver.solve(raise_error=False)
        info = res.info
        ok = info.status_val == self.osqp.SolverStatus.OSQP_SOLVED
        r0 = np.array(res.x[self.ir(0):self.ir(0) + 2])
        return ok, r0, info


def _pct(x, p):
    x = sorted(x)
    return x[min(len(x) - 1, int(p * len(x)))]


def run(instances, ours=None, eps=1e-6, out=sys.stdout):
    prm, inst = read_instances(instances)
    m = OsqpMpc(prm, eps)
    solve_us, upd_us, iters, fails, dr = [], [], [], 0, []
    for it in inst:
        ok, r0, info = m.solve(it)
        fails += not ok
        solve_us.append(1e6 * info.solve_time)
        upd_us.append(1e6 * (info.update_time + info.solve_time))
        iters.append(info.iter)
        if it["r0"] is not None and ok:
            dr.append(float(np.abs(r0 - it["r0"]).max()))
    med, p99 = _pct(upd_us, 0.5), _pct(upd_us, 0.99)
    ratio = f"{med / ours['median_us']:.1f}" if ours and ours.get("median_us") else "n/a"
    print(f"| osqp (Python wheel, info.update_time + solve_time, eps {eps:g}) | {len(inst)} | {med:.1f} | "
          f"{p99:.1f} | {ratio} | - | {fails} failed |", file=out)
    print(f"osqp: solve alone median {_pct(solve_us, 0.5):.1f} us, p99 {_pct(solve_us, 0.99):.1f} us; "
          f"iterations median {_pct(iters, 0.5)}, max {max(iters)}", file=out)
    if dr:
        print(f"osqp vs ours: max |r_0 difference| {max(dr):.2e} m over {len(dr)} ticks "
              f"(median {_pct(dr, 0.5):.1e} m)", file=out)
    summary = {"bench": "mpc_osqp", "ticks": len(inst), "median_us": round(med, 2), "p99_us": round(p99, 2),
               "median_over_ours": None if ratio == "n/a" else float(ratio), "failed": fails,
               "max_r0_diff_m": max(dr) if dr else None, "eps": eps}
    print(json.dumps(summary), file=out)
    return summary


def _bench_json(text):
    for line in text.splitlines():
        line = line.strip()
        if line.startswith("{") and '"bench": "mpc"' in line:
            return json.loads(line)
    return None


def main(argv=()):
    ap = argparse.ArgumentParser(prog="dcmwalk-bench-osqp", description=__doc__.splitlines()[0])
    ap.add_argument("--instances", help="instances exported by dcmwalk-bench-mpc (default: export them now)")
    ap.add_argument("--json", help="the C++ bench's JSON line (for the ratio to ours)")
    ap.add_argument("--eps", type=float, default=1e-6, help="OSQP eps_abs = eps_rel (default 1e-6)")
    args = ap.parse_args(list(argv))
    try:
        import osqp  # noqa: F401
    except ImportError:
        print("osqp: the `osqp` Python package is not installed; no OSQP column", file=sys.stderr)
        return 0
    ours = None
    if args.json:
        ours = (_bench_json(args.json) or {}).get("ours")
    if args.instances:
        return 0 if run(args.instances, ours, args.eps)["failed"] == 0 else 1
    from .cli import _bin
    exe = _bin("mpc")
    if exe is None:
        print("osqp: dcmwalk-bench-mpc is not installed; no instances", file=sys.stderr)
        return 2
    with tempfile.TemporaryDirectory() as d:
        path = os.path.join(d, "mpc_instances.txt")
        # This run only exports the instances and times ours again (no generic backend).
        p = subprocess.run([exe, "--dense-ticks", "1", "--export", path, "--backends", "ours"], capture_output=True, text=True)
        if p.returncode != 0:
            print(f"osqp: exporting the instances failed:\n{p.stderr}", file=sys.stderr)
            return 1
        if ours is None:
            ours = (_bench_json(p.stdout) or {}).get("ours")
        print(f"OSQP on the same {sum(1 for _ in open(path)) - 1} instances (ours re-timed in the export run: "
              f"median {ours['median_us'] if ours else float('nan'):.2f} us):")
        return 0 if run(path, ours, args.eps)["failed"] == 0 else 1


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
