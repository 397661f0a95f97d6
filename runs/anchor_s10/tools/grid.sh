#!/bin/bash
# grid.sh ARCH OUTROOT "F1 F2 ..." "SEEDS" [overrides...]: SS-right (PHASE/DIR env) survival grid
ARCH=$1; OUT=$2; FS=$3; SEEDS=$4; shift 4
line=""
for F in $FS; do for s in $SEEDS; do
  d=$OUT/${ARCH}_${F}_s$s
  r=$(PYTHONPATH=${PKG:-/tmp/hanchorpkg} /work/main/.venv/bin/python runs/pushes_s9_ss_right/tools/one_push.py $ARCH $F $s $d "$@" 2>/dev/null | tail -1)
  case "$r" in *'"fell": false'*) line="$line S";; *'"fell": true'*) line="$line .";; *) line="$line ?";; esac
done; line="$line |"; done
echo "$ARCH $OUT: $line"
