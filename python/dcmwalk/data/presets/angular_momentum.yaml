# Centroidal angular momentum task of the whole-body QP (wholebody.angular_momentum_*, off by default).
# Pitch axis only: the swing leg's pitch momentum is what drives the stance CoP to the toe/heel edges.
# Measured (re-measured for issue 9 on b39b23e + the working tree of 15 Dec 2026, one run each, nominal, seed 0):
#   max speed, `dcmwalk benchmark` (fast_gait) -> `dcmwalk benchmark --config fast_gait --preset angular_momentum`:
#   mpc+velocity 0.209 -> 0.381, mpc+position 0.412 -> 0.350, instantaneous+velocity 0.194 -> 0.272,
#   instantaneous+position 0.319 -> 0.381 m/s (it costs mpc+position 0.06 m/s, so it is not a default);
#   `dcmwalk walk --dcm-controller D --wholebody W --speed 0.2 --distance 10 --realism nominal --seed 0
#   --preset angular_momentum` (default planner): all four walk the 10 m, DCM error max (estimator frame)
#   1.6 / 2.1 / 4.0 / 2.0 cm for mpc+position / mpc+velocity / instantaneous+velocity / instantaneous+position.
# Weight 10 (all axes) already helped, 100+ (all axes) destabilised instantaneous+position at 0.25 m/s (measured
# when the preset was made, with older defaults; not re-measured).
wholebody:
  angular_momentum_weight: 30
  angular_momentum_axes: [0, 1, 0]
