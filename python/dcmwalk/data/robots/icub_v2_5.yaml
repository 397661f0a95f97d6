# iCub v2.5, the robot of Romualdi et al. (Humanoids 2018). Description and meshes come from the PyPI package
# icub-models (CC BY-SA 4.0), installed into the environment's share/iCub; no copy is kept in this repository.
name: iCubGazeboV2_5
description: share://iCub/robots/iCubGazeboV2_5/model.urdf
base_frame: root_link
left_sole_frame: l_sole
right_sole_frame: r_sole
# The orientation task of the whole-body QP regulates the pelvis (root_link). Measured at 0.2 m/s: with the chest
# frame the IK rolled/pitched the pelvis by +-7 deg every step (hip hiking, with the torso joints compensating), and
# every architecture fell within 4 steps; with the pelvis (and the posture weights below) it stays within 1-2 deg
# and both position-controlled architectures walk 10 m.
torso_frame: root_link
imu_frame: root_link
# Collision box of the URDF's feet: 0.16 m x 0.072 m, centre 26.5 mm ahead of the sole frame.
foot_length: 0.16
foot_width: 0.072
foot_offset_x: 0.0265
foot_offset_y: 0.0
# The URDF's ankle F/T sensors are not modelled: the plant measures each foot's wrench at its sole frame.
ft_sensors: sole
controlled_joints: [torso_pitch, torso_roll, torso_yaw,
                    l_shoulder_pitch, l_shoulder_roll, l_shoulder_yaw, l_elbow,
                    r_shoulder_pitch, r_shoulder_roll, r_shoulder_yaw, r_elbow,
                    l_hip_pitch, l_hip_roll, l_hip_yaw, l_knee, l_ankle_pitch, l_ankle_roll,
                    r_hip_pitch, r_hip_roll, r_hip_yaw, r_knee, r_ankle_pitch, r_ankle_roll]
# Home posture: both soles flat and parallel to the pelvis (level base), sole frames 0.16 m apart laterally
# (the natural width with straight legs is 0.140 m), CoM 0.530 m above the soles and over the centre of the
# foot rectangles (26.5 mm ahead of the sole frames), arms 30 deg away from the body. Solved numerically on the
# URDF (legs: hip pitch/roll/yaw, knee, ankle pitch/roll); checked by test_wholebody HomePosture_*.
home_posture_deg: [0, 0, 0,
                   -30, 30, 0, 45,
                   -30, 30, 0, 45,
                   18.165, 1.319, -0.433, -41.254, -23.093, -1.389,
                   18.192, 1.319, -0.433, -41.281, -23.094, -1.389]
# Postural weight factors: torso and arms cost more to move than the legs, so the legs do the walking.
posture_weights: [10, 10, 10,
                  5, 5, 5, 5,
                  5, 5, 5, 5,
                  1, 1, 1, 1, 1, 1,
                  1, 1, 1, 1, 1, 1]
# IK joint speed limit: 290 deg/s (the URDF's lower leg limit, 5.1 rad/s). Measured: with 100 deg/s the swing
# knee and hip pitch saturate at 0.2 m/s, the QP then jerks the stance leg and the torso (+-15 rad/s^2 steps
# in the desired accelerations) and the stance CoP jumps to the foot edges.
joint_velocity_limit_deg: 290
# Reflected rotor inertia of the geared joints [kg m^2]; needed for the stiff position servo (sim defaults).
joint_armature: 0.05

# Robot-specific config values (merged below the user's config; docs/adding-a-robot.md). Gait of the paper's
# iCub experiments; CoM height = the home posture's (0.530 m, computed by `dcmwalk robot check icub_v2_5`).
planner:
  com_height: 0.53
  # The CoM heights iCub walks at with this gait (a lower or higher planner.com_height is refused). Measured with
  # `dcmwalk robustness --param planner.com_height` (2 m at 0.2 m/s, nominal, seeds 0/1, mpc+position and
  # instantaneous+position, with the CoM height transition): 0.52-0.56 m walked; 0.51 m falls at 0.72-0.77 m and
  # 0.57 m at 0.65-0.88 m (0.56 m no longer walks: see below). Below, the trailing leg's ankle pitch reaches its
  # -35 deg limit (URDF; -23 deg at home, 0.530 m) before the foot lifts and the base tilts (log of --set
  # planner.com_height=0.50).
  com_height_min: 0.52
  com_height_max: 0.55
  # The gait limits iCub walks with (a value beyond is refused), measured with `dcmwalk robustness` (2 m at 0.2 m/s,
  # nominal, seeds 0/1, the four architectures; runs/robustness_before2) on the builds of 18:55 and 19:17, 15 Dec 2026
  # (the same outcome in every walk of the sweep). CoM height 0.56 m fell in every architecture (0.32-2.11 m), 0.55 m
  # walks in all but instantaneous+velocity seed 0. A swing apex of 5 cm and more fell in every architecture (but
  # instantaneous+velocity seed 0 at 5 cm): the velocity-controlled ones reach the trailing ankle's -35 deg pitch
  # limit at lift-off (mpc+velocity, 5 cm: -36.3 deg commanded at the first lift-off, 2.66 s), the position-controlled
  # ones tip the stance foot onto its toe (pitch 3 -> 10 deg in single support from the 4th step, the DCM 5 cm ahead
  # of its plan; log of mpc+position, 5 cm); 4 cm walks in all but mpc+velocity. A double support of 0.4 fell in all
  # but instantaneous+position, 0.5 and more in all: the robot rocks sideways on both feet (feet rolling together
  # +-2.5 deg, contacts alternating) until it falls (mpc+position, 0.4: at 6.2 s); 0.35 walks in all but
  # instantaneous+velocity. Steps with step_duration_min 0.35 s (0.45 s nominal) fell in every architecture; 0.45 s
  # (0.55 s nominal) walks in all but instantaneous+velocity, 0.40 s in the position-controlled ones only. With
  # foot_cop.enabled (off by default) mpc+position and instantaneous+position walked 5 cm, a double support of 0.4,
  # 0.45 s steps and 0.56 m (seeds 0 and 1; 7 cm and 0.5 still fell).
  # Relaxed in session 5 (15 Dec 2026) by the architecture presets' angular momentum task (velocity-controlled
  # architectures) and foot CoP control (position-controlled ones), measured with `dcmwalk robustness` (2 m at
  # 0.2 m/s, nominal, seeds 0/1, the four architectures, build/hrobustwt; runs/robustness_s5_after): a double
  # support of 0.4 and 0.45 s steps with step_duration_min 0.35 s walk in every architecture, and a 4 cm swing
  # (`--param planner.swing_height --values 0.04 0.05`; 5 cm in all but instantaneous+velocity, which fell at
  # 0.95 / 0.62 m). With the bounds lifted (runs/robustness_s5_nobounds, before mpc+velocity's toe-down) a double
  # support of 0.5 fell in every architecture, and the CoM bounds stay: 0.51 m fell in every architecture, 0.56 m
  # in instantaneous+velocity seed 0 (0.92 m).
  swing_height_max: 0.04
  double_support_ratio_max: 0.4
  step_duration_shortest: 0.35
  step_length_max: 0.20
  step_length_backward_max: 0.18
  step_width_min: 0.14
  step_width_nominal: 0.16
  step_yaw_max_deg: 15.0
  step_duration_min: 0.55
  step_duration_max: 0.75
  step_duration_nominal: 0.65
  swing_height: 0.02
scenario:
  push_body: chest
