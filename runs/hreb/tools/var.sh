#!/bin/bash
export PKG=/tmp/hrebdiag
FS="35 37.5 40 42.5 45"
for A in mpc+position mpc+velocity; do
/tmp/hreb/tools/g.sh v_base $A "$FS"
/tmp/hreb/tools/g.sh v_rr05 $A "$FS" wholebody.angular_momentum_dcm_lateral_return_rate=0.5
/tmp/hreb/tools/g.sh v_rr025 $A "$FS" wholebody.angular_momentum_dcm_lateral_return_rate=0.25
/tmp/hreb/tools/g.sh v_w22 $A "$FS" step_adjustment.width_max=0.22
/tmp/hreb/tools/g.sh v_w18 $A "$FS" step_adjustment.width_max=0.18
done
