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
