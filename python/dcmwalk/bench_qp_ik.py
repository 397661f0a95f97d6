"""The whole-body IK QPs (paper eq. 19) for the generic-solver comparison (issue 13), beside the MPC's (bench_qp.py).

Export (`dcmwalk bench export --out DIR` writes `DIR/ik/`): `dcmwalk-bench-ik --export` records the QPs that
WholeBodyIk builds along its 10-step reference walk (iCub, position mode, the ours backend; bench/ik.cpp), one
compressed `tick_KKKK.npz` per tick in the layout of `qpsolvers.Problem.load` (P = H, q = g, A x = b the feet and
CoM tasks, lb <= x <= ub: the joint velocity bounds (15)-(18) on the joint variables, -inf/+inf on the 6 base
variables; G, h absent), and `ours.npz`: ours' answer per tick (the IK's nu), ours' solve time (BoxEqQp::solve on
the same sequence, warm-started from the previous QP's active set, as in the controller) and its active bounds.

Compare (`dcmwalk bench qp DIR`): each solver set up once on the first QP, then per tick updated with all the data
(H, g, A, b and the bounds change every tick) and solved, warm-started where the solver allows it, the same
absolute tolerance (--eps), timed the same way as the MPC's (Python wall time of the update and solve calls); the
bounds go to each solver in the form it takes natively (OSQP, ProxQP dense and qpOASES through our backend: rows
[0 I]; PIQP and DAQP: variable bounds). Reported: medians and p99 on the ticks without and with active bounds
(ours' answer) apart, and the largest difference of each solver's x from ours.
"""
import json
import os
import subprocess
import sys
import tempfile
import time

import numpy as np
import scipy.sparse as sp


def read_export(path):
    """The binary file of dcmwalk-bench-ik --export (layout: exportQps in bench/ik.cpp)."""
    v = np.fromfile(path, dtype="<f8")
    n, m, nb, count = (int(x) for x in v[:4])
    rec = n * n + n + m * n + m + 2 * nb + n + 3
    if len(v) != 4 + count * rec:
        raise SystemExit(f"{path}: expected {4 + count * rec} values for {count} QPs, got {len(v)}")
    out = []
    for k in range(count):
        r = v[4 + k * rec:4 + (k + 1) * rec]
        i = 0

        def take(size, shape=None):
            nonlocal i
            a = r[i:i + size]
            i += size
            return a.reshape(shape) if shape else a.copy()
        H = take(n * n, (n, n))
        g = take(n)
        A = take(m * n, (m, n))
        b, lo, hi, x = take(m), take(nb), take(nb), take(n)
        us, active, fallback = take(3)
        out.append({"H": H, "g": g, "A": A, "b": b, "lo": lo, "hi": hi, "x": x, "us": us,
                    "active": int(active), "fallback": int(fallback)})
    return {"n": n, "m": m, "nb": nb}, out


def export(out, exe=None, every=1, joint_velocity_limit_deg=0.0):
    from .bench_qp import save_problem
    from .cli import _bin
    exe = exe or _bin("ik")
    if exe is None:
        raise SystemExit("dcmwalk-bench-ik is not installed")
    d = os.path.join(out, "ik")
    os.makedirs(d, exist_ok=True)
    with tempfile.TemporaryDirectory() as tmp:
        path = os.path.join(tmp, "ik.bin")
        print("export: ik: running dcmwalk-bench-ik --repeats 1 --export", file=sys.stderr)
        extra = ["--joint-velocity-limit-deg", str(joint_velocity_limit_deg)] if joint_velocity_limit_deg > 0 else []
        p = subprocess.run([exe, "--repeats", "1", "--export", path] + extra, capture_output=True, text=True)
        if p.returncode != 0:
            raise SystemExit(f"dcmwalk-bench-ik failed:\n{p.stderr}")
        dims, qps = read_export(path)
    n, nb = dims["n"], dims["nb"]
    kept = list(range(0, len(qps), every))
    qps = [qps[k] for k in kept]
    for k, q in zip(kept, qps):
        lb = np.concatenate([np.full(n - nb, -np.inf), q["lo"]])
        ub = np.concatenate([np.full(n - nb, np.inf), q["hi"]])
        save_problem(os.path.join(d, f"tick_{k:04d}.npz"),
                     {"P": q["H"], "q": q["g"], "A": q["A"], "b": q["b"], "lb": lb, "ub": ub})
    us = np.array([q["us"] for q in qps])
    np.savez_compressed(os.path.join(d, "ours.npz"), ticks=np.array(kept), x=np.array([q["x"] for q in qps]),
                        ours_us=us, active=np.array([q["active"] for q in qps]),
                        fallback=np.array([q["fallback"] for q in qps]), n=n, m=dims["m"], nb=nb)
    print(f"export: ik: {len(qps)} QPs (n = {n}, {dims['m']} equalities, {nb} bounds), ours median "
          f"{np.median(us):.1f} us", file=sys.stderr)
    return {"files": len(qps), "ticks": len(qps), "active": int(sum(q["active"] > 0 for q in qps))}


