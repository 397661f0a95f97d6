# survived/fell grid on one cell: sg.py ARCH TAG "imps" "seeds" [overrides k=v ...]
import sys, tempfile, shutil
from dcmwalk import pushes
arch, tag, imps, seeds = sys.argv[1], sys.argv[2], [float(x) for x in sys.argv[3].split()], [int(s) for s in sys.argv[4].split()]
c = pushes.make_cells([arch], ["double_support"], ["left"], overrides=sys.argv[5:])[0]
scr = tempfile.mkdtemp(prefix="hdsm_")
line, tot = [], 0
for i in imps:
    ss = []
    for s in seeds:
        r = pushes.run_once(c, i / 0.2, s, scr)
        ss.append('S' if r['survived'] else 'f'); tot += r['survived']
    line.append(f"{i}:{''.join(ss)}")
print(arch, tag, "seeds", sys.argv[4], ' '.join(line), f"survived {tot}/{len(imps)*len(seeds)}", flush=True)
shutil.rmtree(scr, ignore_errors=True)
