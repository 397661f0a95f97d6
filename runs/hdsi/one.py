#!/usr/bin/env python3
"""usage: one.py ARCH PHASE DIR J SEED OUTDIR [KEY=VALUE ...]"""
import sys, json
from dcmwalk import pushes
arch, phase, d, J, seed, out = sys.argv[1:7]
cell = pushes.make_cells([arch], [phase], [d], overrides=sys.argv[7:])[0]
r = pushes.run_once(cell, float(J) / pushes.PUSH_DURATION_S, int(seed), out)
print(json.dumps({k: r[k] for k in ('impulse_Ns','seed','survived','fall_time_s','step_adjustments','liftoff_delays')}))
