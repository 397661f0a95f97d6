import sys, csv, numpy as np
for d in sys.argv[1:]:
    r = list(csv.DictReader(open(d + "/log.csv")))
    t = np.array([float(x["t"]) for x in r])
    out = []
    for c in ("zmp_x_true", "zmp_y_true"):
        v = np.array([float(x[c]) for x in r])
        m = (t > 1.0) & np.isfinite(v)
        out.append(f"{c} p2p {100*(v[m].max()-v[m].min()):.2f} cm std {100*v[m].std():.2f}")
    print(d, f"T={t[-1]:.2f}", *out)
