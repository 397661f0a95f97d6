#!/bin/bash
export PKG=/tmp/hrebdiag4
G=/tmp/hreb/tools/grid.sh
S="0 1 2 3 4 5 6 7"
$G mpc+position /tmp/hreb/g/f_noadj "36.25 37.5 38.75" "$S" step_adjustment.enabled=false
$G mpc+position /tmp/hreb/g/f_touch "36.25 37.5 38.75" "$S" step_adjustment.touched_swing_final=true
$G mpc+velocity /tmp/hreb/g/f_base "40 41.25 42.5" "$S"
$G mpc+velocity /tmp/hreb/g/f_noadj "40 41.25 42.5" "$S" step_adjustment.enabled=false
$G mpc+velocity /tmp/hreb/g/f_rr025 "40 41.25 42.5" "$S" wholebody.angular_momentum_dcm_lateral_return_rate=0.25
$G mpc+velocity /tmp/hreb/g/f_touch "40 41.25 42.5" "$S" step_adjustment.touched_swing_final=true
