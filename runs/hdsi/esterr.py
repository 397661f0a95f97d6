import sys, json, subprocess, numpy as np, pandas as pd
from dcmwalk import pushes
variants = {"off": [], "gate": ["wholebody.predict_ticks=1", "wholebody.predict_phases=walking_double_support"],
            "edge": ["estimation.tilt_correction_edge=true"],
            "gate+edge": ["wholebody.predict_ticks=1", "wholebody.predict_phases=walking_double_support", "estimation.tilt_correction_edge=true"]}
phase, d, J = sys.argv[1], sys.argv[2], float(sys.argv[3])
for name, sets in variants.items():
    cell = pushes.make_cells(["instantaneous+velocity"], [phase], [d], overrides=sets)[0]
    rows = []
    for s in range(4):
        out = f"/tmp/hdsi/est/{phase}_{d}_{J}_{name}_{s}"
        r = pushes.run_once(cell, J / pushes.PUSH_DURATION_S, s, out)
        a = pd.read_csv(out + "/log.csv")
        xi = a.com_y_true + np.gradient(a.com_y_true.values, a.t.values) / 4.30
        xi_s = pd.Series(xi).rolling(3, center=True).mean()
        m = (a.t >= r["push_time_s"]) & (a.t <= r["push_time_s"] + 1.0)
        err = (a.dcm_y_meas - xi_s)[m].abs()
        tilt = (a.base_tilt_est_deg - a.base_tilt_true_deg)[m].abs()
        rows.append(f"s{s} {'o' if r['survived'] else 'x'} dcm_err_max {100*err.max():.1f} cm rms {100*np.sqrt((err**2).mean()):.1f} tilt_err_max {tilt.max():.1f} deg")
    print(name, "|", "; ".join(rows), flush=True)
