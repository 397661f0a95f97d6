# Gains of the DCM MPC + position-controlled architecture (applied on top of the defaults; a config file or --set
# still overrides them).
# Feet position gain K_p of eq. 17 doubled (30 -> 60 1/s): the position-mode IK holds each tick's reference
# velocity for the whole tick, so it lags the feet reference by a dt / (2 K_p); measured on a planned 10-step
# walk (kinematic model): 1.69 mm at 30, 0.93 mm at 60. Closed loop, 10 m at 0.2 m/s, nominal: walks (DCM max
# 1.8 cm). The velocity-controlled architectures fall with it (shaking from the measured-state feedback, as the
# paper reports for its velocity-controlled robot), so they keep 30.
wholebody:
  foot_kp: 60
