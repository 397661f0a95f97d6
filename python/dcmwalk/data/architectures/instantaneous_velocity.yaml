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
# Centroidal angular momentum task on the pitch axis (wholebody/qp_ik.hpp, as in presets/fast_gait.yaml; the off
# switch: wholebody.angular_momentum_weight=0). Why: this IK is evaluated at the measured state, and the swing leg's
# momentum, which the LIP ignores, pitched the base by up to 3.4 deg every step of the plain walk (0.4-0.6 deg in
# the position-controlled architectures). A step a little longer, faster, turning or at another CoM height made
# that a pitching of the whole robot at the step frequency which grew until it fell. Log of
# instantaneous+velocity at 0.215 m/s, seed 0 (ground truth): base pitch +4.4, -4.5, +6.0, -21 deg on consecutive
# steps, the true CoP 15-24 cm behind the desired ZMP in double support, the landing foot 5-8 mm short of the floor;
# the trailing ankle stayed above its -35 deg limit (-32.7 deg) until the fall. With the task the arms and the trunk
# take the swing leg's momentum: on that walk the base pitches at most 0.8 deg, and it walks.
# Measured on one build (build/hrobustwt, HEAD effd96b + 9eb4d66, iCub, nominal), HEAD's presets -> this file:
#   dcmwalk robustness --jobs 2 (seeds 0-1; runs/robustness_s5_before, runs/robustness_s5_after): this
#   architecture's results not as expected 17 -> 0 (CoM 0.52-0.55 m, 3 cm swing, 0.55 s steps, 0.215 m/s,
#   10-27 deg/s walk);
#   plain walks (dcmwalk walk --speed 0.2 --distance 10, seeds 0 / 1): DCM error max in the estimator frame
#   3.54 / 3.88 -> 2.99 / 3.00 cm, in ground truth against the stance foot (dcm_error_stance_true_max_m)
#   2.50 / 2.68 -> 1.06 / 1.01 cm; ZMP error RMS 5.95 / 6.44 -> 4.35 / 4.32 cm. The ground-truth DCM error max, which
#   the odometry drift dominates, rose 5.35 / 7.59 -> 7.80 / 7.85 cm (drift_true_m 4.02 / 6.31 -> 7.10 / 7.12 cm);
#   pushes in single support (dcmwalk pushes --phase single_support --seeds 2, largest impulse survived [N s],
#   forward / backward / left / right; runs/pushes_s5_presets_before, _after): 1.5 / 7.0 / 3.5 / 1.5 -> 8.5 / 9.0 /
#   2.5 / 2.5 (to the left 1 N s worse).
# No toe-down swing pitch here (planner.swing_pitch_ratio stays 0): with 0.5, 0.35 or 0.25 on top of the task a
# 5 cm swing walks, but 27 deg/s falls (seed 0, at 0.86 / 0.48 / 0.62 m); without it 4 cm walks and 5 cm falls
# (0.95 / 0.62 m), hence iCub's planner.swing_height_max = 0.04 m.
wholebody:
  angular_momentum_weight: 50
  angular_momentum_axes: [0, 1, 0]
