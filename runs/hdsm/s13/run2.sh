#!/bin/bash
# run.sh ARCH IMPULSE SEED TAG [extra --set ...]
cd /tmp/hdsm/s13
a=$1; imp=$2; seed=$3; tag=$4; shift 4
F=$(python3 -c "print($imp/0.2)")
ov=$(PYTHONPATH=${PKG:-/tmp/hdsmpkg} /work/main/.venv/bin/python ov.py $a ${PH:-double_support} ${DIR:-left} $F $seed)
out=$tag/${a%%+*}_${imp}_s$seed
mkdir -p $out
$DW walk $ov "$@" --out $out --no-figures --quiet > $out/stdout.txt 2>&1
python3 - $out <<'PY'
import json,sys
s=json.load(open(sys.argv[1]+'/summary.json'))
print(sys.argv[1], 'fell' if s.get('fell') else 'walks', s.get('fall_time_s'), {k:s.get(k) for k in ('step_adjustments','liftoff_delays') if k in s})
PY
