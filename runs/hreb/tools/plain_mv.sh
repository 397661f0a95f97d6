#!/bin/bash
cd /tmp/hreb
for v in off rr05; do for dist in 2 10; do for seed in 0 1; do
  S=""; [ $v = rr05 ] && S="--set wholebody.angular_momentum_dcm_lateral_return_rate=0.5"
  d=pl/$v/mpc+velocity_${dist}m_s$seed; mkdir -p pl/$v
  ./dw4 walk --dcm-controller mpc --wholebody velocity --speed 0.2 --distance $dist --seed $seed --out $d --no-figures --quiet $S > $d.stdout 2>&1
done; done; done
for f in pl/off/*/log.csv; do r=${f#pl/off/}; cmp -s $f pl/rr05/$r && echo "same $r" || echo "DIFF $r"; done
