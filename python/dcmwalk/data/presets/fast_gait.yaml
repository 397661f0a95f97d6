# Planner limits and whole-body settings for fast walking, used by `dcmwalk benchmark` (Table I): straight walking
# up to sqrt(0.34^2 - 0.16^2) / 0.45 = 0.67 m/s is admitted (the benchmark searches 0.1-0.6 m/s), while iCub's
# defaults (0.20 m between the feet, 0.55 s steps) cap the speed near 0.22 m/s, as the paper notes for its own
# planner defaults. Measured, Table I (`dcmwalk benchmark --workers 2`, 10 m, nominal, seed 0, 15 Dec 2026) for
# mpc+velocity / mpc+position / instantaneous+velocity / instantaneous+position [m/s]:
#   the former file (the planner block below with 0.6 s nominal, 0.5 s shortest steps, nothing else):
#   0.303 / 0.366 / 0.241 / 0.241; + the angular momentum task and no step adjustment: 0.397 / 0.412 / 0.381 /
#   0.366; with 0.55 s nominal steps: 0.428 / 0.412 / 0.397 / 0.366; 0.5 s nominal, 0.45 s shortest: 0.444 /
#   0.428 / 0.381 / 0.397; + foot CoP control: 0.444 / 0.459 / 0.381 / 0.475; the angular momentum weight 50
#   instead of 100: 0.475 / 0.459 / 0.412 / 0.475 (70: 0.459 / 0.459 / 0.162 / 0.475).
# Session 5, seeds 0 and 1 (`--seeds 2`), one build (runs/table1_s5_before, runs/table1_s5_after): the file
# without the quintic swing 0.444 / 0.459 / 0.412 / 0.475; with it (this file) 0.522 / 0.459 / 0.412 / 0.459. On an
# earlier build: with the quintic swing and weight 70 0.506 / 0.475 / 0.412 / 0.459 (worse tracking: mpc+position
# true stance-frame DCM max 6.1 cm against 4.6, mpc+velocity estimated DCM max 10.8 against 5.6); with
# swing_zmp.polygon_margin 0.02 (quintic, weight 50) 0.522 / 0.459 / 0.412 / 0.459, no change.
planner:
  step_length_max: 0.34
  # Quick steps: the swing foot's acceleration grows as v / T, but the step length (v T) and with it the CoM's
  # swing over the foot, the trailing ankle's dorsiflexion and the stance CoP's travel shrink; 0.5 s walks
  # faster than 0.55 s and 0.6 s in three architectures (the Table I rows above).
  step_duration_min: 0.45
  step_duration_nominal: 0.5
  step_duration_max: 0.75
  # Step timing by the time cost alone at low speeds, longer steps only when the speed needs them.
  cost_weight_position: 0.05
  # Short double supports and a swing whose horizontal motion spans the whole swing: the swing leg then moves
  # with lower accelerations, so its momentum (which the LIP ignores) pushes the stance CoP less. Measured with
  # mpc+position, 10 m, nominal: at 0.25 m/s DS 30 % falls at 13.5 s, DS 20 % walks; at 0.40 m/s DS 5 % with the
  # full-swing horizontal motion walks (DCM error max 5.0 cm), DS 10 % falls at 4.9 s. Re-measured with the stable
  # ZMP-CoM filter (0.41 m/s, seed 0, angular momentum task at weight 30): DS 10 % and 20 % fall earlier than 5 %
  # (mpc+position at 7.8 / 4.9 s against 16.2 s; instantaneous+position at 6.6 / 3.7 s against 10.5 s).
  double_support_ratio: 0.05
  swing_horizontal_ratio: 1.0
  # The swing foot's horizontal motion by the quintic time law (zero acceleration at lift-off and touchdown; the
  # cubic's acceleration steps to 6 d / T^2 there, just when the new stance foot takes the weight). Measured, the
  # stance feet slip (ground truth, log.csv: the anchor foot's true motion while the odometry holds it; 70 % of it
  # in the first 0.1 s after the trailing foot lifts; 7.5 mm/step at 0.459 m/s, 6.6 with 2x friction, 7.5 with
  # MuJoCo's no-slip solver; at 0.41 m/s 5.0, and 4.1 with layer 2 bypassed): mpc+position at 0.459 m/s, seed 0,
  # 7.5 -> 4.9 mm per step, the drift from the plan over 10 m 33 -> 24 cm, the tracking error in the true stance
  # frame unchanged (DCM max 4.6 -> 4.5 cm).
  # Table I (`dcmwalk benchmark --workers 2 --seeds 2`, 10 m, nominal, one build): mpc+velocity 0.444 -> 0.522,
  # instantaneous+position 0.475 -> 0.459, the others unchanged; drift over 10 m at the top speeds 52/32/14/35 ->
  # 31/23/19/22 cm.
  swing_profile: quintic
  # The swing foot lands moving down at 0.1 m/s instead of at rest (planner.landing_velocity; the quintic and the
  # cubic both arrived with zero vertical speed). Measured (log.csv, contact flags against the plan's phase): at the
  # speed limit the foot touched down 30-50 ms after its planned touchdown (mpc+position at 0.475 m/s, seed 0:
  # +40 ms on most steps), a tracking error of a millimetre or two above a floor it approached at rest; in that
  # time the plan's ZMP was already on the landing foot (desired ZMP 12-13 cm inside the stance sole, ground truth
  # CoP on the stance sole's edge) and the stance foot carried the robot alone. With 0.1 m/s the feet touch down
  # within one tick of the plan (+10 ms) and those walks go the 10 m (mpc+position 0.475 m/s, instantaneous+velocity
  # 0.428 m/s, seed 0; both fell without). Table I (`dcmwalk benchmark --workers 2 --seeds 2 --v-min 0.35`, 10 m,
  # nominal, one build, session 6; runs/table1_s6_before, runs/table1_s6_after) mpc+velocity / mpc+position /
  # instantaneous+velocity / instantaneous+position 0.506 / 0.459 / 0.412 / 0.459 -> 0.522 / 0.491 / 0.444 /
  # 0.459 m/s. The off switch: planner.landing_velocity=0.
  landing_velocity: 0.1
  # A walk from rest reaches its speed over 2 s (planner/speed_ramp.hpp; the distance is kept). Session 7: without
  # it the walks at 0.52-0.54 m/s fell in their first 1-3 m, i.e. within the first steps from rest (mpc+velocity
  # at 0.522 m/s seed 1 at 1.1 m, mpc+position seeds 0/1 at 1.5/1.3 m, with the yaw momentum task below); with it
  # they walk the 10 m. Table I (`dcmwalk benchmark --workers 2 --seeds 2 --v-min 0.35`, one build, with the
  # yaw axis and the unfiltered joint velocities below; runs/table1_s7_*): 0.506 / 0.506 / 0.475 / 0.491 ->
  # 0.553 / 0.522 / 0.475 / 0.491 m/s (in session 4, on the gait of then, it cost instantaneous+velocity: README).
  speed_ramp_time: 2.0
  # Not here: the toe-down swing pitch (planner.swing_pitch_ratio 0.5, as in the position architectures' presets).
  # With long steps the trailing ankle of the velocity architectures reaches its -35 deg pitch limit at lift-off,
  # and instantaneous+velocity walks 0.397 / 0.4125 m/s with 0.5 (falls with 0, 0.55 s steps), but with 0.5 it
  # falls at 0.1 and 0.2 m/s (6.7 s, 5.3 s; a lateral rocking) and with 0.25 it falls at 0.4125 m/s.
