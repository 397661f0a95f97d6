#!/bin/bash
export PKG=/tmp/hrebdiag4
G=/tmp/hreb/tools/grid.sh
S="0 1 2 3 4 5 6 7"
$G mpc+velocity /tmp/hreb/g/h_rr025 "43.75 45 47.5" "$S" wholebody.angular_momentum_dcm_lateral_return_rate=0.25
$G mpc+velocity /tmp/hreb/g/h_base "43.75 45" "$S"
$G mpc+velocity /tmp/hreb/g/h_rr01 "40 41.25 42.5 45" "$S" wholebody.angular_momentum_dcm_lateral_return_rate=0.1