# ------------------------------------------------------------------------------------------------ solvers
class IkAdapter:
    warm = True

    def __init__(self, nb, eps):
        self.nb, self.eps = nb, eps


class Osqp(IkAdapter):
    name = "osqp"

    def setup(self, pr):
        import osqp
        self.osqp = osqp
        n, m = len(pr.q), pr.A.shape[0]
        self.m = m
        C = np.hstack([np.zeros((self.nb, n - self.nb)), np.eye(self.nb)])
        full = np.ones((m + self.nb, n))
        full[m:] = C != 0
        self.mask_A = full.astype(bool)  # a fixed pattern: every entry of A, the ones of [0 I]
        self.P_pat = sp.csc_matrix(np.triu(np.ones((n, n))))
        self.A_pat = sp.csc_matrix(full)
        self.s = osqp.OSQP()
        self.s.setup(self._P(pr), pr.q, self._A(pr), *self._lu(pr), eps_abs=self.eps, eps_rel=0.0, max_iter=200000,
                     polishing=False, warm_starting=True, verbose=False)
        self.first = True

    def _P(self, pr):
        P = self.P_pat.copy()
        rr = np.repeat(np.arange(P.shape[1]), np.diff(P.indptr))
        P.data = pr.P[P.indices, rr]
        return P

    def _A(self, pr):
        n = len(pr.q)
        M = np.vstack([pr.A, np.hstack([np.zeros((self.nb, n - self.nb)), np.eye(self.nb)])])
        A = self.A_pat.copy()
        rr = np.repeat(np.arange(A.shape[1]), np.diff(A.indptr))
        A.data = M[A.indices, rr]
        return A

    def _lu(self, pr):
        return (np.concatenate([pr.b, pr.lb[-self.nb:]]), np.concatenate([pr.b, pr.ub[-self.nb:]]))

    def step(self, pr):
        P, A = self._P(pr), self._A(pr)
        lo, up = self._lu(pr)
        t0 = time.perf_counter()
        if self.first:
            self.first = False
        else:
            self.s.update(Px=P.data, Ax=A.data, q=pr.q, l=lo, u=up)
        res = self.s.solve(raise_error=False)
        dt = time.perf_counter() - t0
        return res.info.status_val == self.osqp.SolverStatus.OSQP_SOLVED, res.x, dt


class ProxDense(IkAdapter):
    name = "proxqp_dense"

    def setup(self, pr):
        import proxsuite
        self.px = proxsuite.proxqp
        n, m = len(pr.q), pr.A.shape[0]
        self.C = np.hstack([np.zeros((self.nb, n - self.nb)), np.eye(self.nb)])
        self.qp = self.px.dense.QP(n, m, self.nb)
        st = self.qp.settings
        st.eps_abs, st.eps_rel, st.max_iter, st.verbose = self.eps, 0.0, 100000, False
        st.initial_guess = self.px.InitialGuess.WARM_START_WITH_PREVIOUS_RESULT
        self.qp.init(pr.P, pr.q, pr.A, pr.b, self.C, pr.lb[-self.nb:], pr.ub[-self.nb:])
        self.first = True

    def step(self, pr):
        t0 = time.perf_counter()
        if self.first:
            self.first = False
        else:
            self.qp.update(H=pr.P, g=pr.q, A=pr.A, b=pr.b, l=pr.lb[-self.nb:], u=pr.ub[-self.nb:])
        self.qp.solve()
        dt = time.perf_counter() - t0
        r = self.qp.results
        return r.info.status == self.px.QPSolverOutput.PROXQP_SOLVED, r.x.copy(), dt


