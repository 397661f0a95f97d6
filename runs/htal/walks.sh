#!/bin/sh
# $1 = arch dcm controller, $2 = predict ticks
for d in 2 10; do for s in 0 1; do
  /tmp/htal/dw walk --robot talos --dcm-controller $1 --wholebody velocity --speed 0.2 --distance $d --seed $s \
    --set wholebody.predict_ticks=$2 --no-figures --quiet --out /tmp/htal/runs/walk_${1}_p$2_d${d}_s$s
done; done
