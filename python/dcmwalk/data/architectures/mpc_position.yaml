# Gains of the DCM MPC + position-controlled architecture (applied on top of the defaults; a config file or --set
# still overrides them).
# Feet position gain K_p of eq. 17 doubled (30 -> 60 1/s): the position-mode IK holds each tick's reference
# velocity for the whole tick, so it lags the feet reference by a dt / (2 K_p); measured on a planned 10-step
# walk (kinematic model): 1.69 mm at 30, 0.93 mm at 60. Closed loop, 10 m at 0.2 m/s, nominal: walks (DCM max
# 1.8 cm). The velocity-controlled architectures fall with it (shaking from the measured-state feedback, as the
# paper reports for its velocity-controlled robot), so they keep 30.
wholebody:
  foot_kp: 60
# Toe-down pitch of the rising swing foot (planner.swing_pitch_ratio; schema default 0 = a flat swing foot).
# Why: lifting a flat foot from behind the body needs more dorsiflexion of its ankle; iCub's ankle pitch reached
# its -35 deg limit at lift-off with planner.swing_height=0.05 and the robot fell in every architecture.
# Measured (dcmwalk robustness --param planner.swing_height, 2 m at 0.2 m/s, nominal, seeds 0/1, on 87b0d10 + this
# change): mpc+position at swing height 0.05 fell at 0.66/0.52 m with 0, walks both seeds with 0.5;
# instantaneous+position fell at 0.65/0.71 m, walks seed 0 (seed 1 falls at 2.29 m). The velocity-controlled
# architectures fell more often with it at 0.03 (mpc+velocity seed 1, instantaneous+velocity both seeds): they
# keep 0. Swing heights of 0.07 m and more still fall in every architecture.
planner:
  swing_pitch_ratio: 0.5
# Step adjustment on (step_adjustment.enabled, simplified/step_adapter.hpp). Measured off/on on one build (iCub,
# nominal, `dcmwalk pushes --arch mpc+position --seeds 2 --tol 5`, largest impulse survived [N s], forward /
# backward / left / right): single support 3/8/2/2 -> 3/8/4/3; double support 6/9/5/8 -> 6/9/5/7; standing
# 11/11/16/16 either way (the tip hold takes the lateral pushes, controller/tip_hold.hpp). The other
# architectures do not gain from it in single support (instantaneous+position 2/8/2/2 either way,
# instantaneous+velocity left 3 -> 2), so they keep it off; mpc+velocity has it in its own preset.
# Session 8: the adapter's touchdown-time weight is 0.0003 by default (step_adjustment.weight_time, 0.1 before;
# simplified/step_adapter.hpp): a push towards the swing foot lands sooner before it lands wider. Single
# support left 6.0 -> 13.0 N s for mpc+position (one build, seeds 0-1; docs/pushes.md, session 8).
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
# Foot CoP control on (wholebody/foot_cop.hpp; the off switch: foot_cop.enabled=false): the stance ankles comply so
# that each foot's CoP follows its share of the desired ZMP instead of the foot pivoting on an edge. Measured on one
# build (build/hrobustwt, HEAD effd96b + 9eb4d66, iCub, nominal), off -> on:
#   dcmwalk robustness --jobs 2 (seeds 0-1; runs/robustness_s5_before, runs/robustness_s5_after): results not as
#   expected mpc+position 0 -> 0, instantaneous+position 1 -> 0 (27 deg/s, seed 0, fell at 0.46 m); with it both
#   walk the gait bounds iCub's robot file now admits, which fell off: a double support of 0.4 (mpc+position fell
#   at 1.99 / 1.52 m) and 0.45 s steps with step_duration_min 0.35 s (fell at 1.09 / 0.90 and 0.60 / 0.72 m);
#   plain walks (dcmwalk walk --speed 0.2 --distance 10, seeds 0 / 1): DCM error max in the estimator frame
#   mpc+position 1.39 / 1.39 -> 1.38 / 1.38 cm, instantaneous+position 1.42 / 1.40 -> 1.46 / 1.50 cm (0.04 / 0.10
#   cm worse); ground truth 9.21 / 9.29 -> 9.25 / 9.33 cm (0.04 cm worse) and 9.93 / 9.96 -> 9.76 / 9.84 cm; in
#   ground truth against the stance foot 1.45 / 1.46 -> 1.43 / 1.45 and 1.52 / 1.59 -> 1.49 / 1.57 cm; ZMP error
#   RMS 3.22 / 3.22 -> 3.06 / 3.08 and 3.68 / 3.71 -> 3.24 / 3.30 cm;
#   pushes in single support (dcmwalk pushes --phase single_support --seeds 2, largest impulse survived [N s],
#   forward / backward / left / right; runs/pushes_s5_presets_before, _after): mpc+position 3.0 / 8.0 / 4.0 / 3.0
#   -> 3.5 / 8.0 / 4.5 / 2.5 (to the right one bisection step worse), instantaneous+position 2.0 / 8.0 / 2.5 / 2.0
#   -> 3.0 / 8.0 / 2.5 / 2.0. Standing and double-support pushes were not measured with it.
foot_cop:
  enabled: true
