"""Estimate's lateral DCM error in ground truth, relative to the feet: err.py RUN [RUN...] [--t0 5.02] [--dt 1.6]
e = (dcm_y_meas - anchor sole's estimated y) - (true DCM y - anchor sole's true y) [cm], true DCM = com_y_true + its
derivative / omega (omega 4.30); the window: the push start t0 to t0 + dt, cut 0.1 s before a fall. Also for
dcm_*_edge (the edge-aware tilt correction's DCM, same anchor), the base roll error (needs the diagnostic columns,
else omitted), and the share of |e| > 3 cm ticks with the anchor foot out of contact in the plant."""
import sys, json, numpy as np
w = 4.30
args = [a for a in sys.argv[1:]]
t0, dt = 5.02, 1.6
if "--t0" in args: i = args.index("--t0"); t0 = float(args[i + 1]); del args[i:i + 2]
if "--dt" in args: i = args.index("--dt"); dt = float(args[i + 1]); del args[i:i + 2]
def sm(x, n): return np.convolve(x, np.ones(n) / n, mode="same")
for d in args:
    L = np.genfromtxt(d + "/log.csv", delimiter=",", names=True); t = L["t"]
    S = json.load(open(d + "/summary.json"))
    tf = S.get("fall_time_s") or 1e9
    m = (t >= t0) & (t <= min(t0 + dt, tf - 0.1))
    m[:3] = False; m[-3:] = False  # the log's first and last ticks: the true DCM's derivative is one-sided there
    o = {"run": d.rstrip("/").split("/")[-1], "fell": bool(S.get("fell"))}
    A = L["anchor"]
    for ax in "xy":
        xi = L[f"com_{ax}_true"] + np.gradient(sm(L[f"com_{ax}_true"], 3), t) / w
        fe = np.where(A == 0, L[f"lfoot_{ax}_meas"], L[f"rfoot_{ax}_meas"])
        ft = np.where(A == 0, L[f"lfoot_{ax}_true"], L[f"rfoot_{ax}_true"])
        for src in ("meas", "edge"):
            e = (L[f"dcm_{ax}_{src}"] - fe) - (xi - ft)
            o[f"{src}_{ax}_rms"] = round(float(np.sqrt(np.mean(e[m] ** 2)) * 100), 2)
            o[f"{src}_{ax}_max"] = round(float(np.abs(e[m]).max() * 100), 2)
            if ax == "y" and src == "meas":
                big = m & (np.abs(e) > 0.03)
                cA = np.where(A == 0, L["contact_left"], L["contact_right"])
                o["big_ticks"] = int(big.sum()); o["big_anchor_off"] = int((big & (cA < 0.5)).sum())
                if "fz_L" in L.dtype.names:  # the estimate's F/T: the anchor reads < 5 N, the other foot > 50 N
                    fA = np.where(A == 0, L["fz_L"], L["fz_R"]); fO = np.where(A == 0, L["fz_R"], L["fz_L"])
                    o["big_anchor_unloaded_ft"] = int((big & (fA < 5) & (fO > 50)).sum())
                    o["anchor_unloaded_ft_ticks"] = int((m & (fA < 5) & (fO > 50)).sum())
    if "base_roll_est_deg" in L.dtype.names:
        r = L["base_roll_est_deg"] - L["base_roll_true_deg"]
        o["roll_err_rms_deg"] = round(float(np.sqrt(np.mean(r[m] ** 2))), 2)
        o["roll_err_max_deg"] = round(float(np.abs(r[m]).max()), 2)
    print(json.dumps(o))
