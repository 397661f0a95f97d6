#!/bin/bash
# g.sh TAG ARCH "FORCES" [overrides]: grid seeds 0-3 with the estimator fixes on
TAG=$1; ARCH=$2; FS=$3; shift 3
PKG=${PKG:-/tmp/hrebpkg} bash /tmp/hreb/tools/grid.sh $ARCH /tmp/hreb/g/$TAG "$FS" "0 1 2 3" estimation.anchor_unloaded_share=0.02 estimation.tilt_correction_edge=true "$@"
