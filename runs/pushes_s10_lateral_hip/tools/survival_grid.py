"""grid.py ARCH PHASE DIRECTION IMPULSES(comma) SEEDS VARIANT=override;override ... : survival matrix"""
import json, os, sys, tempfile
from dcmwalk import _core, cli, pushes
arch, phase, direction = sys.argv[1], sys.argv[2], sys.argv[3]
imps = [float(x) for x in sys.argv[4].split(",")]; seeds = range(int(sys.argv[5]))
variants = [(v.split("=", 1)[0], [o for o in v.split("=", 1)[1].split(";") if o]) for v in sys.argv[6:]]
defaults = cli._command_defaults(); dcm, wb = arch.split("+")
for name, extra in variants:
    base = [f"dcm_controller.type={dcm}", f"wholebody.mode={wb}"] + extra
    with tempfile.TemporaryDirectory() as d:
        sched = pushes.walking_schedule([], base, defaults, d)[phase]
        cell = {"schedule": sched, "direction": direction, "phase": phase, "base_overrides": base}
        row = []
        for imp in imps:
            r = ""
            for seed in seeds:
                s = json.loads(_core.walk_json([], pushes.run_overrides(cell, imp / 0.2, seed), d, None, defaults))
                r += "." if s.get("fell") or s.get("failed") else "S"
            row.append(r)
    n = sum(c == "S" for r in row for c in r)
    print(f"{arch} {phase} {direction} {name:14s} " + " ".join(f"{i:.1f}:{r}" for i, r in zip(imps, row)) + f"  survived {n}/{len(imps)*len(seeds)}", flush=True)
