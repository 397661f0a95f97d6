#!/bin/bash
# plain.sh DW OUTROOT [extra --set ...]: 2 m and 10 m at 0.2 m/s, four archs, seeds 0-1, iCub and Talos, one at a time
DW=$1; OUT=$2; shift 2
for robot in icub_v2_5 talos; do for dist in 2 10; do for arch in mpc+position mpc+velocity instantaneous+position instantaneous+velocity; do for seed in 0 1; do
  dcm=${arch%+*}; wb=${arch#*+}
  d=$OUT/$robot/${arch}_${dist}m_s$seed; mkdir -p $OUT/$robot
  [ -f $d/log.csv ] && continue
  /usr/bin/time -f "%U" -o $d.cpu $DW walk --robot $robot --dcm-controller $dcm --wholebody $wb --speed 0.2 --distance $dist --seed $seed --out $d --no-figures --quiet "$@" > $d.stdout 2>&1 || mkdir -p $d
  mkdir -p $d
done; done; done; done
echo DONE
