import sys, re
for f in sys.argv[1:]:
    rows = []
    for line in open(f):
        if not line.startswith("TIMING"): continue
        d = dict(re.findall(r"(\w+)=(\S+)", line))
        rows.append((float(d["t"]), float(d["tp"]), float(d["lo"]), float(d["din"]), float(d["sh"]), int(d["delay"])))
    last = [r for r in rows if r[2] - r[1] < 0.0105]
    allw = rows
    dl = sum(r[5] for r in rows)
    print(f"{f.split('/')[-1]:34s} n_lo={len(last):3d} delays={dl} din last min {min(r[3] for r in last)*100:.2f} cm | window min {min(r[3] for r in allw)*100:.2f} | share last min {min(r[4] for r in last):.2f} p5 {sorted(r[4] for r in last)[len(last)//20]:.2f} | window min {min(r[4] for r in allw):.2f} p5 {sorted(r[4] for r in allw)[len(allw)//20]:.2f}")
