"""compare.py ROOT_A ROOT_B: est_err per plain walk (A -> B), and log.csv byte-identity."""
import sys, os, json, subprocess, hashlib, glob
A, B = sys.argv[1], sys.argv[2]
keys = ["dcm_x_rms_cm", "dcm_y_rms_cm", "dcm_y_max_cm", "base_x_drift_max_cm", "base_y_drift_max_cm", "switch_no_contact", "switches"]
def ee(d):
    if not os.path.exists(d + "/log.csv"): return None
    o = subprocess.run([sys.executable, "runs/anchor_s10/tools/est_err.py", d] + (["--omega", os.environ["OMEGA"]] if "OMEGA" in os.environ else []), capture_output=True, text=True).stdout
    return json.loads(o)
def md5(p): return hashlib.md5(open(p, "rb").read()).hexdigest() if os.path.exists(p) else None
print("run | same log | fell A/B | " + " | ".join(keys))
for da in sorted(glob.glob(A + "/*/*/")):
    rel = os.path.relpath(da, A); db = os.path.join(B, rel)
    same = md5(da + "/log.csv") == md5(db + "/log.csv")
    fa = json.load(open(da + "/summary.json"))["fell"] if os.path.exists(da + "/summary.json") else None
    fb = json.load(open(db + "/summary.json"))["fell"] if os.path.exists(db + "/summary.json") else None
    if same:
        print(f"{rel} | same | {fa}/{fb}"); continue
    a, b = ee(da), ee(db)
    if a is None or b is None: print(rel, "missing"); continue
    print(f"{rel} | DIFF | {fa}/{fb} | " + " | ".join(f"{a[k]} -> {b[k]}" for k in keys))
