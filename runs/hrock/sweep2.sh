#!/bin/bash
tag=$1; shift
for a in ${ARCHS:-mpc+position}; do for j in 12 12.5 13; do for s in ${SEEDS:-4 5 6 7}; do
PYTHONPATH=/tmp/hrockpkg /work/main/.venv/bin/python /tmp/hrock/sr.py /tmp/hrock/runs/sw_$tag/${a}_${j}_$s $a $j $s "$@" | grep RESULT
done; done; done > /tmp/hrock/runs/sw_$tag.txt
awk '{n[$2]++; if($14==1) f[$2]++; if($6=="False") s[$2]++} END{for(a in n) print a, "survived", s[a]+0, "flat", f[a]+0, "of", n[a]}' /tmp/hrock/runs/sw_$tag.txt
