#!/bin/bash
export PKG=/tmp/hrebpkg
G=/tmp/hreb/tools/grid.sh
S="0 1 2 3 4 5 6 7"
$G mpc+position /tmp/hreb/g/k_rr05 "35 36.25 37.5 38.75 40" "$S" wholebody.angular_momentum_dcm_lateral_return_rate=0.5
$G mpc+position /tmp/hreb/g/k_base "35 40" "$S"
