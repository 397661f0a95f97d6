#!/bin/bash
cd /tmp/hreb
S="--set wholebody.angular_momentum_dcm_lateral_return_rate=0.5"
c() { tag=$1; ph=$2; dir=$3; n=$4; shift 4; ./dw pushes --arch mpc+velocity --phase $ph --direction $dir --seeds $n --jobs 1 --out p/c_$tag "$@" > p/c_$tag.log 2>&1; echo "$tag $ph $dir seeds $n $*: $(grep -E '^\| mpc\+velocity \| [0-9]' p/c_$tag/pushes.md | head -1)"; }
c st_r_off standing right 4
c st_r_on standing right 4 $S
c ds_b_off double_support backward 4
c ds_b_on double_support backward 4 $S
c ss_r_off8 single_support right 8
c ss_r_on8 single_support right 8 $S
