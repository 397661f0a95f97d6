"""Estimator DCM error (estimate - truth, y) against what leg odometry cannot see: the anchor foot's own true
velocity (y) / omega, over a window."""
import sys, numpy as np
d = sys.argv[1]; t0, t1 = float(sys.argv[2]), float(sys.argv[3])
L = np.genfromtxt(d + "/log.csv", delimiter=",", names=True); t = L["t"]; w = 4.30
def sm(x, n): return np.convolve(x, np.ones(n) / n, mode="same")
xi = L["com_y_true"] + np.gradient(sm(L["com_y_true"], 3), t) / w
err = L["dcm_y_meas"] - xi
# estimator frame offset: the estimate's base minus the true base, removes the drift of the frame (position part)
drift = L["base_y_est"] - L["base_y_true"]
vl = np.gradient(sm(L["lfoot_y_true"], 3), t); vr = np.gradient(sm(L["rfoot_y_true"], 3), t)
va = np.where(L["anchor"] == 0, vl, vr)
m = (t >= t0) & (t <= t1) & np.isfinite(err)
e = err[m] - drift[m]; p = -va[m] / w
print(f"{d}: window {t0}-{t1}: |DCM err - frame drift| max {np.abs(e).max()*100:.1f} cm, rms {np.sqrt(np.mean(e**2))*100:.1f} cm; "
      f"-v_anchor/omega rms {np.sqrt(np.mean(p**2))*100:.1f} cm; residual e - (-v_anchor/omega) rms {np.sqrt(np.mean((e-p)**2))*100:.1f} cm;"
      f" corr {np.corrcoef(e, p)[0,1]:.2f}; anchor foot true speed max {np.abs(va[m]).max():.2f} m/s")
