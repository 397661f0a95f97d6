#!/bin/bash
cd /tmp/hreb
FX="--set estimation.anchor_unloaded_share=0.02 --set estimation.tilt_correction_edge=true"
c() { tag=$1; arch=$2; shift 2; ./dw3 pushes --arch $arch --phase single_support --direction right --seeds 4 --jobs 1 --out p/c4_$tag "$@" > p/c4_$tag.log 2>&1; echo "$tag $arch $*: $(grep -A2 '| architecture | right' p/c4_$tag/pushes.md | tail -1)"; }
c mv_fx mpc+velocity $FX
c mv_fx_rr025 mpc+velocity $FX --set wholebody.angular_momentum_dcm_lateral_return_rate=0.25
c mv_fx_rr05 mpc+velocity $FX --set wholebody.angular_momentum_dcm_lateral_return_rate=0.5
c mp_off mpc+position
c mp_fx mpc+position $FX
c mp_fx_touch mpc+position $FX --set step_adjustment.touched_swing_final=true
c mp_touch mpc+position --set step_adjustment.touched_swing_final=true
c mp_fx_both mpc+position $FX --set step_adjustment.touched_swing_final=true --set wholebody.angular_momentum_dcm_lateral_return_rate=0.25
c mv_fx_both mpc+velocity $FX --set step_adjustment.touched_swing_final=true --set wholebody.angular_momentum_dcm_lateral_return_rate=0.25
