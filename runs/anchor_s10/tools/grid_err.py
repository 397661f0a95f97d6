"""grid_err.py A_DIR B_DIR T0 T1: per matched run the estimator's DCM error (y, x) RMS/max in [T0, T1] (truncated at
the fall time - 0.1 s), est_err's convention; totals."""
import sys, os, glob, json, subprocess, numpy as np
A, B, t0, t1 = sys.argv[1], sys.argv[2], float(sys.argv[3]), float(sys.argv[4])
rows = []
for da in sorted(glob.glob(A + "/*/")):
    db = os.path.join(B, os.path.basename(da.rstrip("/")))
    if not os.path.exists(db + "/log.csv"): continue
    vals = []
    for d in (da, db):
        s = json.load(open(d + "/summary.json")); te = t1
        if s["fell"]: te = min(t1, s["fall_time_s"] - 0.1)
        o = json.loads(subprocess.run([sys.executable, "runs/anchor_s10/tools/est_err.py", d, str(t0), str(te)], capture_output=True, text=True).stdout)
        vals.append((o["dcm_y_rms_cm"], o["dcm_y_max_cm"], o["dcm_x_rms_cm"], s["fell"]))
    rows.append((os.path.basename(da.rstrip("/")), vals))
for n, (a, b) in rows:
    print(f"{n}: y rms {a[0]:.2f} -> {b[0]:.2f}, y max {a[1]:.1f} -> {b[1]:.1f}, x rms {a[2]:.2f} -> {b[2]:.2f}, fell {a[3]} -> {b[3]}")
a = np.array([r[1][0][:3] for r in rows]); b = np.array([r[1][1][:3] for r in rows])
print(f"mean over {len(rows)} runs: y rms {a[:,0].mean():.2f} -> {b[:,0].mean():.2f} cm, y max {a[:,1].mean():.1f} -> {b[:,1].mean():.1f} cm, x rms {a[:,2].mean():.2f} -> {b[:,2].mean():.2f} cm")
m = np.array([not r[1][0][3] and not r[1][1][3] for r in rows])
if m.any():
    print(f"both survived ({m.sum()} runs): y rms {a[m,0].mean():.2f} -> {b[m,0].mean():.2f} cm, y max {a[m,1].mean():.1f} -> {b[m,1].mean():.1f} cm, x rms {a[m,2].mean():.2f} -> {b[m,2].mean():.2f} cm")