# The centroidal angular momentum task of the whole-body QP on the pitch axis (wholebody/qp_ik.hpp): the trunk and
# the arms take up the pitch momentum of the swing leg, which otherwise drives the stance CoP to the toe at
# lift-off and to the heel before touchdown (log of mpc+position at 0.38 m/s without it: true contact CoP minus
# desired ZMP, stance sole frame, +7.3 cm at lift-off, -6.1 cm before touchdown, 0.0075 s^2 times the planned
# swing-foot acceleration). Measured (dcmwalk walk --speed V --distance 10 --preset fast_gait with the former
# file, seed 0): without the task all four architectures fall at 0.41 m/s within 9 s, and both instantaneous ones
# at 0.30 m/s; weight 30 walks the instantaneous ones at 0.30 m/s, none at 0.41 m/s; weight 100 walks 0.41 m/s
# with mpc+position and both instantaneous architectures; weight 300 falls again (mpc+position at 22.4 s,
# instantaneous+position at 22.3 s). With the quick steps and foot CoP control below, 50 is best (the Table I
# rows above: 100 and 70 cost instantaneous+velocity; 70 made it fall at 0.162 m/s).
# And the yaw axis (session 7; in session 6 it cost mpc+velocity one bisection step: 0.506 / 0.506 / 0.459 / 0.459
# against 0.522 / 0.491 / 0.444 / 0.459 m/s, runs/table1_s6_yaw_momentum, runs/table1_s6_landing_yaw): it halves the
# stance foot's yaw slip (mpc+position at 0.475 m/s, seed 0: 0.3-1.1 -> 0-0.3 deg per step). Session 7, the
# instantaneous architectures at 0.475 m/s (seeds 0-1, 10 m, ground truth): without it the stance foot's yaw
# twist alternates and grows from step to step (instantaneous+position, seed 0: 0.6, -3.2, 4.4, -6.4 deg per
# single support, the CoP on the sole's toe and heel edges in every step) and all four walks fall (1.9-4.8 m);
# with it three of four walk the 10 m (twist per single support median 2.1 -> 0.8-0.9 deg, max 8.8 -> 1.6-2.1).
# With the speed ramp and the unfiltered joint velocities below, Table I (--seeds 2 --v-min 0.35, one build,
# runs/table1_s7_*) with it 0.553 / 0.522 / 0.475 / 0.491 m/s, without it 0.537 / 0.491 / 0.459 / 0.444.
# Weight 70 with the yaw axis (session 7, Table I as above, one build; runs/table1_s7_final*): seeds 0-1 0.553 /
# 0.522 / 0.475 / 0.491 m/s at 50, 0.537 / 0.522 / 0.491 / 0.491 at 70; seeds 2-3 0.553 / 0.522 / 0.475 / 0.491 at
# 50, 0.553 / 0.522 / 0.506 / 0.506 at 70 (the instantaneous ones gain, mpc+velocity loses a step on seeds 0-1
# only). Single walks at 0.506 m/s (seeds 0-1, 10 m): instantaneous+position walks both with 70; at 50 seed 1 falls
# at 3.0 m (ground truth, its steps from 4.5 to 8 s: stance foot yaw twist per single support median 1.9, max 4.3
# deg; at 70 1.3 and 2.8). Weight 100 walks all four instantaneous walks but drops mpc+velocity at 0.553 m/s
# (falls at 2.3 / 4.5 m) and mpc+position seed 1 at 0.522.
wholebody:
  angular_momentum_weight: 70
  angular_momentum_axes: [0, 1, 1]
  # Not the hip strategy of iCub's instantaneous+position (robot file, session 7; for pushes at 0.2 m/s): at the
  # speed limit the DCM error passes its 2 cm deadband on plain walks, and Table I was not measured with it.
  angular_momentum_dcm_gain: 0
