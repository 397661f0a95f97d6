#!/bin/sh
# plain walks of instantaneous+velocity, off / on, 2 m and 10 m, seeds 0-1 ($1 = dw script, $2 = tag, rest = sets)
DW=$1; TAG=$2; shift 2
for dist in 2 10; do for s in 0 1; do
  $DW walk --dcm-controller instantaneous --wholebody velocity --speed 0.2 --distance $dist --seed $s "$@" --out runs/plain_${TAG}_${dist}m_s$s > /dev/null 2>&1
done; done
