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
step_adjustment:
  enabled: true
