#!/bin/bash
cd /tmp/hreb
./dw4 pushes --arch mpc+velocity --jobs 1 --out p/row_mv_off > p/row_mv_off.log 2>&1
./dw4 pushes --arch mpc+velocity --jobs 1 --out p/row_mv_rr05 --set wholebody.angular_momentum_dcm_lateral_return_rate=0.5 > p/row_mv_rr05.log 2>&1
