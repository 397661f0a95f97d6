#!/bin/bash
for A in mpc+velocity mpc+position; do
 if [ $A = mpc+velocity ]; then FS="37.5 40 42.5 45 47.5"; else FS="32.5 35 37.5 40 42.5"; fi
/tmp/hreb/tools/g0.sh d_base $A "$FS"
/tmp/hreb/tools/g0.sh d_touch $A "$FS" step_adjustment.touched_swing_final=true
/tmp/hreb/tools/g0.sh d_rr025 $A "$FS" wholebody.angular_momentum_dcm_lateral_return_rate=0.25
/tmp/hreb/tools/g0.sh d_both $A "$FS" wholebody.angular_momentum_dcm_lateral_return_rate=0.25 step_adjustment.touched_swing_final=true
done
