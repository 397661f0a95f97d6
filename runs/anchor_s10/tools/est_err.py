"""Estimator error against ground truth in a run's log.csv: est_err.py RUN_DIR [T0 T1] [--omega W]
DCM error = dcm_meas - (com_true + d/dt com_true / omega), the estimator's frame offset (base_est - base_true, per tick)
removed (session 9's convention: what remains is the velocity part); base drift = base_est - base_true minus its
value at the window's start (the odometry's position error accumulated). Anchor switches: the new anchor's true sole
height and plant contact flag at the switch tick."""
import sys, json, numpy as np
argv = sys.argv[1:]
if "--omega" in argv:
    i = argv.index("--omega"); argv = argv[:i] + argv[i + 2:]
args = argv
d = args[0]
w = 4.30
for i, a in enumerate(sys.argv):
    if a == "--omega": w = float(sys.argv[i + 1])
L = np.genfromtxt(d + "/log.csv", delimiter=",", names=True)
t = L["t"]
t0 = float(args[1]) if len(args) > 1 else t[0]
t1 = float(args[2]) if len(args) > 2 else t[-1]
def sm(x, n): return np.convolve(x, np.ones(n) / n, mode="same")
out = {"run": d, "t0": t0, "t1": t1}
m = (t >= t0) & (t <= t1)
for ax in "xy":
    xi = L[f"com_{ax}_true"] + np.gradient(sm(L[f"com_{ax}_true"], 3), t) / w
    drift = L[f"base_{ax}_est"] - L[f"base_{ax}_true"]
    e = (L[f"dcm_{ax}_meas"] - xi - drift)
    mm = m & np.isfinite(e)
    mm[:2] = False; mm[-2:] = False
    out[f"dcm_{ax}_rms_cm"] = round(float(np.sqrt(np.mean(e[mm] ** 2)) * 100), 3)
    out[f"dcm_{ax}_max_cm"] = round(float(np.abs(e[mm]).max() * 100), 3)
    dr = drift[mm] - drift[mm][0]
    out[f"base_{ax}_drift_max_cm"] = round(float(np.abs(dr).max() * 100), 3)
    out[f"base_{ax}_drift_end_cm"] = round(float(dr[-1] * 100), 3)
a = L["anchor"]
sw = np.nonzero((np.diff(a) != 0) & m[1:])[0] + 1
hz, nc = [], 0
for k in sw:
    f = "lfoot" if a[k] == 0 else "rfoot"
    hz.append(L[f"{f}_z_true"][k])
    c = L["contact_left"][k] if a[k] == 0 else L["contact_right"][k]
    nc += int(c < 0.5)
out["switches"] = len(sw)
out["switch_sole_z_max_mm"] = round(float(max(hz) * 1000), 2) if hz else None
out["switch_no_contact"] = nc
print(json.dumps(out))
