# usage: sr.py OUTDIR arch impulse seed [overrides...]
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
flat = (not s["fell"]) and zmax < 0.002 and pmax < 2.0
print("RESULT", arch, imp, seed, "fell", s["fell"], "rec", s["recovery_steps"], "zmax %.4f pmax %.2f flat %d" % (zmax, pmax, flat))
