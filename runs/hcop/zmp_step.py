#!/usr/bin/env python3
"""The desired-ZMP -> true-CoP path, measured in ticks (session 11, helper hcop; docs/pushes.md "Session 11: the
path from the desired ZMP to the true CoP").

Needs a build with runs/hcop/diagnostic_hooks.patch (env DCMWALK_ZMPSTEP="t0 dur dx dy": the ZMP-CoM controller's
desired ZMP r_ref (eq. 13's input) gets (dx, dy) for run times [t0, t0 + dur); DCMWALK_REALISM_OFF="delay,noise,
bias,mass,friction": those nominal ingredients off). Each case runs the pushes protocol's walk with no push twice,
without and with the step, same seed, and takes the difference of the logged signals (ground truth *_true):
the step response of the true contact CoP to the desired ZMP, with the DCM layer's own reaction (zmp_des) shown.

usage: zmp_step.py OUTDIR [--arch A ...] [--phase ds|ss ...] [--profile P ...] [--step M] [--dur S] [--seed N]
                      [--set KEY=VALUE ...] [--trace]
"""
import argparse, csv, json, os, subprocess, sys

PY = "/work/main/.venv/bin/python"
PHASES = {"ds": (5.44, +1.0), "ss": (5.02, -1.0)}  # the pushes cells' push time; outward: DS left +y, SS right -y
ARCH = {"mp": ("mpc", "position"), "mv": ("mpc", "velocity"), "ip": ("instantaneous", "position"),
        "iv": ("instantaneous", "velocity")}


def run(out, arch, profile, seed, env_step, pkg, extra=()):
    dcm, wb = ARCH[arch]
    if os.path.exists(os.path.join(out, "log.csv")):
        return
    env = dict(os.environ, PYTHONPATH=pkg)
    env.pop("DCMWALK_ZMPSTEP", None)
    env.pop("DCMWALK_REALISM_OFF", None)
    prof = profile
    if profile.startswith("nominal-"):  # nominal with one or more ingredients off
        env["DCMWALK_REALISM_OFF"] = profile[len("nominal-"):]
        prof = "nominal"
    if env_step:
        env["DCMWALK_ZMPSTEP"] = env_step
    sets = [f"dcm_controller.type={dcm}", f"wholebody.mode={wb}", "scenario.log_joints=false",
            "scenario.mode=velocity", "scenario.speed=0.2", "scenario.distance=0", "scenario.duration=6.5",
            "scenario.stand_before=1.0", "scenario.stand_after=0", f"scenario.seed={seed}", f"sim.profile={prof}"] + list(extra)
    cmd = [PY, "-c", "import sys; from dcmwalk.cli import main; sys.exit(main())", "walk", "--out", out,
           "--no-figures", "--quiet"] + sum([["--set", s] for s in sets], [])
    subprocess.run(cmd, env=env, check=False, stdout=subprocess.DEVNULL, stderr=subprocess.DEVNULL)


def load(path):
    with open(path) as f:
        r = csv.DictReader(f)
        rows = list(r)
    return rows


def col(rows, name):
    return [float(x[name]) for x in rows]


def analyse(base, step, t0, dur, amp, sgn, axis="y"):
    """The difference step - base of the true CoP (2-tick mean as in session 9, and raw), zmp_des, com_cmd,
    com_true, per tick from t0 - 0.02 for dur + 0.2 s."""
    t = col(base, "t")
    i0 = min(range(len(t)), key=lambda i: abs(t[i] - t0))
    n = int(round((dur + 0.2) / 0.01))
    sig = {}
    for name in ("zmp_%s_true" % axis, "zmp_%s_des" % axis, "zmp_%s_meas" % axis, "com_%s_cmd" % axis,
                 "com_%s_true" % axis):
        a, b = col(base, name), col(step, name)
        sig[name] = [sgn * (b[i] - a[i]) for i in range(i0 - 2, min(i0 + n, len(a), len(b)))]
    k = [round(t[i] - t0, 3) for i in range(i0 - 2, i0 - 2 + len(sig["zmp_%s_true" % axis]))]
    cop = sig["zmp_%s_true" % axis]
    # metrics over the step window [t0, t0 + dur): in ticks from the first stepped tick (tick 0)
    w = [c for kk, c in zip(k, cop) if 0 <= kk < dur - 1e-9]
    first = next((i for i, c in enumerate(w) if c >= 0.1 * amp), None)
    r90 = next((i for i, c in enumerate(w) if c >= 0.9 * amp), None)
    last5 = w[-5:]
    res = {"delay_ticks_10pct": first, "rise_ticks_90pct": r90, "peak_cm": 100 * max(w),
           "final_cm_mean_last5": 100 * sum(last5) / len(last5), "mean_cm_window": 100 * sum(w) / len(w),
           "mean_cm_first5": 100 * sum(w[:5]) / 5, "des_mean_cm": 100 * sum(
               c for kk, c in zip(k, sig["zmp_%s_des" % axis]) if 0 <= kk < dur - 1e-9) / len(w)}
    return res, k, sig


def main():
    ap = argparse.ArgumentParser()
    ap.add_argument("out")
    ap.add_argument("--arch", action="append")
    ap.add_argument("--phase", action="append")
    ap.add_argument("--profile", action="append")
    ap.add_argument("--step", type=float, default=0.025)
    ap.add_argument("--dur", type=float, default=0.15)
    ap.add_argument("--seed", type=int, default=0)
    ap.add_argument("--pkg", default="/tmp/hcoppkg")
    ap.add_argument("--trace", action="store_true", help="print the per-tick differences")
    ap.add_argument("--set", action="append", default=[], help="a config override for both runs (KEY=VALUE)")
    a = ap.parse_args()
    res_all = []
    for arch in a.arch or list(ARCH):
        for ph in a.phase or list(PHASES):
            t0, sgn = PHASES[ph]
            for prof in a.profile or ["ideal", "nominal"]:
                d = os.path.join(a.out, f"{arch}_{ph}_{prof}_s{a.seed}")
                run(os.path.join(d, "base"), arch, prof, a.seed, None, a.pkg, a.set)
                run(os.path.join(d, "step"), arch, prof, a.seed, f"{t0} {a.dur} 0 {sgn * a.step}", a.pkg, a.set)
                try:
                    b, s = load(os.path.join(d, "base", "log.csv")), load(os.path.join(d, "step", "log.csv"))
                except FileNotFoundError:
                    print(arch, ph, prof, "no log", flush=True)
                    continue
                res, k, sig = analyse(b, s, t0, a.dur, a.step, sgn)
                res.update(arch=arch, phase=ph, profile=prof, seed=a.seed)
                res_all.append(res)
                print(json.dumps(res), flush=True)
                if a.trace:
                    print("  t-t0  " + "  ".join(f"{n:>12s}" for n in sig))
                    for i, kk in enumerate(k):
                        print(f"  {kk:+.2f} " + "  ".join(f"{100 * sig[n][i]:12.2f}" for n in sig))
    with open(os.path.join(a.out, f"summary_s{a.seed}.json"), "a") as f:
        for r in res_all:
            f.write(json.dumps(r) + "\n")


if __name__ == "__main__":
    main()
