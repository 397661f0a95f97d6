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
