#!/bin/bash
# run.sh ARCH IMPULSE SEED TAG [extra --set ...]
cd /tmp/hds
a=$1; imp=$2; seed=$3; tag=$4; shift 4
F=$(python3 -c "print($imp/0.2)")
ov=$(PYTHONPATH=/tmp/hdspkg /work/main/.venv/bin/python ov.py $a double_support left $F $seed)
out=s12/$tag/${a%%+*}_${imp}_s$seed
mkdir -p $out
./dw walk $ov "$@" --out $out --no-figures --quiet > $out/stdout.txt 2>&1
python3 - $out <<'PY'
import json,sys
s=json.load(open(sys.argv[1]+'/summary.json'))
print(sys.argv[1], 'fell' if s.get('fell') else 'walks', s.get('fall_time_s'), {k:s.get(k) for k in ('step_adjustments','liftoff_delays') if k in s})
PY
