#!/bin/bash
export PKG=/tmp/hrebdiag3
FS="35 36.25 37.5 38.75 40 42.5"
for A in mpc+position mpc+velocity; do
/tmp/hreb/tools/g.sh t_base $A "$FS"
/tmp/hreb/tools/g.sh t_touch $A "$FS" step_adjustment.touched_swing_final=true
done
