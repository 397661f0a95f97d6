"""cmp.py DIR_A DIR_B ...: err.py's numbers per variant over the runs the variants share by name: mean of the
lateral DCM error RMS and max [cm] (relative to the anchor sole, push to +1.6 s), ticks above 3 cm, base roll error RMS
[deg]; over all runs and over the runs that survive in every variant."""
import sys, json, subprocess, os, glob
here = os.path.dirname(os.path.abspath(__file__))
V = {}
for d in sys.argv[1:]:
    runs = sorted(glob.glob(d + "/*/log.csv"))
    out = subprocess.run([sys.executable, here + "/err.py"] + [os.path.dirname(r) for r in runs], capture_output=True, text=True).stdout
    V[d] = {json.loads(l)["run"]: json.loads(l) for l in out.splitlines()}
names = sorted(set.intersection(*[set(v) for v in V.values()]))
archs = sorted(set(n.split("_")[0] for n in names))
for a in archs:
    nn = [n for n in names if n.startswith(a + "_")]
    both = [n for n in nn if all(not V[d][n]["fell"] for d in V)]
    for d in V:
        def mean(key, sel): return sum(V[d][n][key] for n in sel) / max(1, len(sel))
        surv = sum(not V[d][n]["fell"] for n in nn)
        print(f"{a:14s} {os.path.basename(d):10s} survived {surv:2d}/{len(nn)} | all: rms {mean('meas_y_rms', nn):5.2f} max {mean('meas_y_max', nn):5.1f} big {sum(V[d][n]['big_ticks'] for n in nn):4d} roll {mean('roll_err_rms_deg', nn):4.2f}"
              f" | {len(both)} surviving in all: rms {mean('meas_y_rms', both):5.2f} max {mean('meas_y_max', both):5.1f} big {sum(V[d][n]['big_ticks'] for n in both):4d} roll {mean('roll_err_rms_deg', both):4.2f} x rms {mean('meas_x_rms', both):5.2f}")
