"""Generic QP solvers on the DCM MPC QPs of a walk (issue 13): export and a comparison that is fair to each.

`dcmwalk bench export --out DIR` (or `python -m dcmwalk.bench_qp export --out DIR`) runs the C++ MPC bench to
record the instances of its walk (a planned 10 s walk at 0.2 m/s, push-like DCM offsets on 20 % of the ticks, the
sequence that ours solved: see bench/mpc.cpp) and writes, for the polygon on r_0 (`first_step/`) and on every step
(`horizon/`), one compressed `.npz` per tick and formulation in the layout that `qpsolvers.Problem.load` reads
(keys P, q, G, h, A, b, lb, ub; absent ones stored as None):

- `tick_KKKK.sparse.npz`: w = (xi_0..xi_N, r_0..r_{N-1}) (x, y interleaved), 4N + 2 variables, the dynamics as
  2N + 2 equalities A w = b, the polygons as G w <= h. Sparse, well conditioned.
- `tick_KKKK.condensed.npz`: w = (r_0..r_{N-1}) only, the DCMs eliminated (xi_k = a^k xi_0 + sum_j a^(k-1-j) g r_j),
  G w <= h. Dense 2N x 2N Hessian; badly conditioned for a 2 s horizon (a^N is about 5400).

Costs scaled by 1 / max weight as in the C++ backends; min 1/2 w'Pw + q'w. `ours.npz` holds ours' answer of each
tick (r plan), the flags active (a polygon row active at ours' solution) and pushed, and ours' time per tick from
the C++ bench of the same instances.

`python -m dcmwalk.bench_qp compare DIR` solves the files with each generic solver on each formulation it takes:
set up once from the first file, then per tick updated with that file's data and solved, warm-started from the
previous solution where the solver allows it (OSQP, ProxQP, DAQP keep their state; PIQP, an interior-point
method, has no warm start), with the same tolerance (--eps, absolute, on the scaled problem), timed the same way
(Python wall time of the update and solve calls, perf_counter; the first, cold, solve of a run excluded). Rows of G that change between ticks keep a fixed
pattern (8 rows per constrained step, zero padded) so that the solvers' update paths apply. It prints medians
and 99th percentiles on unconstrained and constrained ticks apart, over --repeat runs (the spread is min-max of
the per-run medians), and the largest difference of each solver's r plan from ours. qpOASES (no wheel here) runs
through our C++ backend (_core.DenseQp, python/qp_bindings.cpp) on the condensed (dense) formulation. The export
also writes the whole-body IK's QPs to `ik/` and the comparison solves them too: see bench_qp_ik.py.
"""
import argparse
import glob
import json
import math
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy.sparse as sp

KMAX = 8
BIG = 1e20


# ------------------------------------------------------------------------------------------------ instances
def read_instances(path):
    """The text export of dcmwalk-bench-mpc --export (see bench/mpc.cpp)."""
    with open(path) as f:
        head = [float(x) for x in f.readline().split()]
        N, T, om = int(head[0]), head[1], head[2]
        q, r, qN = np.array(head[3:5]), np.array(head[5:7]), np.array(head[7:9])
        S = int(head[9]) if len(head) >= 10 else 1
        inst = []
        for line in f:
            v = [float(x) for x in line.split()]
            if not v:
                continue
            xi, r_prev = np.array(v[0:2]), np.array(v[2:4])
            i = 4
            polys = []
            for _ in range(S):
                n = int(v[i])
                poly = np.array(v[i + 1:i + 1 + 3 * n]).reshape(n, 3)
                polys.append((poly[:, :2], poly[:, 2]))
                i += 1 + 3 * n
            ref = np.array(v[i:i + 2 * (N + 1)]).reshape(N + 1, 2)
            i += 2 * (N + 1)
            m = 1 if S == 1 else N
            plan = np.array(v[i:i + 2 * m]).reshape(m, 2)
            i += 2 * m
            active, pushed = (int(v[i]), int(v[i + 1])) if len(v) >= i + 2 else (0, 0)
            inst.append({"xi": xi, "r_prev": r_prev, "polys": polys, "ref": ref, "plan": plan, "active": active,
                         "pushed": pushed})
    return {"N": N, "T": T, "omega": om, "q": q, "r": r, "q_final": qN, "S": S}, inst


