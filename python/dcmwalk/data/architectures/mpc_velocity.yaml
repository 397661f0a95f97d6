# Settings of the MPC + velocity architecture (applied on top of the defaults when dcm_controller.type is mpc and
# wholebody.mode is velocity; a config file or --set still overrides them).
# Step adjustment on (step_adjustment.enabled, simplified/step_adapter.hpp), the one architecture where it measurably
# helps. Measured off/on back to back on one build (15 Dec 2026, iCub, nominal, 0.2 s chest pushes at the phase
# times of `dcmwalk pushes`, walking at 0.2 m/s with the push in single support): a 6 N s left push falls off and
# is survived on, seeds 0 and 1; none of the other 19 pushes of 2-6 N s (left, right, forward, backward, seeds 0-1)
# changes outcome; standing pushes of 8-20 N s (4 directions, seed 0) fall or stand either way; the plain 10 m walks
# at 0.2 m/s (seeds 0 and 1) give the same summary to the last digit (no step is adjusted).
# Session 8: the adapter's touchdown-time weight is 0.0003 by default (step_adjustment.weight_time, 0.1 before;
# simplified/step_adapter.hpp): a push towards the swing foot lands sooner before it lands wider. Single
# support left 9.0 -> 11.5 N s for mpc+velocity (one build, seeds 0-1; docs/pushes.md, session 8).
step_adjustment:
  enabled: true
  # Standing recovery (session 7, docs/pushes.md): the step fires on the edge-aware DCM, its plan holds the ZMP in
  # the support polygon (the double support shifting the DCM over the stance foot, the swing on the stance foot's
  # point nearest the DCM), the robot stands on the stride after one step, and no step fires sideways or while the
  # tip hold holds. Measured (`dcmwalk pushes --phase standing --arch mpc+position --arch mpc+velocity --seeds 2`,
  # one build of 0ac65f9 + this, iCub, nominal; runs/pushes_s7_standing_{before,after}) against session 6's
  # recovery_dcm estimate, recovery_plan replan, recovery_steps 2: forward / backward / left / right N s
  # mpc+position 11.5 / 11.5 / 16.5 / 16.5 -> 11.5 / 12.5 / 16.5 / 16.5, mpc+velocity 12.0 / 12.0 / 17.0 / 15.0 ->
  # 12.0 / 13.0 / 17.5 / 18.5 (the ankles' LIP bound: 11.5 forward and backward, 16.7 sideways); the plain 2 m and
  # 10 m walks at 0.2 m/s (seeds 0-1) give the same log.csv to the byte (no recovery step fires).
  recovery_dcm: edge
  recovery_plan: hold
  recovery_steps: 1
# Safe stop (controller/safe_stop.hpp) on, as in every architecture, after 0.1 s of a F/T fault (the default 0.05 s
# is for the position architectures). Measured on one build (15 Dec 2026, 2 m at 0.2 m/s, nominal, seeds 0-1, each
# F/T fault at 4 s: left/right, zero/stuck, 0.5 s and lasting, 16 walks; README fault table): the reaction
# estimate, the LIP's ZMP and the "beside" stop after 0.1 s stop all 16 safely; the previous setting of this file
# (reaction report, no safe stop) fell in 7 of them (every lasting fault but one) and walked on in the other 9.
safe_stop:
  ft_fault_s: 0.1
