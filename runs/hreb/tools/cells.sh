#!/bin/bash
cd /tmp/hreb
for v in off rr025 rr05; do
  case $v in off) S="";; rr025) S="--set wholebody.angular_momentum_dcm_lateral_return_rate=0.25";; rr05) S="--set wholebody.angular_momentum_dcm_lateral_return_rate=0.5";; esac
  ./dw3 pushes --arch mpc+velocity --phase single_support --direction right --seeds 4 --jobs 1 --out p/cell4_mv_$v $S > p/cell4_mv_$v.log 2>&1
  grep -h -i "right" p/cell4_mv_$v/pushes.md | head -3
done