# No online step adjustment (the mpc+velocity architecture preset turns it on for pushes at 0.2 m/s): at speed its
# capture test fires on the plain walk and its steps cross the feet. Measured, mpc+velocity at 0.41 m/s with the
# task above: falls at 3.9 s with it (an adjusted step lands 0.19 m to the side), walks 10 m without.
# Nor the level landing of the position-controlled IK (step_adjustment.level_landing, on by default since session 6
# for pushes; it acts whether or not step adjustment is enabled): Table I (--seeds 2 --v-min 0.35, one build of main
# at cd4f7d6, session 6) with it 0.522 / 0.491 / 0.444 / 0.444 m/s, without 0.522 / 0.491 / 0.444 / 0.459 (seeds
# 2-3: 0.537 / 0.506 / 0.444 / 0.459 against 0.537 / 0.506 / 0.444 / 0.475): instantaneous+position loses a bisection
# step with it on both seed pairs (at 0.459 m/s, seed 1, a lower leg touched the floor at 12.4 s; without it the walk
# goes the 10 m), mpc+position's speed is the same.
step_adjustment:
  enabled: false
  level_landing: false
# Foot CoP control (wholebody/foot_cop.hpp, off by default): at speed the instantaneous+position architecture fell
# by a growing lateral rocking, its stance CoP on the sole's side edges (64-94 % of the ticks of its last second)
# and the foot rolling 1.6 -> 4 -> 13 deg. Measured (seed 0, 0.55 s steps): instantaneous+position walks 0.381 and
# 0.41 m/s with it (falls at 0.381 without), mpc+position 0.43 m/s; Table I rows above.
foot_cop:
  enabled: true