class Piqp(IkAdapter):
    name = "piqp"
    warm = False

    def setup(self, pr):
        import piqp
        self.piqp = piqp
        self.s = piqp.DenseSolver()
        st = self.s.settings
        st.eps_abs, st.eps_rel, st.verbose, st.max_iter = self.eps, 0.0, False, 10000
        self.s.setup(np.asfortranarray(pr.P), pr.q, np.asfortranarray(pr.A), pr.b, None, None, None, pr.lb, pr.ub)
        self.first = True

    def step(self, pr):
        P, A = np.asfortranarray(pr.P), np.asfortranarray(pr.A)
        t0 = time.perf_counter()
        if self.first:
            self.first = False
        else:
            self.s.update(P=P, c=pr.q, A=A, b=pr.b, x_l=pr.lb, x_u=pr.ub)
        status = self.s.solve()
        dt = time.perf_counter() - t0
        return status == self.piqp.PIQP_SOLVED, np.array(self.s.result.x), dt


class Daqp(IkAdapter):
    name = "daqp"

    def setup(self, pr):
        import daqp
        self.daqp = daqp
        n, m = len(pr.q), pr.A.shape[0]
        self.sense = np.concatenate([np.zeros(n, dtype=np.intc), np.full(m, 5, dtype=np.intc)])  # 5: equality
        self.m = daqp.Model()
        up, lo = self._bounds(pr)
        self.m.setup(np.ascontiguousarray(pr.P), pr.q.copy(), np.ascontiguousarray(pr.A), up, lo, self.sense)
        st = self.m.settings
        st["primal_tol"] = self.eps
        st["iter_limit"] = 100000
        self.m.settings = st
        self.first = True

    @staticmethod
    def _bounds(pr):
        up = np.concatenate([np.where(np.isfinite(pr.ub), pr.ub, 1e30), pr.b])
        lo = np.concatenate([np.where(np.isfinite(pr.lb), pr.lb, -1e30), pr.b])
        return up, lo

    def step(self, pr):
        up, lo = self._bounds(pr)
        H, A = np.ascontiguousarray(pr.P), np.ascontiguousarray(pr.A)
        t0 = time.perf_counter()
        if self.first:
            self.first = False
        else:
            self.m.update(H=H, f=pr.q.copy(), A=A, bupper=up, blower=lo)
        x, fval, flag, info = self.m.solve()
        dt = time.perf_counter() - t0
        return flag == 1, np.array(x), dt


class QpOases(IkAdapter):
    name = "qpoases"

    def setup(self, pr):
        from . import _core
        n, m = len(pr.q), pr.A.shape[0]
        self.C = np.ascontiguousarray(np.hstack([np.zeros((self.nb, n - self.nb)), np.eye(self.nb)]))
        self.qp = _core.DenseQp("qpoases", n, m, self.nb, self.eps, 100000, True)
        self.first = True

    def step(self, pr):
        H, A = np.ascontiguousarray(pr.P), np.ascontiguousarray(pr.A)
        lo, up = np.ascontiguousarray(pr.lb[-self.nb:]), np.ascontiguousarray(pr.ub[-self.nb:])
        C = self.C if self.first else None
        self.first = False
        t0 = time.perf_counter()
        status, x, _ = self.qp.solve(pr.q, pr.b, C, lo, up, H, A)
        dt = time.perf_counter() - t0
        return status == "solved", x, dt


IK_SOLVERS = {"osqp": Osqp, "proxqp_dense": ProxDense, "piqp": Piqp, "daqp": Daqp, "qpoases": QpOases}


