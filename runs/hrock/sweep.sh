#!/bin/bash
# sweep.sh TAG [overrides...]: arch x impulse x seed
tag=$1; shift
for a in ${ARCHS:-mpc+position mpc+velocity}; do for j in 12 12.5 13; do for s in 0 1 2 3; do
PYTHONPATH=/tmp/hrockpkg /work/main/.venv/bin/python /tmp/hrock/sr.py ${OUT:-/tmp/hrock/runs}/sw_$tag/${a}_${j}_$s $a $j $s "$@" | grep RESULT
done; done; done > ${OUT:-/tmp/hrock/runs}/sw_$tag.txt
awk '{n[$2]++; if($14==1) f[$2]++; if($6=="False") s[$2]++} END{for(a in n) print a, "survived", s[a], "flat", f[a], "of", n[a]}' ${OUT:-/tmp/hrock/runs}/sw_$tag.txt
