#!/bin/bash
export PKG=/tmp/hrebpkg
G=/tmp/hreb/tools/grid.sh
S="0 1 2 3 4 5 6 7"
$G instantaneous+position /tmp/hreb/g/m_base "35 37.5 40" "$S"
$G instantaneous+position /tmp/hreb/g/m_rr05 "35 37.5 40" "$S" wholebody.angular_momentum_dcm_lateral_return_rate=0.5
