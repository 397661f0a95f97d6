# Gains of the instantaneous DCM architectures (applied on top of the defaults when dcm_controller.type is
# instantaneous; a config file or --set still overrides them).
# Why: encoder-velocity noise reaches the measured DCM and K_p passes it straight to the desired ZMP (the MPC's
# ZMP increment cost smooths it); a 7 Hz low-pass on the joint velocities and softer ZMP-CoM walking gains damp it.
# Measured (re-measured for issue 9 on b39b23e + the working tree of 15 Dec 2026, estimator-frame errors):
#   dcmwalk walk --dcm-controller instantaneous --wholebody velocity --speed 0.2 --distance 10 --realism nominal --seed S
#   with this file, seeds 0/1/2: all walk the 10 m, DCM error max 3.8/3.9/3.7 cm, CoM error max 0.7/0.8/0.8 cm;
#   with the defaults instead (--set estimation.joint_velocity_cutoff_hz=0 --set zmp_com.walking.k_zmp=[1,1]
#   --set zmp_com.walking.k_com=[5,5]): seed 1 falls at 29.2 s (5.0 m); seeds 0/2 walk, DCM max 4.3/4.6 cm,
#   CoM max 1.4/1.4 cm.
# F/T faults (estimation/sensor_monitor.hpp): detected and reported, the readings used as they are. Measured
# (2 m at 0.2 m/s, nominal, seeds 0-1, the right F/T stuck 0.5 s at 4 s, README fault table): the default
# reaction (hold the last good reading) toppled 4 of the 4 velocity-architecture walks, reading it as it is 2.
estimation:
  joint_velocity_cutoff_hz: 7
  sensor_monitor:
    reaction: report
zmp_com:
  walking:
    k_zmp: [0.6, 0.6]
    k_com: [4.6, 4.6]
