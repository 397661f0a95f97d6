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