def compare(d, eps=1e-8, repeat=3, only=None, max_ticks=None, out=sys.stdout):
    from qpsolvers import Problem

    from .bench_qp import _pct
    md = os.path.join(d, "ik")
    if not os.path.isdir(md):
        return []
    ours = np.load(os.path.join(md, "ours.npz"))
    ticks = [int(t) for t in ours["ticks"]][:max_ticks]
    pos = {k: i for i, k in enumerate(int(t) for t in ours["ticks"])}  # tick -> index in ours.npz
    nb = int(ours["nb"])
    probs = [Problem.load(os.path.join(md, f"tick_{k:04d}.npz")) for k in ticks]
    active = {k: int(ours["active"][pos[k]]) > 0 for k in ticks}
    us = ours["ours_us"][[pos[k] for k in ticks]]
    uf = [u for k, u in zip(ticks, us) if not active[k]]
    uc = [u for k, u in zip(ticks, us) if active[k]]
    print(f"\nik: {len(ticks)} QPs (n = {int(ours['n'])}, {int(ours['m'])} equalities, {nb} bounds), active bounds at "
          f"ours' solution on {sum(active.values())}; ours (BoxEqQp::solve, C++, same sequence) median "
          f"{np.median(us):.1f} us (no active bound {_pct(uf, 0.5):.1f}, p99 {_pct(uf, 0.99):.1f}; active "
          f"{_pct(uc, 0.5):.1f}, p99 {_pct(uc, 0.99):.1f})", file=out)
    print("| solver | warm start | ticks free / active | median free [us] (min-max over runs) | p99 free | median "
          "active [us] (min-max) | p99 active | failed | max abs x - ours |", file=out)
    print("|---|---|---|---|---|---|---|---|---|", file=out)
    results = []
    for name, cls in IK_SOLVERS.items():
        if only and name not in only:
            continue
        meds_f, meds_c, p99f, p99c = [], [], [], []
        fails, dx = 0, 0.0
        try:
            for rep in range(repeat):
                a = cls(nb, eps)
                a.setup(probs[0])
                tf, tc = [], []
                for c, (k, pr) in enumerate(zip(ticks, probs)):
                    ok, x, dt = a.step(pr)
                    if c > 0:
                        (tc if active[k] else tf).append(1e6 * dt)
                    if rep == 0:
                        fails += not ok
                        if ok and x is not None:
                            dx = max(dx, float(np.abs(np.asarray(x) - ours["x"][pos[k]]).max()))
                meds_f.append(_pct(tf, 0.5)), meds_c.append(_pct(tc, 0.5))
                p99f.append(_pct(tf, 0.99)), p99c.append(_pct(tc, 0.99))
                print(f"compare: ik {name}: run {rep + 1}/{repeat}", file=sys.stderr)
        except Exception as e:  # a solver that refuses the problem: say so in the table
            print(f"| {name} | - | - | failed: {type(e).__name__}: {str(e)[:80]} | | | | | |", file=out)
            continue
        row = {"mode": "ik", "solver": name, "warm": cls.warm, "free_median_us": float(np.median(meds_f)),
               "free_median_range_us": [min(meds_f), max(meds_f)], "free_p99_us": float(np.median(p99f)),
               "active_median_us": float(np.median(meds_c)), "active_median_range_us": [min(meds_c), max(meds_c)],
               "active_p99_us": float(np.median(p99c)), "failed": fails, "max_x_diff": dx, "eps": eps,
               "repeat": repeat, "ticks_free": len(tf), "ticks_active": len(tc)}
        results.append(row)
        print(f"| {name} | {'yes' if cls.warm else 'no'} | {len(tf)} / {len(tc)} | {row['free_median_us']:.0f} "
              f"({min(meds_f):.0f}-{max(meds_f):.0f}) | {row['free_p99_us']:.0f} | {row['active_median_us']:.0f} "
              f"({min(meds_c):.0f}-{max(meds_c):.0f}) | {row['active_p99_us']:.0f} | {fails} | {dx:.1e} |", file=out)
    print(json.dumps({"bench": "qp_compare_ik", "eps": eps, "repeat": repeat, "ours_median_us": float(np.median(us)),
                      "results": results}), file=out)
    return results
