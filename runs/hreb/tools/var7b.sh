#!/bin/bash
export PKG=/tmp/hrebpkg
G=/tmp/hreb/tools/grid.sh
S="0 1 2 3 4 5 6 7"
$G mpc+position /tmp/hreb/g/k_rr10 "35 36.25 37.5 38.75 40" "$S" wholebody.angular_momentum_dcm_lateral_return_rate=1.0
$G mpc+position /tmp/hreb/g/k_rr025 "35 36.25 37.5 38.75 40" "$S" wholebody.angular_momentum_dcm_lateral_return_rate=0.25
