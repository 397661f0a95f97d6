#!/bin/bash
cd /tmp/hreb
S="--set wholebody.angular_momentum_dcm_lateral_return_rate=0.5"
./dw robustness --arch mpc+velocity --jobs 1 --out p/rob_mv_rr05 $S > p/rob_mv_rr05.log 2>&1
./dw benchmark --workers 1 --seeds 2 --v-min 0.35 --arch mpc+velocity --out p/t1_mv_rr05 $S > p/t1_mv_rr05.log 2>&1
