import sys
from dcmwalk import pushes
arch, phase, d, force, seed = sys.argv[1], sys.argv[2], sys.argv[3], float(sys.argv[4]), int(sys.argv[5])
extra = sys.argv[6:]
cells = pushes.make_cells([arch], [phase], [d], overrides=extra, scratch="/tmp/hdsm/plan_scratch")
print(" ".join("--set " + o for o in pushes.run_overrides(cells[0], force, seed)))
