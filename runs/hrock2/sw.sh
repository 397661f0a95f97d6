#!/bin/bash
# sw.sh TAG [overrides...]: mpc+position, 12.5 N s, seeds ${SEEDS:-0..7}; env J for impulses
tag=$1; shift
R=${OUT:-/tmp/hrock2/runs}
for j in ${J:-12.5}; do for s in ${SEEDS:-0 1 2 3 4 5 6 7}; do
PYTHONPATH=${PKG:-/tmp/hrock2pkg} /work/main/.venv/bin/python $(dirname $0)/sr.py $R/sw_$tag/${ARCH:-mpc+position}_${j}_$s ${ARCH:-mpc+position} $j $s "$@" | grep RESULT
done; done > $R/sw_$tag.txt
awk '{n++; if($14==1) f++; if($16==1) t++; if($6=="False") s++} END{print "'$tag'", "survived", s+0, "flat", f+0, "test", t+0, "of", n}' $R/sw_$tag.txt
