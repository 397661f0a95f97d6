#!/usr/bin/env python3
"""Survived/fell grid of one pushes cell over impulses and seeds (the pushes protocol's runs, `dcmwalk pushes`'s own
run_once). usage: PYTHONPATH=PKG grid.py ARCH PHASE DIR "J1 J2 ..." SEEDS [KEY=VALUE ...]  (J in N s, 0.2 s push)"""
import os, sys, tempfile
from dcmwalk import pushes

arch, phase, d, imps, seeds = sys.argv[1:6]
sets = sys.argv[6:]
cell = pushes.make_cells([arch], [phase], [d], overrides=sets)[0]
scratch = tempfile.mkdtemp(prefix="hcop-grid-")
tot = 0
line = []
for J in [float(x) for x in imps.split()]:
    ok = [pushes.run_once(cell, J / pushes.PUSH_DURATION_S, s, os.path.join(scratch, f"{J}_{s}"))["survived"]
          for s in range(int(seeds))]
    tot += sum(ok)
    line.append(f"{J:g}:{''.join('o' if x else 'x' for x in ok)}")
print(f"{arch} {phase} {d} {' '.join(sets)}: survived {tot}/{len(line) * int(seeds)}  " + " ".join(line), flush=True)
