#!/bin/sh
# plain.sh PKG OUT ARCH_DCM ARCH_WB extra-sets...
PKG=$1; OUT=$2; DCM=$3; WB=$4; shift 4
for dist in 2 10; do for seed in 0 1; do
PYTHONPATH=$PKG /work/main/.venv/bin/python -c "import sys; from dcmwalk.cli import main; sys.exit(main())" walk --dcm-controller $DCM --wholebody $WB --speed 0.2 --distance $dist --seed $seed --out $OUT/d${dist}_s$seed "$@" > $OUT/d${dist}_s$seed.log 2>&1
done; done
