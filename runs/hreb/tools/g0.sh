#!/bin/bash
# g0.sh TAG ARCH "FORCES" [overrides]: grid seeds 0-3, the defaults (estimator fixes off)
TAG=$1; ARCH=$2; FS=$3; shift 3
PKG=${PKG:-/tmp/hrebdiag3} bash /tmp/hreb/tools/grid.sh $ARCH /tmp/hreb/g/$TAG "$FS" "0 1 2 3" "$@"
