# Gains of the instantaneous DCM architectures (applied on top of the defaults when dcm_controller.type is
# instantaneous; a config file or --set still overrides them).
# Why: encoder-velocity noise reaches the measured DCM and K_p passes it straight to the desired ZMP (the MPC's
# ZMP increment cost smooths it); a 7 Hz low-pass on the joint velocities and softer ZMP-CoM walking gains damp it.
# Measured (re-measured for issue 9 on b39b23e + the working tree of 15 Dec 2026, estimator-frame errors):
#   dcmwalk walk --dcm-controller instantaneous --wholebody position --speed 0.2 --distance 10 --realism nominal --seed S
#   with this file, seeds 0/1/2: all walk the 10 m, DCM error max 2.1/2.1/2.2 cm, CoM error max 0.6/0.6/0.6 cm;
#   with the defaults instead (--set estimation.joint_velocity_cutoff_hz=0 --set zmp_com.walking.k_zmp=[1,1]
#   --set zmp_com.walking.k_com=[5,5]; foot_kp 60 kept): all walk too, DCM max 1.8/2.1/2.1 cm, CoM max
#   0.8/1.5/1.1 cm. For this architecture the file now buys a lower CoM error, not the walk itself.
estimation:
  joint_velocity_cutoff_hz: 7
zmp_com:
  walking:
    k_zmp: [0.6, 0.6]
    k_com: [4.6, 4.6]
# Feet position gain doubled (30 -> 60 1/s), as for mpc_position.yaml: the position-mode IK's lag behind the feet
# reference, a dt / (2 K_p), goes from 1.69 mm to 0.93 mm (planned 10-step walk, kinematic model); the closed
# loop with it is measured above.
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
