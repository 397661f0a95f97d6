import json, glob, collections
print("| architecture | direction | off: limit (all 4 seeds, every force below) / runs survived | on: same |")
print("|---|---|---|---|")
for A in ["mpc+position", "mpc+velocity", "instantaneous+position", "instantaneous+velocity"]:
    for D in ["left", "right", "forward", "backward"]:
        try: rows = json.load(open(f"grids/ds_{A}_{D}.json"))
        except FileNotFoundError: continue
        out = []
        for v in ["off", "on"]:
            g = collections.defaultdict(list)
            for r in rows:
                if r["variant"] == v: g[r["impulse_Ns"]].append(r["survived"])
            lim = None
            for imp in sorted(g):
                if all(g[imp]): lim = imp
                else: break
            n = sum(sum(x) for x in g.values()); tot = sum(len(x) for x in g.values())
            out.append(f"{lim} / {n} of {tot}")
        print(f"| {A} | {D} | {out[0]} | {out[1]} |")
