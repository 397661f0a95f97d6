"""What a load-weighted odometry would see: per phase, the anchor foot's true motion (what the one-anchor odometry
cannot see) against the load-weighted mean of the two feet's true motion (weights: the F/T normal-force shares of the
previous tick, from the DBG lines), summed |.| and signed, in DS and SS."""
import sys, numpy as np
r, err = sys.argv[1], sys.argv[2]
L = np.genfromtxt(r + "/log.csv", delimiter=",", names=True); t = L["t"]
D = {}
for line in open(err):
    if line.startswith("DBG"):
        p = line.split(); D[round(float(p[1]), 3)] = (float(p[2]), float(p[3]))
fL = np.array([D.get(round(x, 3), (np.nan, np.nan))[0] for x in t]); fR = np.array([D.get(round(x, 3), (np.nan, np.nan))[1] for x in t])
# forces in DBG at tick t are the previous tick's estimate: use them as weights for the motion t-1 -> t
tot = fL + fR; wL = np.where(tot > 5, fL / np.where(tot > 0, tot, 1), np.nan)
for ax in "xy":
    xl, xr = L[f"lfoot_{ax}_true"], L[f"rfoot_{ax}_true"]
    dl, dr = np.diff(xl), np.diff(xr)
    a = L["anchor"][1:]
    da = np.where(a == 0, dl, dr)
    dw = wL[1:] * dl + (1 - wL[1:]) * dr
    ph = L["phase"][1:]
    walking = L["walking"][1:] > 0.5
    for name, m in [("DS", (ph == 0) & walking), ("SS", (ph != 0) & walking)]:
        m = m & np.isfinite(dw)
        print(f"{r} {ax} {name}: anchor foot motion sum {da[m].sum()*100:+.2f} cm, |.| {np.abs(da[m]).sum()*100:.2f}; "
              f"load-weighted sum {dw[m].sum()*100:+.2f} cm, |.| {np.abs(dw[m]).sum()*100:.2f}")