# ------------------------------------------------------------------------------------------------ formulations
def _weights(prm):
    N = prm["N"]
    s = 1.0 / max(prm["q"].max(), prm["r"].max(), prm["q_final"].max())
    wq = np.array([2 * s * (prm["q"] if k < N else prm["q_final"]) for k in range(N + 1)])  # (N+1, 2)
    return s, wq, 2 * s * prm["r"]


def _polygon_rows(prm, it, col0, n):
    """G (dense), h of the polygons on r_s, s < S; r_s at columns col0 + 2 s (+ x, y)."""
    rows, h = [], []
    for s, (A, b) in enumerate(it["polys"]):
        for j in range(len(b)):
            g = np.zeros(n)
            g[col0 + 2 * s:col0 + 2 * s + 2] = A[j]
            rows.append(g), h.append(b[j])
    return np.array(rows), np.array(h)


def sparse_problem(prm, it):
    N = prm["N"]
    n = 4 * N + 2
    ir = 2 * (N + 1)
    _, wq, wr = _weights(prm)
    P = np.zeros((n, n))
    for k in range(N + 1):
        P[2 * k, 2 * k], P[2 * k + 1, 2 * k + 1] = wq[k]
    for k in range(N):
        for i in range(2):
            c = ir + 2 * k + i
            P[c, c] += wr[i] * (2 if k + 1 < N else 1)
            if k + 1 < N:
                P[c, c + 2] = P[c + 2, c] = -wr[i]
    q = np.zeros(n)
    q[:ir] = -(wq * it["ref"]).ravel()
    q[ir:ir + 2] = -wr * it["r_prev"]
    a = math.exp(prm["omega"] * prm["T"])
    g = 1.0 - a
    A = np.zeros((2 * N + 2, n))
    b = np.zeros(2 * N + 2)
    A[0, 0] = A[1, 1] = 1.0
    b[:2] = it["xi"]
    for k in range(N):
        for i in range(2):
            row = 2 + 2 * k + i
            A[row, 2 * (k + 1) + i], A[row, 2 * k + i], A[row, ir + 2 * k + i] = 1.0, -a, -g
    G, h = _polygon_rows(prm, it, ir, n)
    return {"P": P, "q": q, "G": G, "h": h, "A": A, "b": b}


_condensed_cache = {}


def _condensed_matrices(prm):
    key = (prm["N"], prm["T"], prm["omega"], tuple(prm["q"]), tuple(prm["r"]), tuple(prm["q_final"]))
    if key in _condensed_cache:
        return _condensed_cache[key]
    N = prm["N"]
    a = math.exp(prm["omega"] * prm["T"])
    g = 1.0 - a
    _, wq, wr = _weights(prm)
    k = np.arange(1, N + 1)[:, None]
    j = np.arange(N)[None, :]
    Gam = np.where(j < k, g * a ** np.maximum(k - 1 - j, 0), 0.0)  # (N x N): xi_k (k = 1..N) from r_0..r_{N-1}
    phi = a ** np.arange(1, N + 1)  # xi_k from xi_0
    D = np.eye(N) - np.eye(N, k=-1)  # r_k - r_{k-1} (r_{-1} is data)
    Hs = []
    for i in range(2):
        W = wq[1:, i]
        Hs.append(Gam.T @ (W[:, None] * Gam) + wr[i] * D.T @ D)
    P = np.zeros((2 * N, 2 * N))
    for i in range(2):
        P[i::2, i::2] = Hs[i]
    out = (P, Gam, phi, wq, wr)
    _condensed_cache[key] = out
    return out


def condensed_problem(prm, it):
    N = prm["N"]
    P, Gam, phi, wq, wr = _condensed_matrices(prm)
    q = np.zeros(2 * N)
    for i in range(2):
        e = phi * it["xi"][i] - it["ref"][1:, i]
        qi = Gam.T @ (wq[1:, i] * e)
        qi[0] -= wr[i] * it["r_prev"][i]
        q[i::2] = qi
    G, h = _polygon_rows(prm, it, 0, 2 * N)
    return {"P": P, "q": q, "G": G, "h": h, "A": None, "b": None}


