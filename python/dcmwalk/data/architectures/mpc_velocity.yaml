# Settings of the MPC + velocity architecture (applied on top of the defaults when dcm_controller.type is mpc and
# wholebody.mode is velocity; a config file or --set still overrides them).
# Step adjustment on (step_adjustment.enabled, simplified/step_adapter.hpp), the one architecture where it measurably
# helps. Measured off/on back to back on one build (15 Dec 2026, iCub, nominal, 0.2 s chest pushes at the phase
# times of `dcmwalk pushes`, walking at 0.2 m/s with the push in single support): a 6 N s left push falls off and
# is survived on, seeds 0 and 1; none of the other 19 pushes of 2-6 N s (left, right, forward, backward, seeds 0-1)
# changes outcome; standing pushes of 8-20 N s (4 directions, seed 0) fall or stand either way; the plain 10 m walks
# at 0.2 m/s (seeds 0 and 1) give the same summary to the last digit (no step is adjusted).
step_adjustment:
  enabled: true
# F/T faults (estimation/sensor_monitor.hpp): detected and reported, the readings used as they are. Measured
# (2 m at 0.2 m/s, nominal, seeds 0-1, the right F/T stuck 0.5 s at 4 s, README fault table): the default
# reaction (hold the last good reading) toppled 4 of the 4 velocity-architecture walks, reading it as it is 2.
estimation:
  sensor_monitor:
    reaction: report
# Safe stop off (controller/safe_stop.hpp): measured as above, with the F/T faults of 0.5 s and lasting ones
# (right F/T from 4 s on), stopping toppled 7 of 12 walks of this architecture (the 4 left-F/T walks, which
# walk on without it), walking on 6 (README fault table).
safe_stop:
  enabled: false
# Centroidal angular momentum task on the pitch axis (wholebody/qp_ik.hpp, as in presets/fast_gait.yaml; the off
# switch: wholebody.angular_momentum_weight=0). Why: this IK is evaluated at the measured state, and the swing leg's
# momentum, which the LIP ignores, pitched the base by up to 3.4 deg every step of the plain walk (0.4-0.6 deg in
# the position-controlled architectures). A step a little longer, faster, turning or at another CoM height made
# that a pitching of the whole robot at the step frequency which grew until it fell. Log of
# instantaneous+velocity at 0.215 m/s, seed 0 (ground truth): base pitch +4.4, -4.5, +6.0, -21 deg on consecutive
# steps, the true CoP 15-24 cm behind the desired ZMP in double support, the landing foot 5-8 mm short of the floor;
# the trailing ankle stayed above its -35 deg limit (-32.7 deg) until the fall. With the task the arms and the trunk
# take the swing leg's momentum: on that walk the base pitches at most 0.8 deg, and it walks.
# Measured on one build (build/hrobustwt, HEAD effd96b + 9eb4d66, iCub, nominal), HEAD's presets -> this file:
#   dcmwalk robustness --jobs 2 (seeds 0-1; runs/robustness_s5_before, runs/robustness_s5_after): this
#   architecture's results not as expected 6 -> 0 (CoM 0.54 m, 0.215 m/s, 27 deg/s walk);
#   plain walks (dcmwalk walk --speed 0.2 --distance 10, seeds 0 / 1): DCM error max in the estimator frame
#   2.34 / 2.41 -> 1.57 / 1.34 cm (the task alone: 1.71 / 1.57), in ground truth against the stance foot
#   (dcm_error_stance_true_max_m) 2.61 / 2.78 -> 1.37 / 1.32 cm, ground truth 6.59 / 7.19 -> 6.53 / 6.73 cm; ZMP
#   error RMS 4.71 / 4.72 -> 3.56 / 3.52 cm; pushes in single support (dcmwalk pushes --phase single_support
#   --seeds 2, largest impulse survived [N s], forward / backward / left / right; runs/pushes_s5_presets_before,
#   _after): 2.5 / 7.0 / 6.0 / 1.5 -> 8.5 / 9.5 / 6.5 / 2.0.
wholebody:
  angular_momentum_weight: 50
  angular_momentum_axes: [0, 1, 0]
# Toe-down pitch of the rising swing foot, as in the position-controlled presets (planner.swing_pitch_ratio; off:
# 0): it relieves the trailing ankle at lift-off. Without the task above it made this architecture fall more often
# (see mpc_position.yaml); with it, a 4 cm swing (2 m at 0.2 m/s, seeds 0-1) fell at 0.90 / 0.69 m without the
# toe-down and walks with it (5 cm too).
planner:
  swing_pitch_ratio: 0.5
