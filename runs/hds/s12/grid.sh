#!/bin/bash
# grid.sh ARCH TAG "impulses" "seeds" [--set ...]
a=$1; tag=$2; imps=$3; seeds=$4; shift 4
for i in $imps; do for s in $seeds; do /tmp/hds/s12/run.sh $a $i $s $tag "$@"; done; done