def r_plan(form, x, N):
    x = np.asarray(x)
    return (x[2 * (N + 1):] if form == "sparse" else x).reshape(N, 2)


# ------------------------------------------------------------------------------------------------ export
def save_problem(path, pr):
    """The keys of qpsolvers.Problem.save (P, q, G, h, A, b, lb, ub; None where absent), compressed."""
    arr = {k: (np.array(pr.get(k)) if pr.get(k) is not None else np.array(None, dtype=object))
           for k in ("P", "q", "G", "h", "A", "b", "lb", "ub")}
    np.savez_compressed(path, **arr)


def run_cpp_bench(args_list, exe=None):
    from .cli import _bin
    exe = exe or _bin("mpc")
    if exe is None:
        raise SystemExit("dcmwalk-bench-mpc is not installed")
    p = subprocess.run([exe] + args_list, capture_output=True, text=True)
    if p.returncode != 0:
        raise SystemExit(f"dcmwalk-bench-mpc failed:\n{p.stderr}")
    return json.loads([x for x in p.stdout.splitlines() if x.startswith('{"bench": "mpc"')][-1])


def export(out, ticks=200, every=1, exe=None, ik_exe=None, ik_joint_velocity_limit_deg=0.0):
    os.makedirs(out, exist_ok=True)
    summary = {}
    for mode, flag in (("first_step", "0"), ("horizon", "1")):
        d = os.path.join(out, mode)
        os.makedirs(d, exist_ok=True)
        with tempfile.TemporaryDirectory() as tmp:
            path = os.path.join(tmp, "inst.txt")
            print(f"export: {mode}: running dcmwalk-bench-mpc ({ticks} ticks, ours only)", file=sys.stderr)
            js = run_cpp_bench(["--backends", "ours", "--ticks", str(ticks), "--constrain-horizon", flag,
                                "--export", path], exe)
            prm, inst = read_instances(path)
        kept = list(range(0, len(inst), every))
        for c, k in enumerate(kept):
            it = inst[k]
            save_problem(os.path.join(d, f"tick_{k:04d}.sparse.npz"), sparse_problem(prm, it))
            save_problem(os.path.join(d, f"tick_{k:04d}.condensed.npz"), condensed_problem(prm, it))
            if c % max(1, len(kept) // 10) == 0:
                print(f"export: {mode}: {c}/{len(kept)} ticks written", file=sys.stderr)
        N = prm["N"]
        plans = np.array([np.vstack([it["plan"], np.full((N - len(it["plan"]), 2), np.nan)]) for it in inst])
        np.savez_compressed(os.path.join(d, "ours.npz"), ticks=np.array(kept), r_plan=plans[kept],
                            active=np.array([inst[k]["active"] for k in kept]),
                            pushed=np.array([inst[k]["pushed"] for k in kept]),
                            ours_median_us=js["ours"]["median_us"], ours_p99_us=js["ours"]["p99_us"],
                            ours_unconstrained_median_us=js["ours"]["unconstrained"]["median_us"],
                            ours_constrained_median_us=js["ours"]["constrained"]["median_us"],
                            N=N, S=prm["S"], omega=prm["omega"])
        summary[mode] = {"files": 2 * len(kept), "ticks": len(kept), "active": int(sum(inst[k]["active"] for k in kept))}
    from . import bench_qp_ik  # the whole-body IK QPs (eq. 19) in DIR/ik/
    summary["ik"] = bench_qp_ik.export(out, ik_exe, every, ik_joint_velocity_limit_deg)
    with open(os.path.join(out, "README.md"), "w") as f:
        f.write(__doc__ + "\n" + bench_qp_ik.__doc__)
    print(json.dumps({"bench": "export", "out": out, **summary}))
    return summary


# ------------------------------------------------------------------------------------------------ solvers
def _load(path):
    from qpsolvers import Problem
    return Problem.load(path)


def _padded_G(pr, n, S, col0):
    """G with KMAX rows per constrained step (zero rows, h = BIG, beyond the polygon's own) -> (G dense, h)."""
    G = np.zeros((KMAX * S, n))
    h = np.full(KMAX * S, BIG)
    cnt = [0] * S
    for row, hv in zip(np.atleast_2d(pr.G), np.atleast_1d(pr.h)):
        c = int(np.flatnonzero(row)[0])
        s = (c - col0) // 2
        G[KMAX * s + cnt[s]], h[KMAX * s + cnt[s]] = row, hv
        cnt[s] += 1
    return G, h


def _pattern_csc(M, S, col0, n_top=0):
    """csc with a fixed pattern: every entry of the top n_top rows that is nonzero, and both r_s columns of each
    padded polygon row (zeros kept explicit)."""
    mask = M != 0
    for s in range(S):
        mask[n_top + KMAX * s:n_top + KMAX * (s + 1), col0 + 2 * s:col0 + 2 * s + 2] = True
    r, c = np.nonzero(mask)
    order = np.lexsort((r, c))
    r, c = r[order], c[order]
    m = sp.csc_matrix((np.ones(len(r)), (r, c)), shape=M.shape)
    m.sort_indices()
    rr = np.repeat(np.arange(M.shape[1]), np.diff(m.indptr))
    m.data = M[m.indices, rr].astype(float)
    return m


class Adapter:
    """One solver on one formulation: setup(first problem), then step(problem) = update + solve -> x."""
    warm = True

    def __init__(self, form, S, N, eps):
        self.form, self.S, self.N, self.eps = form, S, N, eps
        self.col0 = 2 * (N + 1) if form == "sparse" else 0


class Osqp(Adapter):
    name = "osqp"

    def setup(self, pr):
        import osqp
        self.osqp = osqp
        n = len(pr.q)
        G, h = _padded_G(pr, n, self.S, self.col0)
        neq = 0 if pr.A is None or pr.A.ndim == 0 else pr.A.shape[0]
        M = np.vstack([pr.A, G]) if neq else G
        self.neq = neq
        self.Acsc = _pattern_csc(M, self.S, self.col0, neq)
        self.l = np.concatenate([pr.b if neq else [], np.full(len(h), -np.inf)])
        self.u = np.concatenate([pr.b if neq else [], h])
        self.u[self.u >= BIG] = np.inf
        self.s = osqp.OSQP()
        self.s.setup(sp.csc_matrix(sp.triu(sp.csc_matrix(pr.P))), pr.q, self.Acsc, self.l, self.u, eps_abs=self.eps,
                     eps_rel=0.0, max_iter=200000, polishing=False, warm_starting=True, verbose=False)
        self.data = self.Acsc.data.copy()

    def step(self, pr):
        n = len(pr.q)
        G, h = _padded_G(pr, n, self.S, self.col0)
        neq = self.neq
        rr = np.repeat(np.arange(n), np.diff(self.Acsc.indptr))
        Mrow = self.Acsc.indices
        data = np.where(Mrow < neq, self.data, G[np.maximum(Mrow - neq, 0), rr])
        if neq:
            self.l[:neq] = self.u[:neq] = pr.b
        hu = h.copy()
        hu[hu >= BIG] = np.inf
        self.u[neq:] = hu
        t0 = time.perf_counter()
        if not np.array_equal(data, self.data):
            self.s.update(q=pr.q, l=self.l, u=self.u, Ax=data)
            self.data = data
        else:
            self.s.update(q=pr.q, l=self.l, u=self.u)
        res = self.s.solve(raise_error=False)
        dt = time.perf_counter() - t0
        return res.info.status_val == self.osqp.SolverStatus.OSQP_SOLVED, res.x, dt, res.info.iter


class ProxDense(Adapter):
    name = "proxqp dense"
    backend = "dense"

    def setup(self, pr):
        import proxsuite
        self.px = proxsuite.proxqp
        n = len(pr.q)
        G, h = _padded_G(pr, n, self.S, self.col0)
        self.neq = 0 if pr.A is None or pr.A.ndim == 0 else pr.A.shape[0]
        self.qp = getattr(self.px, self.backend).QP(n, self.neq, len(h))
        st = self.qp.settings
        st.eps_abs, st.eps_rel, st.max_iter, st.verbose = self.eps, 0.0, 100000, False
        st.initial_guess = self.px.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        self.l = np.full(len(h), -BIG)
        self._init(pr, G, h)
        self.first = True

    def _init(self, pr, G, h):
        """Initializes the QP with the first problem (after its settings)."""
        self.qp.init(pr.P, pr.q, pr.A if self.neq else None, pr.b if self.neq else None, G, self.l, h)

    def step(self, pr):
        n = len(pr.q)
        G, h = _padded_G(pr, n, self.S, self.col0)
        t0 = time.perf_counter()
        if self.first:
            self.first = False
        else:
            self.qp.update(g=pr.q, b=pr.b if self.neq else None, C=G, l=self.l, u=h)
        self.qp.solve()
        dt = time.perf_counter() - t0
        r = self.qp.results
        return r.info.status == self.px.QPSolverOutput.PROXQP_SOLVED, r.x.copy(), dt, r.info.iter


class ProxSparse(ProxDense):
    name = "proxqp sparse"
    backend = "sparse"

    def _init(self, pr, G, h):
        self.C = _pattern_csc(G, self.S, self.col0)
        self.qp.init(sp.csc_matrix(pr.P), pr.q, sp.csc_matrix(pr.A) if self.neq else None,
                     pr.b if self.neq else None, self.C, self.l, h)

    def step(self, pr):
        n = len(pr.q)
        G, h = _padded_G(pr, n, self.S, self.col0)
        rr = np.repeat(np.arange(n), np.diff(self.C.indptr))
        data = G[self.C.indices, rr]
        t0 = time.perf_counter()
        if self.first:
            self.first = False
        else:
            if not np.array_equal(data, self.C.data):
                self.C.data[:] = data
                self.qp.update(g=pr.q, b=pr.b if self.neq else None, C=self.C, l=self.l, u=h)
            else:
                self.qp.update(g=pr.q, b=pr.b if self.neq else None, l=self.l, u=h)
        self.qp.solve()
        dt = time.perf_counter() - t0
        r = self.qp.results
        return r.info.status == self.px.QPSolverOutput.PROXQP_SOLVED, r.x.copy(), dt, r.info.iter


class Piqp(Adapter):
    name = "piqp"
    warm = False

    def setup(self, pr):
        import piqp
        self.piqp = piqp
        n = len(pr.q)
        G, h = _padded_G(pr, n, self.S, self.col0)
        neq = 0 if pr.A is None or pr.A.ndim == 0 else pr.A.shape[0]
        self.neq = neq
        self.dense = self.form == "condensed"
        self.s = piqp.DenseSolver() if self.dense else piqp.SparseSolver()
        st = self.s.settings
        st.eps_abs, st.eps_rel, st.verbose, st.max_iter = self.eps, 0.0, False, 10000
        hu = h.copy()
        hu[hu >= BIG] = np.inf
        if self.dense:
            self.s.setup(pr.P, pr.q, pr.A if neq else None, pr.b if neq else None, G, None, hu)
        else:
            self.C = _pattern_csc(G, self.S, self.col0)
            self.s.setup(sp.csc_matrix(pr.P), pr.q, sp.csc_matrix(pr.A) if neq else None, pr.b if neq else None,
                         self.C, None, hu)
        self.first = True

    def step(self, pr):
        n = len(pr.q)
        G, h = _padded_G(pr, n, self.S, self.col0)
        hu = h.copy()
        hu[hu >= BIG] = np.inf
        if not self.dense:
            rr = np.repeat(np.arange(n), np.diff(self.C.indptr))
            data = G[self.C.indices, rr]
        t0 = time.perf_counter()
        if self.first:
            self.first = False
        elif self.dense:
            self.s.update(c=pr.q, b=pr.b if self.neq else None, G=G, h_u=hu)
        else:
            self.C.data[:] = data
            self.s.update(c=pr.q, b=pr.b if self.neq else None, G=self.C, h_u=hu)
        status = self.s.solve()
        dt = time.perf_counter() - t0
        return status == self.piqp.PIQP_SOLVED, np.array(self.s.result.x), dt, self.s.result.info.iter


class Daqp(Adapter):
    name = "daqp"

    def setup(self, pr):
        import daqp
        self.daqp = daqp
        n = len(pr.q)
        G, h = _padded_G(pr, n, self.S, self.col0)
        self.m = daqp.Model()
        self.lo = np.full(len(h), -1e30)
        h = np.where(h >= BIG, 1e30, h)
        self.m.setup(np.ascontiguousarray(pr.P), pr.q.copy(), np.ascontiguousarray(G), h, self.lo,
                     np.zeros(len(h), dtype=np.intc))
        st = self.m.settings
        st["primal_tol"] = self.eps
        st["iter_limit"] = 100000
        self.m.settings = st
        self.first = True

    def step(self, pr):
        n = len(pr.q)
        G, h = _padded_G(pr, n, self.S, self.col0)
        h = np.where(h >= BIG, 1e30, h)
        t0 = time.perf_counter()
        if self.first:
            self.first = False
        else:
            self.m.update(f=pr.q.copy(), A=np.ascontiguousarray(G), bupper=h, blower=self.lo)
        x, fval, flag, info = self.m.solve()
        dt = time.perf_counter() - t0
        return flag == 1, np.array(x), dt, info.get("iterations", -1) if isinstance(info, dict) else -1


class QpOases(Adapter):
    """qpOASES (SQProblem, dense, hotstarted from the previous active set) through our C++ QpSolver backend
    (_core.DenseQp: no qpOASES wheel here); the constant Hessian and equality matrix are passed once, the polygon
    rows only when they change. qpOASES is an active-set method: it has no eps_abs (it solves to machine
    precision), so --eps does not apply to it."""
    name = "qpoases"

    def setup(self, pr):
        from . import _core
        n = len(pr.q)
        G, h = _padded_G(pr, n, self.S, self.col0)
        neq = 0 if pr.A is None or pr.A.ndim == 0 else pr.A.shape[0]
        self.neq = neq
        self.qp = _core.DenseQp("qpoases", n, neq, len(h), self.eps, 100000, True)
        self.l = np.full(len(h), -np.inf)
        self.P, self.A = np.ascontiguousarray(pr.P, dtype=float), (np.ascontiguousarray(pr.A, dtype=float) if neq else None)
        self.G = None

    def step(self, pr):
        n = len(pr.q)
        G, h = _padded_G(pr, n, self.S, self.col0)
        hu = np.where(h >= BIG, np.inf, h)
        newG = self.G is None or not np.array_equal(G, self.G)
        Gc = np.ascontiguousarray(G) if newG else None
        b = np.ascontiguousarray(pr.b, dtype=float) if self.neq else None
        t0 = time.perf_counter()
        status, x, it = self.qp.solve(np.ascontiguousarray(pr.q, dtype=float), b, Gc, self.l, hu, self.P, self.A)
        dt = time.perf_counter() - t0
        self.P = self.A = None  # kept by the solver
        if newG:
            self.G = G
        return status == "solved", x, dt, it


SOLVERS = {"osqp": Osqp, "proxqp_dense": ProxDense, "proxqp_sparse": ProxSparse, "piqp": Piqp, "daqp": Daqp,
           "qpoases": QpOases}
# Formulations each solver takes: DAQP is a dense solver (condensed only); ProxQP dense on the sparse-sized
# problem is measured by the C++ bench (0.07-0.3 s a tick), not here.
PAIRS = [("osqp", "sparse"), ("osqp", "condensed"), ("proxqp_sparse", "sparse"), ("proxqp_dense", "condensed"),
         ("piqp", "sparse"), ("piqp", "condensed"), ("daqp", "condensed"), ("qpoases", "condensed")]


def _pct(x, p):
    x = sorted(x)
    return x[min(len(x) - 1, int(p * len(x)))] if x else float("nan")


def compare(d, eps=1e-8, repeat=3, only=None, modes=("first_step", "horizon", "ik"), max_ticks=None, budget_s=60.0,
            start=40, out=sys.stdout):
    results = []
    for mode in modes:
        md = os.path.join(d, mode)
        if mode == "ik" or not os.path.isdir(md):  # ik: bench_qp_ik.compare below
            continue
        ours = np.load(os.path.join(md, "ours.npz"))
        ticks = [int(t) for t in ours["ticks"] if int(t) >= start][:max_ticks]
        N, S = int(ours["N"]), int(ours["S"])
        active = {int(t): int(a) for t, a in zip(ours["ticks"], ours["active"])}
        plan = {int(t): p for t, p in zip(ours["ticks"], ours["r_plan"])}
        probs = {form: [_load(os.path.join(md, f"tick_{k:04d}.{form}.npz")) for k in ticks]
                 for form in ("sparse", "condensed")}
        print(f"\n{mode}: {len(ticks)} ticks (N = {N}, polygon on {'every step' if S > 1 else 'r_0'}), constraint "
              f"active at ours' solution on {sum(active[k] for k in ticks)}; ours (C++ bench, same instances) median "
              f"{float(ours['ours_median_us']):.1f} us (unconstrained {float(ours['ours_unconstrained_median_us']):.1f}"
              f", constrained {float(ours['ours_constrained_median_us']):.1f})", file=out)
        print("| solver | formulation | warm start | ticks free / constrained | median free [us] (min-max over runs) | "
              "p99 free | median constrained [us] (min-max) | p99 constrained | failed | max abs r - ours [m] "
              "(r_0 / plan) |", file=out)
        print("|---|---|---|---|---|---|---|---|---|---|", file=out)
        for sname, form in PAIRS:
            if only and sname not in only:
                continue
            meds_f, meds_c, p99f, p99c = [], [], [], []
            fails, dr0, dplan = 0, 0.0, 0.0
            try:
                for rep in range(repeat):
                    a = SOLVERS[sname](form, S, N, eps)
                    a.setup(probs[form][0])
                    tf, tc = [], []
                    t_run = time.perf_counter()
                    for c, (k, pr) in enumerate(zip(ticks, probs[form])):
                        if time.perf_counter() - t_run > budget_s:  # a slow solver: the ticks so far only
                            break
                        ok, x, dt, _ = a.step(pr)
                        if c > 0:  # the first solve of a run is cold: not in the warm-started statistics
                            (tc if active[k] else tf).append(1e6 * dt)
                        if rep == 0:
                            fails += not ok
                            if ok and x is not None:
                                rp = r_plan(form, x, N)
                                m = plan[k]
                                dr0 = max(dr0, float(np.abs(rp[0] - m[0]).max()))
                                if S > 1:
                                    dplan = max(dplan, float(np.nanmax(np.abs(rp - m))))
                    n_free, n_con = len(tf), len(tc)
                    meds_f.append(_pct(tf, 0.5)), meds_c.append(_pct(tc, 0.5))
                    p99f.append(_pct(tf, 0.99)), p99c.append(_pct(tc, 0.99))
                    print(f"compare: {mode} {sname} {form}: run {rep + 1}/{repeat}", file=sys.stderr)
            except Exception as e:  # a solver that refuses the formulation: say so in the table
                print(f"| {sname} | {form} | - | - | failed: {type(e).__name__}: {str(e)[:80]} | | | | | |", file=out)
                continue
            mf, mc = float(np.median(meds_f)), float(np.median(meds_c))
            row = {"mode": mode, "solver": sname, "formulation": form, "warm": SOLVERS[sname].warm,
                   "free_median_us": mf, "free_median_range_us": [min(meds_f), max(meds_f)],
                   "free_p99_us": float(np.median(p99f)), "constrained_median_us": mc,
                   "constrained_median_range_us": [min(meds_c), max(meds_c)],
                   "constrained_p99_us": float(np.median(p99c)), "failed": fails, "max_r0_diff_m": dr0,
                   "max_plan_diff_m": dplan if S > 1 else None, "eps": eps, "repeat": repeat}
            results.append(row)
            row["ticks_free"], row["ticks_constrained"] = n_free, n_con
            print(f"| {sname} | {form} | {'yes' if row['warm'] else 'no'} | {n_free} / {n_con} | {mf:.0f} ({min(meds_f):.0f}-"
                  f"{max(meds_f):.0f}) | {row['free_p99_us']:.0f} | {mc:.0f} ({min(meds_c):.0f}-{max(meds_c):.0f}) | "
                  f"{row['constrained_p99_us']:.0f} | {fails} | {dr0:.1e}" + (f" / {dplan:.1e}" if S > 1 else "")
                  + " |", file=out)
    print(json.dumps({"bench": "qp_compare", "eps": eps, "repeat": repeat, "results": results}), file=out)
    if "ik" in modes:
        from . import bench_qp_ik
        ik_only = {s for s in only if s in bench_qp_ik.IK_SOLVERS} if only else None
        if not only or ik_only:
            results += bench_qp_ik.compare(d, eps, repeat, ik_only, max_ticks, out)
    return results


def main(argv=()):
    ap = argparse.ArgumentParser(prog="python -m dcmwalk.bench_qp", description=__doc__.splitlines()[0])
    sub = ap.add_subparsers(dest="cmd", required=True)
    e = sub.add_parser("export", help="write the MPC QPs of the bench walk as .npz files (qpsolvers layout)")
    e.add_argument("--out", required=True, metavar="DIR", help="output folder")
    e.add_argument("--ticks", type=int, default=200, help="ticks of the walk to export (default 200: two pushes)")
    e.add_argument("--every", type=int, default=1, help="keep every K-th tick (MPC and IK; default 1)")
    e.add_argument("--bench-exe", help="the dcmwalk-bench-mpc to run (default: the installed one)")
    e.add_argument("--ik-bench-exe", help="the dcmwalk-bench-ik to run (default: the installed one)")
    e.add_argument("--ik-joint-velocity-limit-deg", type=float, default=0.0,
                   help="> 0: the IK walk with this joint velocity limit [deg/s], so that bounds become active "
                        "(60: active on about 150 of the 1401 QPs; default 0: the robot's, none active)")
    c = sub.add_parser("compare", help="solve the exported files with each generic solver")
    c.add_argument("dir", metavar="DIR", help="a folder written by export")
    c.add_argument("--eps", type=float, default=1e-8, help="absolute tolerance for every solver (default 1e-8)")
    c.add_argument("--repeat", type=int, default=3, help="timed runs per solver (default 3)")
    c.add_argument("--solvers", help="comma-separated subset of " + ",".join(SOLVERS) + " (ik: osqp, proxqp_dense, "
                   "piqp, daqp, qpoases)")
    c.add_argument("--max-ticks", type=int, help="use only K exported ticks")
    c.add_argument("--start", type=int, default=40, help="first tick used (default 40: the first push is at 50-69)")
    c.add_argument("--modes", default="first_step,horizon,ik",
                   help="first_step,horizon (the MPC), ik (the whole-body IK) (default all three)")
    c.add_argument("--budget", type=float, default=60.0, help="seconds per solver and run; a slower solver is timed "
                   "on the ticks it reached (default 60)")
    a = ap.parse_args(list(argv))
    if a.cmd == "export":
        export(a.out, a.ticks, a.every, a.bench_exe, a.ik_bench_exe, a.ik_joint_velocity_limit_deg)
        return 0
    only = set(a.solvers.split(",")) if a.solvers else None
    if only and only - set(SOLVERS):
        ap.error(f"--solvers: unknown {sorted(only - set(SOLVERS))}; expected among {','.join(SOLVERS)}")
    compare(a.dir, a.eps, a.repeat, only, tuple(a.modes.split(",")), a.max_ticks, a.budget, a.start)
    return 0


if __name__ == "__main__":
    sys.exit(main(sys.argv[1:]))
