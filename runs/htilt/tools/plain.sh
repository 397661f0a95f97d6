#!/bin/bash
# plain.sh DW OUTROOT [extra --set ...]: iCub, 2 m and 10 m at 0.2 m/s, the four architectures, seeds 0-1
DW=$1; OUT=$2; shift 2
for dist in 2 10; do for arch in mpc+position mpc+velocity instantaneous+position instantaneous+velocity; do for seed in 0 1; do
  dcm=${arch%+*}; wb=${arch#*+}
  d=$OUT/${arch}_${dist}m_s$seed; mkdir -p $OUT
  [ -f $d/summary.json ] && continue
  $DW walk --dcm-controller $dcm --wholebody $wb --speed 0.2 --distance $dist --seed $seed --out $d --no-figures --quiet "$@" > $d.stdout 2>&1 || mkdir -p $d
done; done; done
