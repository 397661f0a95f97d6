"""plain_cmp.py OFF ON [ON2...]: the plain walks of plain.sh side by side: fell, log.csv identical to OFF's, ground
truth from summary.json (DCM error max, DCM error in the true stance frame max, final drift) [cm], the estimate's
lateral / forward DCM error relative to the anchor sole RMS / max over the walk [cm] (err.py), ticks where the
odometry held the other foot (diagnostic column odometry_foot, when present)."""
import sys, os, json, glob, hashlib, subprocess, numpy as np
here = os.path.dirname(os.path.abspath(__file__))
roots = sys.argv[1:]
def md5(p): return hashlib.md5(open(p, "rb").read()).hexdigest() if os.path.exists(p) else None
def err(d):
    o = subprocess.run([sys.executable, here + "/err.py", d, "--t0", "0", "--dt", "1000"], capture_output=True, text=True).stdout
    return json.loads(o) if o else None
for da in sorted(glob.glob(roots[0] + "/*/summary.json")):
    run = os.path.basename(os.path.dirname(da))
    row = [run]
    for r in roots:
        d = os.path.join(r, run)
        if not os.path.exists(d + "/summary.json"): row.append("missing"); continue
        S = json.load(open(d + "/summary.json"))
        same = r != roots[0] and md5(d + "/log.csv") == md5(os.path.join(roots[0], run, "log.csv"))
        e = err(d)
        L = np.genfromtxt(d + "/log.csv", delimiter=",", names=True, usecols=None) if False else None
        held = ""
        hdr = open(d + "/log.csv").readline().strip().split(",")
        if "odometry_foot" in hdr:
            a = np.loadtxt(d + "/log.csv", delimiter=",", skiprows=1, usecols=(hdr.index("anchor"), hdr.index("odometry_foot")))
            held = f" held {int((a[:, 0] != a[:, 1]).sum())}"
        row.append(("FELL " if S["fell"] else "") + ("same" if same else
                   f"gt {S['dcm_error_true_max_m']*100:.2f}/{S['dcm_error_stance_true_max_m']*100:.2f}/{S['drift_true_m']*100:.2f}"
                   f" est y {e['meas_y_rms']:.2f}/{e['meas_y_max']:.2f} x {e['meas_x_rms']:.2f}/{e['meas_x_max']:.2f}") + held)
    print(" | ".join(row))
