# Gains of the instantaneous DCM architectures (applied on top of the defaults when dcm_controller.type is
# instantaneous; a config file or --set still overrides them).
# Measured (10 m at 0.2 m/s, nominal realism, seeds 0-2): with the defaults (unfiltered joint velocities,
# K_zmp 1, K_com 5) instantaneous+position fell at 32-38 s on two seeds and instantaneous+velocity at ~14 s:
# encoder-velocity noise reaches the measured DCM and K_p passes it straight to the desired ZMP (the MPC's ZMP
# increment cost smooths it). A 7 Hz low-pass on the joint velocities and softer ZMP-CoM walking gains make all
# six runs walk the 10 m with DCM error max 3.3-3.7 cm and CoM error max <= 1.0 cm.
estimation:
  joint_velocity_cutoff_hz: 7
zmp_com:
  walking:
    k_zmp: [0.6, 0.6]
    k_com: [4.6, 4.6]
# Feet position gain doubled (30 -> 60 1/s), as for mpc_position.yaml: the position-mode IK's lag behind the feet
# reference, a dt / (2 K_p), goes from 1.69 mm to 0.93 mm (planned 10-step walk); closed loop 10 m at 0.2 m/s,
# nominal: walks (DCM max 1.9 cm).
wholebody:
  foot_kp: 60
