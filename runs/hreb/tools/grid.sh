#!/bin/bash
# grid.sh ARCH OUTROOT "F1 F2 ..." "SEEDS" [overrides...]: single support right survived (S) / fell (.) per force
# [N] (x 0.2 s) and seed, one run each with one_push.py (the pushes protocol's schedule), logs kept in OUTROOT.
# PKG: the package copy to run (default /tmp/htiltpkg).
ARCH=$1; OUT=$2; FS=$3; SEEDS=$4; shift 4
line=""
for F in $FS; do for s in $SEEDS; do
  d=$OUT/${ARCH}_${F}_s$s
  r=$(PYTHONPATH=${PKG:-/tmp/htiltpkg} /work/main/.venv/bin/python $(dirname $0)/one_push.py $ARCH $F $s $d "$@" 2>/dev/null | tail -1)
  case "$r" in *'"fell": false'*) line="$line S";; *'"fell": true'*) line="$line .";; *) line="$line ?";; esac
done; line="$line |"; done
echo "$ARCH $OUT $*: $line"