# The joint velocities of the state estimate unfiltered (the instantaneous architectures' presets filter them at
# 7 Hz for the plain walks at 0.2 m/s; the MPC ones do not filter). At speed the filter's lag is itself the
# estimation error: the CoM velocity is computed from the gyro (unfiltered) and the filtered joint velocities, whose
# rotations no longer cancel. Measured (instantaneous+velocity, 0.475 m/s, 10 m, seed 0, the former file; estimated
# DCM minus the true one, the simulator's CoM differentiated, high-passed at 2 Hz): std 21 / 32 mm (x / y) at 7 Hz,
# 7 / 4 mm unfiltered under nominal realism; under ideal realism 15 / 21 mm at 7 Hz, 2 / 2 mm unfiltered, and the
# desired ZMP of eq. 7 follows that error (K_p = 2). Table I (as above, with the yaw axis and the ramp): the
# instantaneous architectures 0.459 / 0.475 m/s with the filter, 0.475 / 0.491 without (velocity / position).
estimation:
  joint_velocity_cutoff_hz: 0
# Per architecture (the `architectures:` map, merged right above this file's sections for that architecture only;
# README "Configuration"). instantaneous+velocity's ZMP-CoM gains (eq. 13) between its preset's K_zmp 0.6 / K_com
# 4.6 (chosen for the plain walks at 0.2 m/s, which do not load this file) and the defaults 1 / 5 the MPC
# architectures run. Table I for that architecture (`dcmwalk benchmark --workers 2 --seeds 2 --v-min 0.35 --arch
# instantaneous+velocity`, 10 m, nominal, one build, seeds 0-1 / 2-3 with --seed 2; every seed must walk) [m/s]:
#   0.6 / 4.6 (the preset's): 0.491 / 0.506; 1 / 5: 0.506 / 0.491 (seed 3 falls at 0.506 m/s after 5.1 m, seed 0
#   at 0.522 after 4.6 m); 0.8 / 4.8 (here): 0.506 / 0.506. The position architectures lose with 1 / 5
#   (instantaneous+position 0.491 -> 0.459 on seeds 0-1, measured by --set), so the section is for this one only.
# mpc+position without the robot file's step timing (iCub, session 8: step_timing.inward_only, for pushes at 0.2
# m/s): Table I (the command above, seeds 0-1, one build) 0.506 m/s with it, 0.569 without (the session-7 walk to
# the digit: 0.569 walks with a 16 cm estimator-frame DCM max and 46 cm of true drift).
architectures:
  mpc_position:
    step_timing:
      enabled: false
  instantaneous_velocity:
    zmp_com:
      walking:
        k_zmp: [0.8, 0.8]
        k_com: [4.8, 4.8]
