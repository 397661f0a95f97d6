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
  # The IMU tilt correction also in single support, from the flat, loaded stance sole (estimator default 0: double
  # support only). Why: the 2 deg IMU roll bias step at 4 s falls in right single support (3.81-4.21 s); without it
  # the biased tilt (1.2-1.6 deg estimated, the true one 0.1-0.4) stayed until the 0.1 s double support, the
  # estimated CoM 1.7 cm off the true one, and after the left touchdown the desired ZMP went onto the left sole's
  # outer edge: seed 1 rolled 0.85 deg onto it, its right sole lifted 3-4 mm while the plan held it in stance
  # (3 lift-off delays), and the sensor monitor's 'R_wrench unloaded in stance' stopped it safely at 0.47 m.
  # Measured on one build (e17a7c3 + this change; 2 m at 0.2 m/s, nominal, seeds 0/1, --set
  # scenario.faults.imu_bias_step_time=4), 0 -> 0.5: seed 0 walked with 4 lift-off delays, seed 1 stopped at 0.47 m
  # -> both walk the 2 m with 0 delays, estimator-frame DCM max 3.67 / 3.74 -> 1.35 / 1.41 cm, the estimated tilt
  # within 0.25 deg of the true one from 4.15 s (0.3 and 0.7: the same runs). On ff3e0d4 + this change (the IK's
  # heading frame) seed 1 walks without it too, with 3 lift-off delays (seed 0: 5), DCM max 3.92 / 3.47 -> 1.36 /
  # 1.41 cm, 0 delays with it. Plain walks there, seeds 0/1: estimator-frame DCM max 1.44 / 1.48 -> 1.34 / 1.41 cm
  # (2 m and 10 m alike), ground truth 2.50 / 2.48 -> 2.54 / 2.53 cm (2 m) and 10.83 / 10.90 -> 11.04 / 11.06 cm
  # (10 m); dcmwalk robustness: 0 of 84 not as expected (e17a7c3, 123905a, ff3e0d4, each + this change); Table I
  # 0.506 -> 0.522 m/s on ff3e0d4, 0.537 -> 0.537 on 123905a, 0.522 -> 0.522 on e17a7c3.
  tilt_correction_single_share: 0.5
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
