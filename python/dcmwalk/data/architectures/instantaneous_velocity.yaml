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
# Safe stop after 0.1 s of a F/T fault (controller/safe_stop.hpp; the default 0.05 s is for the position
# architectures). Measured on one build (15 Dec 2026, 2 m at 0.2 m/s, nominal, seeds 0-1, each F/T fault at 4 s:
# left/right, zero/stuck, 0.5 s and lasting, 16 walks; README fault table): with 0.1 s all 16 stop safely; the
# previous setting of this file (reaction report) fell in 4 (the lasting left faults). With 0.05 s the two lasting
# left faults of seed 0 fell on an earlier tree while standing after the stop (8.2 s); none fall on the last one.
estimation:
  joint_velocity_cutoff_hz: 7
safe_stop:
  ft_fault_s: 0.1
zmp_com:
  walking:
    k_zmp: [0.6, 0.6]
    k_com: [4.6, 4.6]
# The desired-ZMP clamp of this architecture is iCub's (its robot file's `architectures:` section): on Talos it made
# the robustness grid's 0.345 m/s walk fall (session 6).
