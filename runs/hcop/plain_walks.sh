#!/bin/sh
# Plain walks (0.2 m/s, 2 m and 10 m, seeds 0-1, nominal) of the velocity architectures with and without the IK's
# delay predictor; prints fell, distance and the error RMS of summary.json. usage: plain_walks.sh DW OUT [extra --set]
DW=$1; OUT=$2; shift 2
for a in mpc instantaneous; do for dist in 2 10; do for seed in 0 1; do for p in 0 1; do
  d=$OUT/${a}_velocity_${dist}m_s${seed}_p$p
  [ -f $d/summary.json ] || $DW walk --dcm-controller $a --wholebody velocity --distance $dist --speed 0.2 --seed $seed \
      --realism nominal --no-figures --quiet --out $d --set wholebody.predict_ticks=$p "$@" > /dev/null 2>&1
  /work/main/.venv/bin/python -c "
import json; s = json.load(open('$d/summary.json'))
print('$a+velocity ${dist} m seed $seed predict $p: fell', s['fell'], 'distance %.2f' % s['distance_m'],
      'dcm_rms %.2f mm' % (1e3 * s['dcm_error_rms_m']), 'dcm_true_rms %.2f mm' % (1e3 * s['dcm_error_true_rms_m']),
      'zmp_rms %.2f cm' % (1e2 * s['zmp_error_rms_m']), 'delays', s['liftoff_delays'])"
done; done; done; done
