# Centroidal angular momentum task of the whole-body QP (wholebody.angular_momentum_*, off by default).
# Pitch axis only: the swing leg's pitch momentum is what drives the stance CoP to the toe/heel edges.
# Measured (dcmwalk benchmark, fast_gait, nominal, seed 0; max speed without -> with this file):
#   mpc+position 0.194 -> 0.287, instantaneous+velocity 0.194 -> 0.287, instantaneous+position 0.209 -> 0.272 m/s;
#   mpc+velocity 0.147 -> none: its 0.1 m/s fast_gait walk tips over after 90 s (slow growing rocking), so this
#   is not a default. 0.2 m/s / 10 m / nominal, default planner: all four architectures walk, seeds 0-2.
# Weight 10 (all axes) already helps, 100+ (all axes) destabilises instantaneous+position at 0.25 m/s.
wholebody:
  angular_momentum_weight: 30
  angular_momentum_axes: [0, 1, 0]
