"""Window RMS of what leg odometry cannot see, y: the anchor foot's true velocity / omega (one anchor, as run) against
the load-weighted mean of both feet's true velocities / omega (weights: F/T normal-force shares, DBG lines), and against
the plant's contact-flag-following choice (the foot in contact; both: the anchor as run)."""
import sys, numpy as np
r, err, t0, t1 = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4]); w = 4.3
def sm(x, n): return np.convolve(x, np.ones(n) / n, mode="same")
L = np.genfromtxt(r + "/log.csv", delimiter=",", names=True); t = L["t"]
D = {}
for line in open(err):
    if line.startswith("DBG"):
        p = line.split(); D[round(float(p[1]), 3)] = (float(p[2]), float(p[3]))
fL = np.array([D.get(round(x, 3), (np.nan, np.nan))[0] for x in t]); fR = np.array([D.get(round(x, 3), (np.nan, np.nan))[1] for x in t])
tot = fL + fR; wL = np.where(tot > 5, fL / np.where(tot > 0, tot, 1), 0.5)
m = (t >= t0) & (t <= t1)
for ax in "xy":
    vl = np.gradient(sm(L[f"lfoot_{ax}_true"], 3), t); vr = np.gradient(sm(L[f"rfoot_{ax}_true"], 3), t)
    va = np.where(L["anchor"] == 0, vl, vr)
    vw = wL * vl + (1 - wL) * vr
    cl, cr = L["contact_left"] > 0.5, L["contact_right"] > 0.5
    vc = np.where(cl & ~cr, vl, np.where(cr & ~cl, vr, va))
    rms = lambda v: np.sqrt(np.mean(v[m] ** 2)) / w * 100
    print(f"{r} {ax} {t0}-{t1}: anchor {rms(va):.2f} cm, load-weighted {rms(vw):.2f} cm, contact-flag {rms(vc):.2f} cm (RMS of v/omega)")
