# survived/fell grid on one cell: sgrid.py ARCH TAG "imps" nseeds [overrides k=v ...]
import sys, json
from dcmwalk import pushes
arch, tag, imps, ns = sys.argv[1], sys.argv[2], [float(x) for x in sys.argv[3].split()], int(sys.argv[4])
import os; PH=os.environ.get("PH","double_support"); DIR=os.environ.get("DIR","left")
extra = sys.argv[5:]
cells = pushes.make_cells([arch], [PH], [DIR], overrides=extra)
c = cells[0]
res = {}
import tempfile
scr = tempfile.mkdtemp(prefix="hds_")
line = []
tot = 0
for i in imps:
    ss = []
    for s in range(ns):
        r = pushes.run_once(c, i / 0.2, s, scr)
        ss.append('S' if r['survived'] else 'f')
        tot += r['survived']
    line.append(f"{i}:{''.join(ss)}")
print(arch, tag, ' '.join(line), f"survived {tot}/{len(imps)*ns}", flush=True)
import shutil; shutil.rmtree(scr, ignore_errors=True)