# Per-architecture settings of iCub (above data/architectures/<type>_<mode>.yaml), robot-specific because the
# angular momentum task's weight is in s^2/(kg^2 m^4) of this robot: on Talos the same task made both
# velocity-controlled architectures fall within 1.1 s in 78 of 84 grid results each (dcmwalk robustness --robot
# talos, seeds 0-1, build/hrobustwt).
architectures:
  # Centroidal angular momentum task on the pitch axis (wholebody/qp_ik.hpp, as in presets/fast_gait.yaml; the off
  # switch: wholebody.angular_momentum_weight=0). Why: this IK is evaluated at the measured state, and the swing leg's
  # momentum, which the LIP ignores, pitched the base by up to 3.4 deg every step of the plain walk (0.4-0.6 deg in
  # the position-controlled architectures). A step a little longer, faster, turning or at another CoM height made
  # that a pitching of the whole robot at the step frequency which grew until it fell. Log of
  # instantaneous+velocity at 0.215 m/s, seed 0 (ground truth): base pitch +4.4, -4.5, +6.0, -21 deg on consecutive
  # steps, the true CoP 15-24 cm behind the desired ZMP in double support, the landing foot 5-8 mm short of the floor;
  # the trailing ankle stayed above its -35 deg limit (-32.7 deg) until the fall. With the task the arms and the trunk
  # take the swing leg's momentum: on that walk the base pitches at most 0.8 deg, and it walks.
  # The roll axis too, at twice the pitch factor (angular_momentum_axes [2, 1, 0]; session 6; the pitch-only task of
  # session 5: [0, 1, 0]). Why: sideways pushes out over the stance foot (single support, right) and onto the foot
  # that has just landed (double support, left) were the weakest cells, 2-3.5 N s. Log of mpc+position, 4 N s right
  # in single support, seed 0 (ground truth): the push puts the true CoP on the stance foot's outer edge within
  # 0.1 s and the foot rolls onto it, up to 3 deg; the swing foot then hovers 7-9 mm above the floor through the
  # double support (its touchdown 0.2 s late), the ZMP stays on the rolled foot's edge and the DCM runs 7 cm past
  # the new foot's outer edge; the next steps rock from edge to edge until the fall. With the roll axis weighted the
  # arms and
  # the trunk take the roll momentum that rocks the robot about the foot edge. Measured on one build (HEAD 35f200d
  # + this change, iCub, nominal; `dcmwalk pushes --arch A --phase single_support --phase double_support --seeds 2
  # --jobs 2`, with --set wholebody.angular_momentum_axes=[0,1,0] for before; runs/pushes_s6_roll_before, _after),
  # largest impulse survived [N s], forward / backward / left / right:
  #   mpc+velocity           single support 8.5 / 9.5 / 6.5 / 2.0 -> 11.0 / 10.0 / 7.5 / 6.0,
  #                          double support 10.5 / 11.0 / 3.5 / 10.0 -> 12.0 / 13.5 / 7.0 / 9.5;
  #   instantaneous+velocity single support 8.5 / 9.0 / 2.5 / 2.5 -> 12.5 / 11.5 / 5.0 / 5.5,
  #                          double support 10.0 / 9.5 / 3.0 / 8.5 -> 10.5 / 14.0 / 7.0 / 12.0
  # (the LIP capture bound of the single-support right cell is 11.5 N s, of double support left 18.4: hbound,
  # docs/pushes.md). [1, 1, 0] gave the same within one bisection step in every cell (HEAD 9911310) and cost a
  # little less in the plain walks below.
  # Plain walks (dcmwalk walk --speed 0.2 --distance 2 / 10, seeds 0-1), [0, 1, 0] -> [2, 1, 0]: all walk;
  # mpc+velocity 10 m: DCM error max (estimator frame) 1.57 / 1.34 -> 1.56 / 1.46 cm, ground truth 6.53 / 6.73 ->
  # 5.98 / 6.01 cm, against the stance foot (dcm_error_stance_true_max_m) 1.37 / 1.32 -> 1.50 / 1.44 cm, ZMP
  # error RMS 3.56 / 3.52 -> 3.49 / 3.48 cm; instantaneous+velocity 10 m: DCM error max 2.99 / 3.00 -> 3.30 / 3.30
  # cm, ground truth 7.80 / 7.85 -> 6.74 / 6.83 cm, against the stance foot 1.06 / 1.01 -> 1.16 / 1.12 cm, ZMP error
  # RMS 4.35 / 4.32 -> 4.44 / 4.44 cm, CoM error max 0.18 -> 0.27 / 0.28 cm (losses of 1-3 mm; the 2 m walks alike).
  # mpc+velocity then survives 6-7.5 N s to the left in single support without step adjustment (seeds 0-1).
  # Standing (the same command, --phase standing): mpc+velocity 12.0 / 12.0 / 17.0 / 16.5 -> 12.0 / 12.0 / 17.0 /
  # 15.0 (a loss to the right), instantaneous+velocity 12.0 / 12.0 / 17.0 / 17.0 -> 12.0 / 12.0 / 18.0 / 18.0.
  # The roll axis is not in the position-controlled architectures: there (weight 50, [1, 0, 0], HEAD 9911310) it
  # gained 1-2 N s in the same two cells and lost 0.5-1 N s in three others, and every plain walk's estimator-frame
  # DCM and ZMP errors grew by 2-6 mm (docs/pushes.md, session 6). They have the pitch axis since session 7 (below).
  mpc_velocity:
    # Measured on one build (build/hrobustwt, HEAD effd96b + 9eb4d66, iCub, nominal), HEAD's data -> these settings:
    #   dcmwalk robustness --jobs 2 (seeds 0-1; runs/robustness_s5_before, runs/robustness_s5_after): this
    #   architecture's results not as expected 6 -> 0 (CoM 0.54 m, 0.215 m/s, 27 deg/s walk);
    #   plain walks (dcmwalk walk --speed 0.2 --distance 10, seeds 0 / 1): DCM error max in the estimator frame
    #   2.34 / 2.41 -> 1.57 / 1.34 cm (the task alone: 1.71 / 1.57), in ground truth against the stance foot
    #   (dcm_error_stance_true_max_m) 2.61 / 2.78 -> 1.37 / 1.32 cm, ground truth 6.59 / 7.19 -> 6.53 / 6.73 cm; ZMP
    #   error RMS 4.71 / 4.72 -> 3.56 / 3.52 cm; pushes in single support (dcmwalk pushes --phase single_support
    #   --seeds 2, largest impulse survived [N s], forward / backward / left / right; runs/pushes_s5_presets_before,
    #   _after): 2.5 / 7.0 / 6.0 / 1.5 -> 8.5 / 9.5 / 6.5 / 2.0.
    wholebody:
      angular_momentum_weight: 50
      angular_momentum_axes: [2, 1, 0]
      # The hip strategy while standing, as in mpc_position below (there gain 6, here 3 and at most 3 kg m^2/s: gain
      # 6 / max 5 gave 12.5 / 12.5 / 17.0 / 18.5 N s standing), with its momentum returning to 0 twice as fast
      # (angular_momentum_dcm_decay 0.15 s; off: wholebody.angular_momentum_dcm_gain=0; session 8, docs/pushes.md).
      # Why the faster decay: at 0.3 s a 13 N s backward push (seed 0) was held with the pelvis pitched back
      # 24-27 deg for 0.55 s, the recovery step fired from there and the robot fell; at 0.15 s seeds 0-1 stand
      # without a step, forward and backward. Measured on one build (`dcmwalk pushes --arch mpc+velocity --phase
      # standing --seeds 2`, iCub, nominal), off -> on, N s forward / backward / left / right: 12.0 / 13.0 / 17.0 /
      # 18.5 -> 13.0 / 13.0 / 18.0 / 19.0 (decay 0.3: 13.0 / 12.5 / 17.5 / 18.5; 13 N s forward, seeds 0-1, with
      # deadband 0.03 backward seed 1 fell, with decay 1.0 forward seed 1 and backward seed 0 fell).
      angular_momentum_dcm_gain: 3
      angular_momentum_dcm_phases: standing
      angular_momentum_dcm_decay: 0.15
      # The lateral hip strategy while walking on the pivot the MPC plans past the stance edge, as in mpc_position
      # below (cmp, margin 0.03 m while the DCM is outward of the stance sole, lead 0.02 m; session 10, docs/pushes.md;
      # off: wholebody.angular_momentum_dcm_lateral_gain=0). The lateral gain 3 equals the gain above, so standing is
      # unchanged. Measured on one build (5760358, iCub, nominal, ground truth; off = these four lines out),
      # `dcmwalk pushes --arch mpc+velocity --seeds 2`, N s forward / backward / left / right: standing 13.0 / 12.5 /
      # 18.0 / 19.0 either way; single support 11.5 / 14.0 / 16.0 / 7.5 -> 11.5 / 14.0 / 14.5 / 8.0 (left with
      # `--seeds 4`: 11.5 -> 14.5, the 2-seed 16.0 is scatter); double support 13.5 / 16.0 / 8.0 / 14.5 -> 13.5 / 16.0
      # / 9.0 / 14.5 (left with `--seeds 4`: 8.0 -> 9.0); single support right with `--seeds 4` 7.5 either way; plain
      # walks (0.2 m/s, 2 m and 10 m, seeds 0-1) log.csv byte-identical; robustness 0 of 84 not as expected; Table I
      # 0.553 m/s as before.
      angular_momentum_dcm_lateral_gain: 3
      angular_momentum_dcm_lateral_walking: cmp
      angular_momentum_dcm_lateral_cmp_margin: 0.03
      angular_momentum_dcm_lateral_capture_lead: 0.02
      angular_momentum_dcm_lateral_cmp_outward: true
      # The IK evaluated at the measured state moved on by its last solution over one tick, a predictor of the plant's
      # one-tick actuation delay (wholebody.predict_ticks, session 11, qp_ik.hpp "Delay prediction"; off:
      # --set wholebody.predict_ticks=0). Measured on one build (622957a + 71ea2b5's predictor, iCub, nominal, ground
      # truth; docs/pushes.md "Session 11: the path from the desired ZMP to the true CoP"), off -> on: `dcmwalk pushes
      # --arch mpc+velocity --seeds 2`, N s forward / backward / left / right: standing 13.0 / 12.5 / 18.0 / 19.0 ->
      # 13.0 / 13.0 / 19.5 / 19.5; single support 11.5 / 14.0 / 14.5 / 8.0 -> 12.5 / 15.5 / 16.5 / 8.0; double support
      # 13.5 / 16.0 / 9.0 / 14.5 -> 14.5 / 16.0 / 10.5 / 10.5 (8 cells up, 1 down; walking cells at 10 N s or more 6 ->
      # 7 of 8; double support left with --seeds 4 9.0 -> 10.5). The loss, double support right 14.5 -> 10.5, is real
      # (10-15 N s, seeds 0-3: 20 -> 7 of 24 survived) and is this architecture's without the delay (the plant's delay
      # off, predictor off: 10.5 too); the standing recovery step without the hip strategy (backward 12-14 N s, seeds
      # 0-3) saves 11 -> 7 of 20. Plain walks (0.2 m/s, seeds 0-1): ZMP error RMS (estimator frame) 2.9 -> 2.0 cm (2 m)
      # and 3.5 -> 2.4 cm (10 m); 10 m, seeds 0 / 1 (the lead, on a build of 8389e2e): DCM error max, estimator frame
      # 1.56 / 1.46 -> 1.22 / 1.20 cm, ground truth 5.98 / 6.01 -> 5.69 / 5.48, against the true stance foot 1.50 /
      # 1.44 -> 1.16 / 1.11; CoM error max, estimator frame 0.42 / 0.41 -> 0.55 / 0.55, ground truth 5.16 / 5.12 ->
      # 5.32 / 5.12; drift 4.85 / 4.88 -> 4.96 / 4.83. Robustness 0 of 84 not as expected; Table I 0.553 -> 0.584 m/s. Not on every tick in instantaneous_velocity (6 cells up, 3 down there,
      # single support right 7.5 -> 6.5 on seeds 0-3): there in walking double support only (below); not measured on
      # Talos.
      predict_ticks: 1
      # Left OFF (session 12's lead turned it back off after the measurement at the end of this comment): with it,
      # once the lateral hip strategy has acted, the posture task brings the trunk and arms back at 0.5 rad/s at most
      # (wholebody.angular_momentum_dcm_lateral_return_rate, session 12, docs/pushes.md "Session 12: the rebound
      # after a push out over the stance foot"; on: --set wholebody.angular_momentum_dcm_lateral_return_rate=0.5):
      # after a push out over the stance foot the trunk's return from its -30 deg roll at the posture gain (2.5
      # rad/s) handed its momentum back while the retargeted swing landed, and the robot rebounded over the left
      # foot. Measured on one build (ea49f94, iCub, nominal, ground truth), off -> on: single support right, seeds
      # 0-7, 40 / 41.25 / 42.5 / 45 N x 0.2 s survived 8 / 0 / 0 / 0 -> 8 / 4 / 5 / 0 of 8 (0.25 rad/s: 6 / 3 / 6 at
      # the first three, 0.1: 8 / 2 / 4 / 0); the cell with `--seeds 4` and `--seeds 8` 8.0 either way (a seed falls
      # at 41.25 N); `dcmwalk pushes --arch mpc+velocity --seeds 2`, N s forward / backward / left / right: standing
      # 13.0 / 13.0 / 19.5 / 19.5 -> 13.0 / 13.0 / 19.5 / 19.0 (right with `--seeds 4`: 19.0 either way); single
      # support 12.5 / 15.5 / 16.5 / 8.0 -> 12.5 / 15.5 / 16.5 / 8.5; double support 14.5 / 16.0 / 10.5 / 10.5 ->
      # 14.5 / 16.5 / 10.5 / 10.5 (backward with `--seeds 4`: 16.0 either way); plain walks (0.2 m/s, 2 m and 10 m,
      # seeds 0-1) log.csv byte-identical (the strategy never acts); robustness 0 of 84 not as expected; Table I
      # 0.584 m/s as before. Not set in mpc_position: seeds 0-7 at 35-40 N, 13 -> 14 of 40 survived (0.25, 0.5, 1.0).
      # Why off: it costs fast walking, where the lateral hip strategy acts. Table I seeds 2-3 (`dcmwalk benchmark
      # --workers 1 --seeds 2 --seed 2 --v-min 0.35`, build of e7ed4ce) 0.600 -> 0.584 m/s: seed 3 at 0.600 m/s falls
      # at 8.4 s (2.3 m) with it, walks the 10 m with it at 0; seeds 4-7 at 0.600 m/s (`dcmwalk walk --preset
      # fast_gait --speed 0.6 --distance 10`) walk 3 of 4 at 0, 0 of 4 at 0.5 (falls at 2.5-3.2 m). The pushes
      # gain is past the cell's limit (more seeds survive 41-43 N), not in the limit (8.0 on 4 and 8 seeds).
      angular_momentum_dcm_lateral_return_rate: 0
    # Toe-down pitch of the rising swing foot, as in the position-controlled presets (planner.swing_pitch_ratio; off:
    # 0): it relieves the trailing ankle at lift-off. Without the task above it made this architecture fall more often
    # (see data/architectures/mpc_position.yaml); with it, a 4 cm swing (2 m at 0.2 m/s, seeds 0-1) fell at
    # 0.90 / 0.69 m without the toe-down and walks with it (5 cm too).
    planner:
      swing_pitch_ratio: 0.5
    # A touchdown delayed by delay_max at most in all (step_adjustment.delay_from_first_plan, session 9; off:
    # --set step_adjustment.delay_from_first_plan=false). Why: after a push to the left in double support the DCM sits
    # just inside the left sole's edge through the next swing, the right step is at the no-crossing bound
    # (width_min), and each retarget buys a little of the lateral DCM offset it cannot reach with a later touchdown,
    # counted from the plan in force: 7 N s, seed 0, the right foot landed 0.22 s late and 24 cm ahead of the left
    # foot and the robot fell; with the bound 0.09 s late, 16 cm ahead, and it walks on. Measured on one build
    # (ff3e0d4 + this, nominal; `dcmwalk pushes --arch mpc+velocity --seeds 2 --jobs 2`, off -> on, N s forward /
    # backward / left / right; runs/pushes_s9_mpc_ds_left, docs/pushes.md session 9 "double support left in the MPC
    # architectures"): standing 13.0 / 12.5 / 18.0 / 19.0 either way; single support 11.5 / 13.5 / 16.0 / 6.5 ->
    # 11.5 / 14.0 / 16.0 / 7.5; double support 13.5 / 16.0 / 6.5 / 14.5 -> 13.5 / 16.0 / 8.0 / 14.5 (3 cells gain,
    # none loses; on e17a7c3 + this: single support right 7.0 -> 7.5, double support left 6.5 -> 8.0, none lost).
    # Plain walks (2 m and 10 m at 0.2 m/s, seeds 0-1): no step adjusted, log.csv byte-identical. Robustness
    # (`dcmwalk robustness --arch mpc+velocity --jobs 1`): 0 of 84 not as expected. Table I (fast_gait: step
    # adjustment off, the flag not read) 0.553 m/s as before. Not in mpc_position (below). Not measured on Talos.
    step_adjustment:
      delay_from_first_plan: true
    # Not step timing (step_timing.enabled stays false here): re-measured in session 10 with inward_only (which
    # kept mpc+position's backward cells), on one build (47eca1b + session 10's lift-off fields, off; `dcmwalk pushes
    # --arch mpc+velocity --arch instantaneous+velocity --phase single_support --phase double_support --seeds 2 --jobs
    # 1`, off -> `--set step_timing.enabled=true --set step_timing.inward_only=true`, N s forward / backward / left /
    # right): single support 11.5 / 14.0 / 16.0 / 7.5 -> 11.5 / 13.5 / 11.5 / 7.0, double support 13.5 / 16.0 / 8.0
    # / 14.5 -> 13.0 / 16.0 / 8.0 / 14.0 (5 cells lose, none gains); single support right on seeds 0-3 (6.5-9.0 N s,
    # 24 runs) 12 -> 8 survived. Why (8.0 N s right in single support, seed 0, log.csv): the estimate the capture test
    # reads drifts by +3.4 cm through the double support (the anchor on the landed left foot, rolled 3.5 deg), so the
    # right foot lifts with the true DCM 1.8 cm outside the left sole that the estimate has 0.8 cm inside
    # (docs/pushes.md, session 10).
  instantaneous_velocity:
    # Measured on one build (build/hrobustwt, HEAD effd96b + 9eb4d66, iCub, nominal), HEAD's data -> these settings:
    #   dcmwalk robustness --jobs 2 (seeds 0-1; runs/robustness_s5_before, runs/robustness_s5_after): this
    #   architecture's results not as expected 17 -> 0 (CoM 0.52-0.55 m, 3 cm swing, 0.55 s steps, 0.215 m/s,
    #   10-27 deg/s walk);
    #   plain walks (dcmwalk walk --speed 0.2 --distance 10, seeds 0 / 1): DCM error max in the estimator frame
    #   3.54 / 3.88 -> 2.99 / 3.00 cm, in ground truth against the stance foot (dcm_error_stance_true_max_m)
    #   2.50 / 2.68 -> 1.06 / 1.01 cm; ZMP error RMS 5.95 / 6.44 -> 4.35 / 4.32 cm. The ground-truth DCM error
    #   max, which the odometry drift dominates, rose 5.35 / 7.59 -> 7.80 / 7.85 cm (drift_true_m 4.02 / 6.31 -> 7.10 /
    # 7.12 cm);
    #   pushes in single support (dcmwalk pushes --phase single_support --seeds 2, largest impulse survived [N s],
    #   forward / backward / left / right; runs/pushes_s5_presets_before, _after): 1.5 / 7.0 / 3.5 / 1.5 -> 8.5 / 9.0 /
    #   2.5 / 2.5 (to the left 1 N s worse).
    # No toe-down swing pitch here (planner.swing_pitch_ratio stays 0): with 0.5, 0.35 or 0.25 on top of the task a
    # 5 cm swing walks, but 27 deg/s falls (seed 0, at 0.86 / 0.48 / 0.62 m); without it 4 cm walks and 5 cm falls
    # (0.95 / 0.62 m), hence iCub's planner.swing_height_max = 0.04 m.
    wholebody:
      angular_momentum_weight: 50
      angular_momentum_axes: [2, 1, 0]
      # Built and off (session 13; on: --set wholebody.predict_ticks=1 --set wholebody.predict_phases=walking_double_support
      # --set estimation.tilt_correction_edge=true): the IK's delay predictor only while a plan runs with both
      # feet in contact (wholebody.predict_phases: walking_double_support; qp_ik.hpp "Delay prediction"), with the
      # tilt correction leaving out a foot on its sole's edge (estimation.tilt_correction_edge, session 11). Session
      # 13, docs/pushes.md "Session 13: double support left in the instantaneous architectures". Why it was built: the predictor everywhere took the
      # push out over the next stance foot (double support left) up, but cost the push out over the stance foot
      # (single support right); the part it buys is its action in double support, the part that costs is its action
      # in single support and a tilt correction that takes the pushed, rolled feet for flat. Measured on one build
      # (1e79918 + the gate, iCub, nominal, ground truth; survived of 8 seeds (0-7) at each impulse, 0.2 s push):
      #   double support left 8 / 8.5 / 9 / 9.5 / 10 / 10.5 N s: off 8 / 6 / 1 / 0 / 0 / 0, predictor everywhere
      #   8 / 8 / 8 / 2 / 0 / 0, this 8 / 8 / 8 / 7 / 6 / 0; single support right 6.5 / 7 / 7.5 / 8 / 8.5 N s: off
      #   8 / 8 / 8 / 6 / 0, predictor everywhere 8 / 6 / 0 / 0 / 0, this 8 / 8 / 8 / 8 / 0.
      #   `dcmwalk pushes --arch instantaneous+velocity --jobs 1`, N s forward / backward / left / right, off -> this:
      #   standing 12.0 / 12.0 / 17.0 / 18.5 -> 11.5 / 11.5 / 18.5 / 18.0; single support 13.0 / 12.5 / 12.5 / 8.0 ->
      #   12.0 / 12.5 / 16.0 / 8.0; double support 12.5 / 16.0 / 8.0 / 16.0 -> 13.0 / 14.5 / 9.0 / 18.0 (seeds 0-3:
      #   double support left 8.0 -> 9.0, single support right 7.5 -> 8.0, standing forward / backward 12.0 / 12.0 ->
      #   11.5 / 11.5; gated to the plan's double support standing too, 10.5 / 11.0). Plain walks (0.2 m/s, seeds
      #   0-1, estimator frame): all walk, none adjusts a step; ZMP error RMS 2.76-2.77 -> 2.54-2.56 cm (2 m), 3.36-3.37
      #   -> 3.09-3.11 cm (10 m); DCM error RMS 0.38 -> 0.45 cm (2 m), 0.46 -> 0.54-0.55 cm (10 m); DCM error max 1.30-
      #   1.31 -> 1.30-1.35 cm; CoM error max 0.26-0.27 -> 0.32-0.34 cm; ground truth over 10 m: DCM error max 6.61 /
      #   6.64 -> 6.77 / 6.26 cm, drift 5.88 / 5.89 -> 6.01 / 5.46 cm. `dcmwalk robustness --arch
      #   instantaneous+velocity --jobs 1`: 0 of 84 not as expected. Table I (`dcmwalk benchmark --workers 1 --seeds 2
      #   --v-min 0.35`): 0.522 m/s either way (seeds 2-3: 0.537 either way).
      # Why it is off: with the edge-aware tilt correction the 2 deg IMU bias step of test_faults.py (a long test,
      # `--set scenario.faults.imu_bias_step_time=4`, 2 m at 0.2 m/s) falls on seed 1 at 0.80 m and walks 1.71 m of 2 on
      # seed 0 (the same with the correction alone: falls at 0.73 / 0.64 m); the defaults walk 1.99 m on both. Without
      # that correction the predictor in double support costs single support right 8.0 -> 7.0 N s (`dcmwalk pushes
      # --arch instantaneous+velocity --jobs 2 --set estimation.tilt_correction_edge=false`, seeds 0-1; double support
      # left 8.5), so neither is on.
    # Desired ZMP clamped into the support polygon, 2 cm inside its edges (dcm_controller.instantaneous.clamp_to_polygon
    # with the integral's anti-windup, swing_zmp.polygon_margin; the margin acts only through the clamp here, at most
    # half the centroid's distance to an edge, so 1.8 cm across iCub's 7.2 cm sole). Why: at the speed limit eq. 7's
    # output left the stance sole on 35-48 % of the ticks, by up to 19-29 cm (Table I trials at 0.444 m/s, seeds 0-1,
    # log.csv against the estimated stance foot). Measured on one build (1fc9b05, iCub, nominal; the off switch:
    # --set dcm_controller.instantaneous.clamp_to_polygon=false):
    #   Table I (`dcmwalk benchmark --workers 1 --seeds 2 --v-min 0.35 --arch instantaneous+velocity`, fast_gait):
    #   off / clamp on the whole sole / clamp with 1 cm / with 2 cm margin: 0.444 / 0.444 / 0.444 / 0.459 m/s (seeds
    #   0-1); off / 2 cm on seeds 2-3: 0.444 / 0.459. At 0.444 m/s the clamp on the whole sole lowers the estimated DCM
    #   error max 12.2 -> 9.8 cm, the true drift 19 -> 10 cm, but it puts the desired ZMP on (within 5 mm of) the
    #   sole's edge on 43-45 % of the single-support ticks (off 52-53 %, 2 cm margin 3-5 %). For
    #   instantaneous+position the clamp costs a bisection step on seeds 0-1 (0.459 -> 0.444; 0.459 with the 2 cm
    #   margin; seeds 2-3: 0.475 off and with 2 cm), so it stays off there.
    #   Pushes (`dcmwalk pushes --arch instantaneous+velocity --seeds 2 --jobs 2`, fwd/bwd/left/right N s), off -> 2 cm:
    #   single support 12.5/11.5/5.0/5.5 -> 13.0/12.5/6.5/5.0, double support 10.5/14.0/7.0/12.0 -> 12.0/14.5/6.0/13.0,
    #   standing 12/12/18/18 -> 12/12/17.5/18 (three cells lose one or two 2.5 N bisection steps, six gain).
    #   Plain walks (0.2 m/s, 2 m and 10 m, seeds 0-1): all walk; DCM error max (estimator) 3.30 -> 3.20/3.22 cm, true
    #   stance-frame DCM max 1.16/1.12 -> 1.17/1.13 cm, drift 5.9 cm unchanged (the clamp acts on 7-11 % of the ticks).
    #   Talos (2 m, seeds 0-1): both walk; seed 1's true DCM error max 1.99 -> 2.27 cm, seed 0 unchanged.
    # In this robot file, not in data/architectures/instantaneous_velocity.yaml: on Talos the same setting made
    # the robustness grid's 0.345 m/s walk fall for both seeds (at 2.70 / 2.30 m; `dcmwalk robustness --robot talos
    # --arch instantaneous+velocity`, a build of 5640094), where without it the grid has 0 of 336 not as expected.
    dcm_controller:
      instantaneous:
        clamp_to_polygon: true
    swing_zmp:
      polygon_margin: 0.02
    # The gyro's rate through the joint velocities' 7 Hz low-pass (estimation.joint_velocity_cutoff_gyro; session 9,
    # docs/pushes.md; off: --set estimation.joint_velocity_cutoff_gyro=false). Why: with the stance foot still the CoM
    # velocity is a base-rotation term (gyro x lever) plus a joint term that cancel for a rotation about the foot;
    # with the joint term alone lagged, the pelvis rocking at each lift-off (1.5 deg in 0.08 s) put the estimated DCM
    # up to 5-6 cm off the true one on single ticks (CoM height 0.52 m, seed 0; log.csv, ground truth from
    # com_*_true). Measured on one build (2 m and 10 m at 0.2 m/s, seeds 0-1, the CoM-velocity part of the
    # estimated DCM against the truth's, off -> on): RMS 0.67-0.79 / 0.62-0.72 -> 0.18-0.21 / 0.34-0.39 cm (x / y),
    # max 2.4 / 1.8 -> 0.75 / 0.82 cm; the estimator-frame DCM error max 3.20 / 3.22 -> 1.31 / 1.30 cm, RMS 0.88 ->
    # 0.38 cm (2 m) and 1.09 -> 0.46 cm (10 m); ZMP error RMS 3.43 -> 2.76 and 4.20 -> 3.37 cm; the ground-truth DCM
    # error max 2.01 / 2.04 -> 1.92 / 1.95 and 6.70 / 6.80 -> 6.61 / 6.64 cm (drift unchanged, 5.9 cm over 10 m).
    # Step adjustment for outward steps only, as in instantaneous+position (below), with the retarget within 45 deg
    # of the outward direction (step_adjustment.outward_cone_deg; off: --set step_adjustment.enabled=false). In
    # session 8 the robustness grid fell 6 times with outward_only here: the estimate's noise above fired 108
    # adjustments in 52 plain walks (17 and a fall in the CoM height 0.52 m seed-0 walk); with the gyro filtered,
    # none fire and the grid is all as expected (`dcmwalk robustness --arch instantaneous+velocity --jobs 1`, 0 of
    # 84; with the filter off on the same build 86 adjustments, 3 falls). Measured on one build (`dcmwalk pushes
    # --arch instantaneous+velocity --seeds 2 --jobs 2`, N s forward / backward / left / right; before = both
    # switches off, gyro = the filter alone; runs/pushes_s9_ivel_*), before -> gyro -> this:
    #   standing       12.0 / 12.0 / 17.5 / 18.0 in all three;
    #   single support 13.0 / 12.0 / 9.0 / 8.0 -> 13.0 / 12.0 / 9.0 / 7.5 -> 13.0 / 12.5 / 12.5 / 8.0;
    #   double support 13.0 / 15.5 / 7.5 / 13.5 -> 12.5 / 16.0 / 8.0 / 14.0 -> 12.5 / 16.0 / 8.0 / 16.0
    # (5 cells gain, single support left +3.5 to the issue's 10; double support forward loses 0.5, also with 4
    # seeds: 13.0 -> 12.5). With the cone at 90 (any outward part): single support backward 13.0, double support
    # forward 12.0 (a 12.5 N s forward push, seed 1, retargets the next swing 9 cm back and 4.5 cm out and falls);
    # with standing_recovery on (its default) standing right 16.0. Plain walks (2 m and 10 m, seeds 0-1): no step
    # adjusted, log.csv byte-identical to the filter alone. Table I (fast_gait: no step adjustment, no joint
    # velocity filter) 0.522 m/s unchanged. Not measured on Talos (hence this file). The filter is not in
    # instantaneous+position (same 7 Hz joint filter): there it gained 2 pushes cells by 0.5 N s and lost 3 by 0.5,
    # and the plain walks' ground-truth DCM max grew 1-4 mm (docs/pushes.md, session 9).
    estimation:
      joint_velocity_cutoff_gyro: true
    step_adjustment:
      enabled: true
      outward_only: true
      outward_cone_deg: 45
      standing_recovery: false
    # Not step timing (off here): re-measured in session 10 as in mpc_velocity above (inward_only, the same build
    # and command): single support 13.0 / 12.5 / 12.5 / 8.0 either way, double support 12.5 / 16.0 / 8.0 / 16.0 ->
    # 12.5 / 16.0 / 8.0 / 14.5 (right loses 1.5); single support right on seeds 0-3 (7.0-9.5 N s) 11 of 24 either way.
  # The position-controlled architectures: the same task on the pitch axis alone (session 7; the off switch:
  # wholebody.angular_momentum_weight=0; presets/fast_gait.yaml, hence Table I, had it already). Why: a forward push
  # in single support puts the stance foot on its toe. Log of mpc+position, 5 N s forward in single support, seed 0
  # (ground truth): the true CoP reaches the stance toe 40 ms into the push and stays there to the touchdown (0.34 s),
  # the stance foot pitches onto it by 2.4 deg and the whole robot with it (the IK's model keeps the foot flat); while
  # the foot is pitched the CoP cannot leave the toe, so when the desired ZMP moves back the DCM overshoots to 4.3 cm
  # behind its plan at the touchdown, the landing foot and the next ones hover and the robot falls 2 s later. In the
  # position IK the task takes the swing leg's pitch momentum with the trunk and the arms (torso pitch -6 to +4 deg per
  # step): the same push keeps the stance foot within 0.2 deg of flat and the DCM within 1.3 cm (docs/pushes.md,
  # session 7). Measured on one build (HEAD 57747c8, iCub, nominal; `dcmwalk pushes --arch mpc+position --arch
  # instantaneous+position --seeds 2`, off = this build with wholebody.angular_momentum_weight=0), largest impulse
  # survived [N s], forward / backward / left / right, off -> on:
  #   mpc+position           single support 4.0 / 9.0 / 6.0 / 3.5 -> 9.0 / 11.5 / 6.0 / 4.0,
  #                          double support 7.0 / 9.0 / 5.5 / 8.0 -> 9.5 / 9.0 / 6.5 / 9.5, standing 11.0 / 11.5 / 16.5 ->
  #                          11.5 / 11.5 / 16.5 (forward / backward / left);
  #   instantaneous+position single support 3.5 / 8.5 / 3.5 / 2.0 -> 8.0 / 8.5 / 4.0 / 2.5,
  #                          double support 6.5 / 9.0 / 4.5 / 8.0 -> 9.0 / 9.0 / 4.5 / 9.5
  # (no cell loses; weight 25 and 100 gave the same within one bisection step or two, with 25 weaker forward).
  # Plain walks (dcmwalk walk --speed 0.2 --distance 2 / 10, seeds 0-1), off -> on: all walk; 10 m, seeds 0 / 1:
  # mpc+position DCM error max (estimator frame) 1.38 / 1.38 -> 1.48 / 1.47 cm, RMS 0.70 -> 0.62 / 0.61 cm, against
  # the stance foot in ground truth (dcm_error_stance_true_max_m) 1.43 / 1.45 -> 1.50 / 1.49 cm, ZMP error RMS
  # 3.06 / 3.08 -> 2.28 / 2.40 cm; instantaneous+position 1.46 / 1.50 -> 1.44 / 1.48, RMS 0.68 -> 0.59, stance
  # 1.49 / 1.57 -> 0.88 / 0.88, ZMP RMS 3.24 / 3.30 -> 2.31 / 2.38 cm. Losses: the ground-truth DCM error max, which
  # the odometry drift dominates, 9.25 / 9.33 -> 11.03 / 11.24 and 9.76 / 9.84 -> 10.81 / 10.95 cm (drift_true_m
  # 8.3 / 8.4 -> 10.1 / 10.3 and 9.0 / 9.1 -> 10.4 / 10.5 cm), and mpc+position's estimator-frame DCM max +1 mm.
  # The lateral hip strategy in both (session 8; wholebody/qp_ik.hpp; off:
  # wholebody.angular_momentum_dcm_lateral_gain=0): while the lateral DCM error exceeds 2 cm the roll axis gets a
  # factor (4, ramped in with the momentum) and a roll momentum that moves the centroidal moment pivot past the CoP
  # by 3 times the excess: the trunk leans into the push (torso roll up to its 30 deg limit), the far arm rises, the
  # rest of the robot rolls back over the stance foot. Why: a push out over the stance foot (single support, right)
  # puts the true CoP on that foot's outer edge 20 ms into the push and the foot rolls onto it (2.9 deg); the single
  # support itself captures the DCM (6 N s, instantaneous+position, seed 0, ground truth: 2.5 cm short of the edge),
  # but at the touchdown it is 9 cm behind its plan, the rolled foot unloads, the CoP goes to the new foot's inner
  # edge and the DCM runs out over the rolled one (docs/pushes.md, session 8). Measured on one build (HEAD 3d7c335 +
  # this change, iCub, nominal; `dcmwalk pushes --arch mpc+position --arch instantaneous+position --seeds 2 --jobs
  # 2`, the gain at 0 -> 3), largest impulse survived [N s]:
  #   instantaneous+position standing left / right 16.5 / 16.5 -> 18.5 / 18.5, single support 6.5 / 5.0 -> 8.0 /
  #                          7.0, double support 6.5 / 12.0 -> 8.5 / 13.5, double support backward 14.0 -> 15.0,
  #                          the other cells unchanged;
  #   mpc+position           (its angular_momentum_dcm_phases: standing holds for this strategy too: standing only,
  #                          on the edge-aware DCM) standing left / right 16.5 / 16.5 -> 18.5 / 18.5, every walking
  #                          run identical (70 of 70). Acting while walking as well (the controller keeping the
  #                          lateral error in every phase, on the same tree) it gained single support backward /
  #                          left / right 14.5 / 13.0 / 6.0 -> 15.0 / 14.0 / 6.5 but lost double support forward /
  #                          backward / left 11.5 / 13.0 / 8.0 -> 11.0 / 11.5 / 7.0 (on 540a5ba, before the step
  #                          adapter's weight_time 0.0003, it had lost none).
  # On the final tree (2194d87 + this change; step timing on in instantaneous+position): instantaneous+position
  # standing left / right 16.5 / 16.5 -> 18.5 / 18.5, single support left / right 6.5 / 5.5 -> 8.0 / 7.5, double
  # support left 8.0 -> 9.0, but double support right 15.0 -> 13.0 and forward 13.5 -> 13.0 (kept: five cells gain,
  # three of them below 10 N s; the two that lose stay above); mpc+position standing left / right 16.5 / 16.5 ->
  # 19.5 / 19.0.
  # On single support right (on 540a5ba, mpc+position / instantaneous+position acting while walking), gain /
  # weight 6 / 4 gave the same as 3 / 4 (6.5 / 7.0), 3 / 1, 3 / 2, 6 / 2, 10 / 4 0.5-1.5 N s less and 3 / 8, 6 / 8
  # 1-3 N s less; a budget on the burst (angular_momentum_dcm_lateral_budget 0.2 / 0.4 kg m^2) lost 0.5-1.5 N s, 0.8
  # as none. Plain walks (0.2 m/s, 2 m and 10 m, seeds 0-1): log.csv identical byte for byte to the gain at 0 (their
  # lateral DCM error stays under 2 cm). Not in the velocity-controlled architectures (their roll axis is weighted
  # already): on 540a5ba, single support left / right, double support left / right, off -> gain 3, weight 0:
  # mpc+velocity 9.0 / 7.0, 7.0 / 9.5 -> 8.5 / 6.0, 7.0 / 11.5, instantaneous+velocity 9.0 / 8.0, 7.5 / 13.5 -> 8.0 /
  # 7.5, 7.0 / 14.5; weight 4 or gain 1.5 lost on the single-support cells too.
  mpc_position:
    wholebody:
      angular_momentum_weight: 50
      angular_momentum_axes: [0, 1, 0]
      # The hip strategy on that task while standing only (angular_momentum_dcm_phases: standing, on the edge-aware
      # DCM, its momentum decaying while a plan runs; off: wholebody.angular_momentum_dcm_gain=0; session 8,
      # docs/pushes.md). Why: a forward standing push beyond the ankles (their LIP bound 11.5 N s) tips both feet
      # onto their toes and the recovery step then starts from a robot pitched 4-8 deg: it fell after the step at
      # 12-13 N s. With the strategy the trunk and the arms take the push's pitch momentum and the robot stands
      # without a step up to 13.5 N s. Measured on one build (`dcmwalk pushes --arch mpc+position --phase standing
      # --seeds 2`, iCub, nominal; off = the gain at 0), N s forward / backward / left / right: 11.5 / 12.5 / 16.5 /
      # 16.5 -> 13.0 / 12.5 / 16.5 / 16.5 at gain 3 (momentum at most 3 kg m^2/s), 13.5 / 13.0 / 16.5 / 16.5 at gain 6
      # and at most 5 kg m^2/s (gain 6 / max 3 and gain 3 / max 5 fell at 13.5 N s forward, seed 1); every walking
      # run of the pushes table and the plain walks (2 / 10 m at 0.2 m/s, seeds 0-1) are the same to the byte (the
      # error is zero while walking). On the estimate's DCM (standing only) seed 0 of 13 N s forward stepped and fell.
      # Not while walking: gain 3 there lost single-support cells (see instantaneous_position below).
      angular_momentum_dcm_gain: 6
      angular_momentum_dcm_max: 5
      angular_momentum_dcm_phases: standing
      angular_momentum_dcm_lateral_gain: 3
      angular_momentum_dcm_lateral_weight: 4
      # The lateral hip strategy while walking, on the centroidal moment pivot planned past the stance edge (session
      # 10, docs/pushes.md "Session 10: the lateral hip strategy in the MPC architectures"; off:
      # wholebody.angular_momentum_dcm_lateral_walking=phases, standing only as before): in single support the stance
      # polygon of the DCM MPC and of the step adapter reaches angular_momentum_dcm_lateral_cmp_margin 0.03 m past the
      # stance sole's outer edge, and the strategy gets the desired ZMP's reach past that edge plus the lead 0.02 m.
      # Why: the edge gate of instantaneous+position gained nothing here, because the step adapter's replans restart
      # the plan's DCM from the estimate (its error stays ~0) and the MPC, tracking a plan that counts on the CoP alone,
      # moved its ZMP inward as the strategy pulled the DCM back (a first-plan reference or a LIP capture deficit as
      # the trigger gained nothing either, same section). Measured on one build (47eca1b + this, iCub, nominal,
      # ground truth; off = walking phases): `dcmwalk pushes --arch mpc+position --seeds 2`, N s forward / backward /
      # left / right: standing 13.5 / 13.0 / 19.5 / 19.0 either way; single support 10.0 / 15.0 / 12.0 / 6.0 -> 10.0 /
      # 15.0 / 12.5 / 7.5; double support 11.5 / 13.0 / 8.0 / 14.0 -> 11.5 / 12.0 / 9.0 / 14.0 (backward loses 1.0,
      # on seeds 0-3 too); single support right on seeds 0-3 (survival grid 6.0-9.0 N s): see the section; plain walks
      # (0.2 m/s, 2 m and 10 m, seeds 0-1): log.csv byte-identical; robustness and Table I: see the section. The torso
      # factor 3 (as instantaneous+position) gave the same walking cells but lost 0.5 standing left and right.
      # mpc+velocity without the outward flag below did not gain (single support right, seeds 0-1: 8 of 16 runs
      # survived off, 4-7 with it).
      # angular_momentum_dcm_lateral_cmp_outward: the margin only while the DCM is outward of the stance sole (off:
      # =false): without it double support backward lost 13.0 -> 11.0 N s (seeds 0-3). On one build (7ed9d96's main
      # + the flag; off = walking phases / the flag false / true), `dcmwalk pushes --arch mpc+position --seeds 2`:
      # standing 13.5 / 13.0 / 19.5 / 19.0 in all three; single support 10.0 / 15.0 / 12.0 / 6.0, 10.0 / 15.0 / 12.5
      # / 7.5, 10.5 / 15.0 / 13.5 / 7.0; double support 11.5 / 13.0 / 8.0 / 14.0, 11.5 / 12.0 / 9.0 / 14.0, 11.5 /
      # 14.0 / 9.0 / 14.0; seeds 0-3: double support backward 13.0 / 11.0 / 14.0, left 8.0 / 9.0 / 9.0, single
      # support right grid (6.0-9.0 N s) 4 / 16 / 12 of 28 survived (7.0 / 7.0 / 7.0 for all four seeds); plain walks
      # byte-identical to off, robustness 0 of 84 not as expected with the flag.
      angular_momentum_dcm_lateral_walking: cmp
      angular_momentum_dcm_lateral_cmp_margin: 0.03
      angular_momentum_dcm_lateral_capture_lead: 0.02
      angular_momentum_dcm_lateral_cmp_outward: true
    # Step timing with inward_only (simplified/liftoff_timing.hpp; off: step_timing.enabled=false): the next lift-off
    # waits while the measured DCM is off the next stance sole sideways towards the swing foot. Measured on one build
    # (2194d87 + this, iCub, nominal; `dcmwalk pushes --phase single_support --phase double_support --seeds 2`, off
    # -> on, N s forward / backward / left / right): double support 11.0 / 13.0 / 8.0 / 11.5 -> 11.0 / 13.0 / 8.0 /
    # 14.0, single support 10.0 / 15.0 / 13.0 / 6.0 either way. Without inward_only (bb3d44e) double support backward
    # lost 13.0 -> 11.0 (a backward push left the DCM beyond the right sole's outer edge; the wait let it run out).
    # The same table on 1323fb5 + this (with the lateral hip strategy above). Plain walks (0.2 m/s, 2 m and 10 m,
    # seeds 0-1, on both builds): log.csv identical byte for byte (no delay fires).
    step_timing:
      enabled: true
      inward_only: true
    # Not step_adjustment.delay_from_first_plan (on in mpc_velocity above): here its double support left cell stays
    # at 8.0 N s (the step, delayed 0.10 s in all instead of 0.145, still lands 16.5 cm ahead of the left foot and the
    # DCM ends outside the next double-support polygon), and on ff3e0d4 + it (`dcmwalk pushes --arch mpc+position
    # --seeds 2 --jobs 2`, off -> on) single support went 10.0 / 15.0 / 12.0 / 6.0 -> 10.0 / 13.5 / 13.5 / 6.5 (backward
    # loses 1.5), standing and double support unchanged (on e17a7c3 + it: single support right 6.0 -> 6.5, double
    # support forward 11.0 -> 11.5, none lost). docs/pushes.md, session 9 "double support left in the MPC
    # architectures".
    # A retarget at the no-crossing bound keeps its planned touchdown (step_adjustment.no_delay_at_width_min, session
    # 12, docs/pushes.md "Session 12: double support left in the position architectures"; off: --set
    # step_adjustment.no_delay_at_width_min=false). Why: after a push to the left in double support (9.5 N s, seed 1,
    # ground truth) the right step sits at width_min with the DCM on the left sole's edge and the QP bought a lateral
    # offset it cannot reach with a later touchdown: the foot landed 0.24 s late and 25 cm ahead of the left one, the
    # DCM ended ahead of the double-support polygon, no lift-off delay fired and the robot fell; with it the foot
    # lands on time 12 cm ahead, the step timing waits 0.3 s and it walks on. Measured on one build (ea49f94 + this,
    # iCub, nominal, ground truth; off = the flag false): `dcmwalk pushes --arch mpc+position --seeds 2 --jobs 1`
    # every cell the same except double support left 9.0 -> 9.5 N s; that cell's survived grid, seeds 0-7 at 9.0 /
    # 9.5 / 10.0 / 10.5 N s: 8 / 4 / 0 / 0 -> 8 / 7 / 2 / 0 of 8; plain walks (0.2 m/s, 2 m and 10 m, seeds 0-1):
    # log.csv byte-identical (no step is adjusted); robustness 0 of 84 not as expected; Table I: see the section.
    # A standing recovery step's final double support 0.6 s instead of the planner's 1 s
    # (step_adjustment.recovery_final_double_support; session 13, docs/pushes.md; off: 0): the DCM reference returns
    # from over the landed foot to the middle of the stride in 0.6 s. The recovery foot touches 0.09-0.10 s early
    # (the stance foot 8-9 deg on its heel) and the robot stands on it with the other foot in the air; the longer the
    # DCM stays back there, the longer the feet rock. Measured on one build, the long test's run (backward standing,
    # hip strategy off, `DCMWALK_LONG_TESTS=1 pytest python/tests/test_standing_recovery.py -k "backward and 12.5"`,
    # its check: survived with one step, both soles flat 2.5-3.5 s after the push), runs passing, 1 s -> 0.6 s:
    # 12.5 N s seeds 0-7 5 -> 8 of 8, seeds 8-15 4 -> 5 of 8; 12 N s seeds 0-7 4 -> 7; 13 N s 2 -> 1 (survived 2 -> 2).
    # Final double supports of 0.3 / 0.4 / 0.5 / 0.7 / 0.8 / 1.5 / 2 s pass 3 / 5 / 7 / 6 / 7 / 3 / 0 of seeds 0-7 at
    # 12.5 N s. The standing row of `dcmwalk pushes` is unchanged (13.5 / 13.0 / 19.5 / 19.0 N s: the hip strategy
    # takes those pushes without a step); no other plan uses it (plain walks byte-identical).
    # In the double support after a retargeted swing, while the measured DCM is more than 4 cm off the plan's sideways,
    # the DCM MPC's ZMP stays at least 1 cm ahead of the measured DCM along the heading (step_adjustment.
    # hold_lateral_error 0.04, hold_behind -0.01; session 13, docs/pushes.md "Session 13: double support left in
    # mpc+position"; off: --set step_adjustment.hold_lateral_error=0). Why: after a push to the left in double support
    # (10 N s, seeds 0-7, ground truth) the right step lands on time with the DCM still 6-7 cm left of the plan's; the
    # MPC put its ZMP on the left (trailing) sole's outer edge 5-8 cm behind the DCM (the true CoP on that sole's heel),
    # the DCM ran forward at 0.44 m/s and left the double-support polygon through its front-left edge before it came
    # back sideways, so no lift-off delay fired. With it the lift-off waits up to delay_max while the DCM comes back
    # over the right foot. Measured (iCub, nominal, ground truth; off = 0; survived of 8, seeds 0-7): the cell's grid
    # at 9.5 / 10.0 / 10.5 N s 7 / 2 / 0 -> 8 / 6 / 0 (0.03: 8 / 7 / 1, 0.05: 8 / 4 / 1; hold_behind 0 with 0.03:
    # 8 / 4 / 1); single support forward at 10.0 / 10.5 / 11.0 N s 8 / 8 / 3 either way (0.03: 8 / 7 / 3, the row's
    # cell 10.5 -> 10.0). `dcmwalk pushes --arch mpc+position --jobs 1` (seeds 0-1, 91d4095 + this), N s forward /
    # backward / left / right: standing 13.5 / 13.0 / 19.5 / 19.0 either way, single support 10.5 / 15.0 / 13.5 / 7.0
    # -> 10.5 / 15.0 / 13.5 / 7.5, double support 11.5 / 14.0 / 9.5 / 14.0 -> 11.5 / 14.0 / 10.0 / 14.0 (double
    # support left 10.0 on seeds 0-3 too); plain walks (0.2 m/s, 2 m and 10 m, seeds 0-1): log.csv byte-identical (no
    # step is adjusted); robustness 0 of 84 not as expected; Table I 0.537 m/s as before (fast_gait turns step
    # adjustment off). Not in mpc_velocity: with 0.03 its row lost single support forward and right 0.5 each.
    step_adjustment:
      no_delay_at_width_min: true
      recovery_final_double_support: 0.6
      hold_lateral_error: 0.04
      hold_behind: -0.01
  instantaneous_position:
    # Step adjustment for outward steps only (step_adjustment.outward_only; session 8, docs/pushes.md; off:
    # step_adjustment.enabled=false): the swing retargets only when the adapter moves it out towards its own side,
    # which catches a push towards the swing foot; the other retargets (forward, backward, inward) lost cells here
    # (session 6, and session 8 with all directions). No standing recovery steps (standing_recovery: false: the
    # standing cells are the ankles' and the tip hold's, as without step adjustment). Measured on one build
    # (`dcmwalk pushes --arch instantaneous+position --arch instantaneous+velocity --phase single_support --phase
    # double_support --seeds 2`, off -> this, N s forward / backward / left / right): single support
    # instantaneous+position 11.5 / 12.5 / 6.5 / 5.0 -> 11.0 / 12.5 / 12.0 / 5.5, instantaneous+velocity 13.0 / 12.0
    # / 9.0 / 8.0 -> 13.0 / 13.0 / 10.0 / 6.0; double support instantaneous+position 13.0 / 14.0 / 6.5 / 12.0 -> 13.0
    # / 12.5 / 7.0 / 14.5, instantaneous+velocity 13.0 / 15.5 / 7.5 / 13.5 -> 12.5 / 16.0 / 7.0 / 14.0 (8 cells gain,
    # 5 lose, single support right instantaneous+velocity most, -2.0; cells at 10 N s or more 10 -> 12 of 16). With
    # every direction adjusted, 10 of the 16 lose up to 5 N s. Plain walks (2 m, 10 m, seeds 0-1): no step adjusted,
    # log.csv byte-identical; the robustness grid (`dcmwalk robustness --arch instantaneous+position`) all as
    # expected. In instantaneous+velocity the grid's com_height 0.52, swing_height 0.03 and step_width_nominal 0.10
    # walks fell for both seeds (17 adjustments in the 0.52 seed-0 walk, which walks without step adjustment): the
    # noise of its DCM estimate, fixed in session 9 (above, instantaneous_velocity). With step_timing (below) on as well, on one build (off = step_adjustment.enabled=
    # false): single support 11.0 / 11.5 / 6.5 / 5.5 -> 11.0 / 13.5 / 12.0 / 5.5, double support 13.5 / 14.5 / 8.0 /
    # 15.0 -> 12.5 / 14.0 / 8.0 / 15.5. In this robot file: not measured on Talos.
    step_adjustment:
      enabled: true
      outward_only: true
      standing_recovery: false
    wholebody:
      angular_momentum_weight: 50
      angular_momentum_axes: [0, 1, 0]
      # The lateral hip strategy (above), while walking only at the stance edge (session 9, docs/pushes.md "Session 9:
      # single support right"; off: wholebody.angular_momentum_dcm_lateral_gain=0): with
      # angular_momentum_dcm_lateral_walking: edge a plan running passes it the lateral DCM error only in single
      # support while the desired ZMP or the measured CoP is within 5 mm of the stance sole's outer edge (or beyond)
      # and the error points out over it; angular_momentum_dcm_lateral_torso_factor 3 holds the pelvis (iCub's torso
      # frame) level while it acts. Why: acting in every phase (session 8) it tripped the robustness grid's
      # planner.com_height 0.55 walk (fell at 1.77 m, 15 step adjustments, 12 lift-off delays; with the gate it walks
      # with none) and cost Table I a bisection step; rolling the pelvis (14-15 deg through the stance hip, 6.5-7.5
      # N s out over the stance foot, seed 0, ground truth) lifted the swing hip until the swing knee was straight
      # (-6 deg; -21 with the factor, the pelvis within 4-5 deg) and the landing foot hovered up to 8 mm through the
      # double support (3-4 mm with the factor, as without the strategy: the stance foot's roll). Measured on one
      # build (d01925f + this, iCub, nominal; off = the gain at 0, the tree before):
      #   `dcmwalk pushes --arch instantaneous+position --seeds 2`, N s forward / backward / left / right: standing
      #   12.5 / 12.5 / 16.5 / 16.5 -> 12.5 / 12.5 / 18.5 / 18.5, single support 11.0 / 13.5 / 12.0 / 5.5 -> 11.0 /
      #   13.5 / 12.5 / 7.0, double support 12.5 / 14.0 / 8.0 / 15.5 -> 13.0 / 14.5 / 8.5 / 14.5 (7 cells gain, double
      #   support right loses 1.0); single support right, seeds 0-1 at 5.0-8.5 N s: survived up to 5.5 -> 7.0 (9 of
      #   16 runs with factor 0 or 10, 7 with gain 3 at factor 0, 10 with these), on seeds 0-3 5.5 -> 7.0 too;
      #   plain walks (0.2 m/s, 2 m and 10 m, seeds 0-1): log.csv byte-identical (the gate never opens);
      #   `dcmwalk robustness --arch instantaneous+position`: 0 of 84 not as expected; Table I (`dcmwalk benchmark
      #   --workers 1 --seeds 2 --v-min 0.35`): 0.522 m/s either way (DCM error max 7.41 -> 6.45 cm). The same on
      #   db3da83 + this.
      # mpc+position keeps it standing only: gated while walking it gained no walking cell there (the step adapter's
      # replan resets the plan's DCM to the estimate, so the error it sees is ~0).
      angular_momentum_dcm_lateral_gain: 3
      angular_momentum_dcm_lateral_weight: 4
      angular_momentum_dcm_lateral_walking: edge
      angular_momentum_dcm_lateral_torso_factor: 3
      # The hip strategy on that task (wholebody/qp_ik.hpp; off: wholebody.angular_momentum_dcm_gain=0): while the
      # DCM error exceeds 2 cm the trunk and the arms build pitch momentum that moves the centroidal moment pivot
      # past the CoP by 3 times the excess. Log of 9 N s forward in single support, seed 0 (ground truth): torso
      # pitch joint up to +14.7 deg (+5.5 without), the stance foot pitched 2.7 deg on its toe (4.3 without), the
      # DCM held 2 cm nearer its plan; survived (falls without). Measured (`dcmwalk pushes --arch
      # instantaneous+position --seeds 2`, N s, off -> on; off: the tree before this change, whose walks are
      # byte-identical to this one's with the gain at 0; standing: one build): single support forward / backward /
      # left / right 8.0 / 8.5 / 4.0 / 2.5 -> 9.0 / 10.0 / 4.0 / 2.5, double support 9.0 / 9.0 / 4.5 / 9.5 -> 11.0 /
      # 9.0 / 4.5 / 9.5, standing forward / backward 11.5 / 11.5 -> 12.5 / 12.5 (above the ankles' LIP bound of
      # 11.5); gain 6: single support 9.5 / 9.0, double support 11.5 / 9.0 (forward / backward). Plain walks
      # (0.2 m/s, 2 m and 10 m, seeds 0-1): log.csv identical byte for byte (their DCM error stays under 1.5 cm).
      # Not in mpc+position: gain 3 there gave single support 9.0 / 9.5, double support 12.0 / 10.0 against 9.0 /
      # 11.5, 9.5 / 9.0 without, gain 1.5 8.5 / 10.5 and 10.5 / 9.5 (forward / backward): the step adapter's
      # replans reset the plan's DCM, after which the error is the plan running ahead of the robot, and the
      # strategy pushes the robot after it.
      angular_momentum_dcm_gain: 3
    # Step timing (simplified/liftoff_timing.hpp; off: step_timing.enabled=false): in double support the next
    # lift-off waits (0.04 s at a time, at most 0.3 s) while the measured DCM is not capturable sideways by the next
    # stance foot. Measured on one build (bb3d44e, iCub, nominal; `dcmwalk pushes --phase single_support --phase
    # double_support --seeds 2`, off -> on, N s forward / backward / left / right): double support 13.0 / 14.0 /
    # 6.5 / 12.0 -> 13.5 / 14.5 / 8.0 / 15.0, single support 11.5 / 12.5 / 6.5 / 5.0 -> 11.0 / 11.5 / 6.5 / 5.5.
    # Plain walks (0.2 m/s, 2 m and 10 m, seeds 0-1): log.csv identical byte for byte (no delay fires). Not in the
    # other architectures (same runs): double support left / right gain there too (mpc+position 8.0 / 11.0 -> 8.0
    # / 14.0, mpc+velocity 6.5 / 10.5 -> 9.0 / 14.5, instantaneous+velocity 7.5 / 13.5 -> 8.5 / 15.5) but
    # backward loses (13.0 -> 11.0, 17.0 -> 16.5, 15.5 -> 14.5) and forward for the velocity ones (13.5 -> 12.5,
    # 13.0 -> 12.5); docs/pushes.md, session 8.
    # With dcm_margin -0.02 (session 9; the default 0): a delay also while the DCM is up to 2 cm outside the double-
    # support polygon. Why: walking forward, the DCM sits on the polygon's front diagonal edge (the hull of the rear
    # right foot and the front left one): 7.5 N s out over the stance foot in single support (seed 0, log.csv) puts it
    # at (0.768, -0.034) m at the planned lift-off, 1 mm beyond that edge (x 0.769 there), so the wait stopped after
    # 2 delays and the right foot lifted at 5.68 s with the DCM 5.5 cm right of the left sole's inner edge (fell);
    # with -0.02 it waits 7 delays, lifts at 5.88 s with the DCM 0.3 cm short of it, and walks. Measured on one build
    # (db3da83 + the lateral hip strategy at the edge, nominal; `dcmwalk pushes --arch instantaneous+position --seeds
    # 2`, 0 -> -0.02, N s): single support left / right 12.5 / 7.0 -> 13.0 / 7.5, every other cell the same
    # (single support right on seeds 0-3: 7.0 either way); plain walks (2 m, 10 m, seeds 0-1) byte-identical;
    # `dcmwalk robustness --arch instantaneous+position` 0 of 84 not as expected; Table I 0.522 -> 0.537 m/s.
    step_timing:
      enabled: true
      dcm_margin: -0.02
