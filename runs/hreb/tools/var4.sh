#!/bin/bash
export PKG=/tmp/hrebdiag3
G=/tmp/hreb/tools/grid.sh
FX="estimation.anchor_unloaded_share=0.02 estimation.tilt_correction_edge=true"
BOTH="wholebody.angular_momentum_dcm_lateral_return_rate=0.25 step_adjustment.touched_swing_final=true"
S="0 1 2 3 4 5 6 7"
$G mpc+position /tmp/hreb/g/e_base "36.25 37.5 38.75" "$S"
$G mpc+position /tmp/hreb/g/e_both "36.25 37.5 38.75" "$S" $BOTH
$G mpc+velocity /tmp/hreb/g/e_base "40 41.25 42.5" "$S"
$G mpc+velocity /tmp/hreb/g/e_both "40 41.25 42.5" "$S" $BOTH
$G mpc+position /tmp/hreb/g/e_fx "36.25 37.5 38.75" "$S" $FX
$G mpc+position /tmp/hreb/g/e_fxboth "36.25 37.5 38.75" "$S" $FX $BOTH
$G mpc+velocity /tmp/hreb/g/e_fx "40 41.25 42.5" "$S" $FX
$G mpc+velocity /tmp/hreb/g/e_fxboth "40 41.25 42.5" "$S" $FX $BOTH
