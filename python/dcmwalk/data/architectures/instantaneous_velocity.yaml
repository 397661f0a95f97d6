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
dcm_controller:
  instantaneous:
    clamp_to_polygon: true
swing_zmp:
  polygon_margin: 0.02
