# usage: sr.py OUTDIR arch impulse seed [overrides...]  (the long test's run: NO_HIP + predict_ticks=0)
import json, os, sys, numpy as np
from dcmwalk import _core, pushes
out, arch, imp, seed = sys.argv[1], sys.argv[2], float(sys.argv[3]), int(sys.argv[4])
ov = ["wholebody.angular_momentum_dcm_gain=0", "wholebody.predict_ticks=0"] + sys.argv[5:]
cell, = pushes.make_cells([arch], ["standing"], ["backward"], overrides=ov, scratch=out + "/plan")
o = pushes.run_overrides(cell, imp / pushes.PUSH_DURATION_S, seed)
os.makedirs(out + "/run", exist_ok=True)
s = json.loads(_core.walk_json(cell["files"], o, out + "/run", None, cell["defaults"]))
d = np.genfromtxt(out + "/run/log.csv", delimiter=",", names=True)
pe = pushes.STAND_PUSH_S + pushes.PUSH_DURATION_S
w = (d["t"] > pe + 2.5) & (d["t"] < pe + 3.5)
zmax = max(np.abs(d[f + "_z_true"][w]).max() for f in ("lfoot", "rfoot")) if w.any() else float("nan")
pmax = max(np.abs(d[f + "_pitch_true_deg"][w]).max() for f in ("lfoot", "rfoot")) if w.any() else float("nan")
ok = (not s["fell"]) and s["recovery_steps"] == 1
if w.any():
    v = np.convolve(np.gradient(d["com_x_true"], d["t"]), np.ones(3) / 3, mode="same")
    ok = ok and np.abs(v[w] / 4.30).max() < 0.02
    gap = np.abs(d["lfoot_x_true"][w] - d["rfoot_x_true"][w]); ok = ok and bool(np.all((gap > 0.1) & (gap < 0.3)))
    ok = ok and abs(d["lfoot_x_true"][-1] - d["rfoot_x_true"][-1]) < 0.05
flat = (not s["fell"]) and zmax < 0.002 and pmax < 2.0
# max stance-foot heel pitch in the 0.6 s after the push
ww = (d["t"] > pe) & (d["t"] < pe + 0.8)
hp = max(np.abs(d[f + "_pitch_true_deg"][ww]).max() for f in ("lfoot", "rfoot"))
print("RESULT", arch, imp, seed, "fell", s["fell"], "rec", s["recovery_steps"], "zmax %.4f pmax %.2f flat %d test %d pitch08 %.1f" % (zmax, pmax, flat, flat and ok, hp))
