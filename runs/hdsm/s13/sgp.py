# survived/fell grid on any cell: sgp.py ARCH PHASE DIR TAG "imps" "seeds" [overrides k=v ...]
import sys, tempfile, shutil
from dcmwalk import pushes
arch, ph, dr, tag, imps, seeds = sys.argv[1], sys.argv[2], sys.argv[3], sys.argv[4], [float(x) for x in sys.argv[5].split()], [int(s) for s in sys.argv[6].split()]
c = pushes.make_cells([arch], [ph], [dr], overrides=sys.argv[7:])[0]
scr = tempfile.mkdtemp(prefix="hdsm_")
line, tot = [], 0
for i in imps:
    ss = []
    for s in seeds:
        r = pushes.run_once(c, i / 0.2, s, scr)
        ss.append('S' if r['survived'] else 'f'); tot += r['survived']
    line.append(f"{i}:{''.join(ss)}")
print(arch, ph, dr, tag, "seeds", sys.argv[6], ' '.join(line), f"survived {tot}/{len(imps)*len(seeds)}", flush=True)
shutil.rmtree(scr, ignore_errors=True)
