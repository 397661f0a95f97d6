# PAL Talos (talos_reduced). Description and STL meshes come from the PyPI package example-robot-data (BSD-2),
# installed under site-packages/cmeel.prefix/share/example-robot-data; no copy is kept in this repository.
# Measured with `dcmwalk robot check talos`: 90.272 kg in both Pinocchio and MuJoCo (URDF: 90.27 kg).
name: talos_reduced
description: package://example-robot-data/robots/talos_data/robots/talos_reduced.urdf
base_frame: base_link
# Soles: the description's left_sole_link / right_sole_link, 0.107 m below leg_*_6_link, z up, x forward.
left_sole_frame: left_sole_link
right_sole_frame: right_sole_link
# As for iCub, the orientation task regulates the pelvis.
torso_frame: base_link
imu_frame: imu_link
# Foot rectangle: the footprint of the ankle collision mesh (leg_*_6_collision.STL, measured in the ankle link
# frame): x in [-0.116, 0.105] m, y in +-0.067 m, bottom 0.1074 m below the ankle link, i.e. on the sole plane
# (0.4 mm below it). 0.22 x 0.13 m, centred 5.5 mm behind the sole frame.
foot_length: 0.22
foot_width: 0.13
foot_offset_x: -0.0055
foot_offset_y: 0.0
# The URDF has force/torque sensors at the wrists only: the plant measures each foot's wrench at its sole frame.
ft_sensors: sole
# Legs, torso and the four proximal arm joints; wrists, grippers and head are held rigid at 0.
controlled_joints: [torso_1_joint, torso_2_joint,
                    arm_left_1_joint, arm_left_2_joint, arm_left_3_joint, arm_left_4_joint,
                    arm_right_1_joint, arm_right_2_joint, arm_right_3_joint, arm_right_4_joint,
                    leg_left_1_joint, leg_left_2_joint, leg_left_3_joint, leg_left_4_joint, leg_left_5_joint,
                    leg_left_6_joint,
                    leg_right_1_joint, leg_right_2_joint, leg_right_3_joint, leg_right_4_joint, leg_right_5_joint,
                    leg_right_6_joint]
# Home posture: the `half_sitting` state of talos_data/srdf/talos.srdf (radians there, degrees here): knees bent
# 49.24 deg, soles level and 0.170 m apart, CoM 0.877 m above the soles and 5.7 mm ahead of the sole frames
# (11 mm ahead of the foot rectangles' centre), computed by `dcmwalk robot check talos`.
home_posture_deg: [0, 0.38738,
                   14.80923, 9.91481, -0.01146, -30.10127,
                   -14.80923, -9.91481, 0.01146, -30.10127,
                   0, 0, -23.56886, 49.23971, -25.67086, -0.09786,
                   0, 0, -23.56886, 49.23971, -25.67086, -0.09786]
posture_weights: [10, 10,
                  5, 5, 5, 5,
                  5, 5, 5, 5,
                  1, 1, 1, 1, 1, 1,
                  1, 1, 1, 1, 1, 1]
# IK joint speed limit: 220 deg/s, the URDF's lowest leg limit (hip yaw, 3.87 rad/s).
joint_velocity_limit_deg: 220
joint_armature: 0.05

planner:
  # The home posture's CoM height above the soles.
  com_height: 0.877
  # The gait limits Talos walks with (a value beyond is refused), measured with `dcmwalk robustness --robot talos`
  # (2 m at 0.2 m/s, nominal, seeds 0/1, the four architectures, session 6, 24 Dec 2026; all 26 of the session-5
  # grid's 336 results that were not as expected are in these three parameters). CoM height: 0.68-0.92 m walk in every
  # architecture;
  # 0.93 m falls in all but instantaneous+velocity (0.36-1.62 m) and 0.95 m in all: the stance knee straightens
  # to its 0 rad limit (URDF; 49 deg at home, minimum 7.5 deg while walking at 0.92 m, 2.1 deg at 0.93 m, from
  # qpos.csv of mpc+position). At 0.65 m the base sinks below the fall detector's base-height bound (0.769 m).
  com_height_min: 0.68
  com_height_max: 0.92
  # A swing apex of 8, 9, 10 and 10.5 cm falls in mpc+position (at 2.65, 1.01, 0.10 and 0.67 m; at 9 cm a
  # shin, leg_right_4_link, touches the floor), 15 cm in every architecture; 6 and 7.5 cm walk in all four.
  swing_height_max: 0.075
  # A double support of 0.6 falls in mpc+velocity (0.12 / 0.95 m); 0.5 walks in all four.
  double_support_ratio_max: 0.5
  # Talos's natural feet spacing in half-sitting is 0.170 m; feet 0.13 m wide.
  step_width_nominal: 0.17
  step_width_min: 0.15
  step_length_max: 0.30
  step_length_backward_max: 0.22
  step_yaw_max_deg: 15.0
  # LIP time constant sqrt(0.877 / 9.81) = 0.30 s (iCub 0.23 s): slower steps than iCub's.
  step_duration_min: 0.70
  step_duration_max: 1.00
  step_duration_nominal: 0.80
  swing_height: 0.03
scenario:
  push_body: torso_2_link
foot_cop:
  # The foot CoP loop model's K1 (wholebody/foot_cop.hpp): a +2 mrad step on leg_left_5_joint's position command,
  # standing, `ideal`, gives 10570 N m/rad of sole pitch torque in the first tick (then 12880, settling to ~2300;
  # roll, leg_left_6_joint: 9040) against iCub's 7410 (python/tests/test_foot_cop_plant.py measures it). The
  # default admittance 0.001 then has a gain margin of 9.5 on the loop model (its limit 0.0095; iCub 13.5, 0.0135).
  plant_stiffness: 10570
sim:
  # Velocity servo, 3-4x iCub's (100, 5000) for a robot 2.7x heavier. Measured, mpc + velocity, 0.2 m/s, nominal,
  # seed 0, 10 m: (100, 5000) fell at 0.7 m, (200, 20000) at 3.6 m, (300, 20000) at 6.0 m; (400, 30000) walked
  # 10 m (DCM error max 3.95 cm, CoM 1.19 cm, estimator frame), (300, 40000) too (3.82 / 1.20 cm), (600, 40000)
  # walked with more drift (ground-truth drift 18.7 cm against 7.8 cm).
  velocity_kp: 400
  velocity_ki: 30000
