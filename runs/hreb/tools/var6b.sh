#!/bin/bash
export PKG=/tmp/hrebdiag4
G=/tmp/hreb/tools/grid.sh
S="0 1 2 3 4 5 6 7"
$G mpc+velocity /tmp/hreb/g/h_rr05 "40 41.25 42.5 45" "$S" wholebody.angular_momentum_dcm_lateral_return_rate=0.5
$G mpc+velocity /tmp/hreb/g/h_fxrr025 "40 41.25 42.5 45" "$S" estimation.anchor_unloaded_share=0.02 estimation.tilt_correction_edge=true wholebody.angular_momentum_dcm_lateral_return_rate=0.25
$G mpc+velocity /tmp/hreb/g/h_fx "40 41.25 42.5 45" "$S" estimation.anchor_unloaded_share=0.02 estimation.tilt_correction_edge=true
