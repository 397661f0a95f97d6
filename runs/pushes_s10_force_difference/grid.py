"""Survived/fell grid of one pushes cell over forces and seeds, for config variants (dcmwalk.pushes' cell, runs)."""
import sys, os, json, argparse, itertools, time
from multiprocessing import Pool
from dcmwalk import pushes

def job(a):
    cell, force, seed, scratch = a
    os.makedirs(scratch, exist_ok=True)
    return pushes.run_once(cell, force, seed, scratch)

if __name__ == "__main__":
    ap = argparse.ArgumentParser()
    ap.add_argument("--arch", required=True); ap.add_argument("--phase", default="double_support")
    ap.add_argument("--direction", default="left"); ap.add_argument("--forces", required=True)
    ap.add_argument("--seeds", type=int, default=4); ap.add_argument("--jobs", type=int, default=1)
    ap.add_argument("--variant", action="append", default=[], help="name:k=v,k=v")
    ap.add_argument("--out", required=True)
    a = ap.parse_args()
    forces = [float(f) for f in a.forces.split(",")]
    variants = [("off", [])] + [(v.split(":")[0], v.split(":", 1)[1].split(",") if ":" in v else []) for v in a.variant]
    tasks = []; cells = {}
    for name, ov in variants:
        c = pushes.make_cells([a.arch], [a.phase], [a.direction], overrides=ov, scratch=f"/tmp/dcmwalk-grid-scratch/plan_{os.getpid()}")[0]
        cells[name] = c
        for f in forces:
            for s in range(a.seeds):
                tasks.append((name, (c, f, s, f"/tmp/dcmwalk-grid-scratch/w{os.getpid()}_{len(tasks)%8}")))
    t0 = time.time()
    with Pool(a.jobs) as p:
        rows = p.map(job, [t[1] for t in tasks], chunksize=1)
    res = {}
    for (name, _), r in zip(tasks, rows):
        r["variant"] = name
        res.setdefault(name, {}).setdefault(r["force_N"], []).append("S" if r["survived"] else "f")
    os.makedirs(os.path.dirname(a.out) or ".", exist_ok=True)
    json.dump(rows, open(a.out, "w"), indent=0, default=str)
    print(f"{a.arch} {a.phase} {a.direction} seeds 0-{a.seeds-1}, cpu {sum(r['cpu_s'] for r in rows):.0f} s, wall {time.time()-t0:.0f} s")
    print("N s:      " + " ".join(f"{f*0.2:5.1f}" for f in forces))
    for name, _ in variants:
        print(f"{name:10s}" + " ".join(f"{''.join(res[name][round(f,4)]):>5s}" for f in forces))
