# Opt-in gains for the DCM MPC architectures that trade tracking for push recovery while walking
# (`dcmwalk walk --config python/dcmwalk/data/presets/push_recovery_mpc.yaml ...`). Not for the instantaneous
# controller (both instantaneous architectures fall within 3 s with them).
# Mechanism (measured, mpc+position, 20 N forward push for 0.2 s at 5 s): the push drives the measured ZMP to the
# stance toe, the foot pivots (2.4 deg), and its re-flattening swings the DCM error from +3.2 to -5.3 cm while the
# desired ZMP is already on the heel side: a rocking mode at the step frequency that grows into a fall. A larger
# K_zmp lets the CoM give way to the push (eq. 13); the heavier ZMP filter keeps the per-tick ZMP-CoM loop stable
# at that gain; a smaller R lets the MPC move the ZMP faster.
# Measured (2 m walks at 0.2 m/s, nominal, seed 0, pushes of 0.2 s at 5 s; fall time or ok):
#   mpc+position: +x 20/30/40 N 6.79/6.57/6.26 s -> ok/ok/ok; +y 20/30 N 7.10/7.06 s -> ok/ok; -y 20 N 6.50 s -> ok
#   mpc+velocity: +x 20/30/40 N 6.61/6.61/6.04 s -> ok/ok/ok; +y 30/40 N 6.68/7.26 s -> ok/ok; -y 20 N 6.23 s -> ok
# Other seeds survive 5-6 of these 10 pushes; forward 20 N, backward 20-40 N and +y 20 N survive on all.
# Price: 10 m at 0.2 m/s nominal, mpc+position walks on seeds 0-2 but with DCM error max 3.3-3.5 cm and CoM error
# max up to 2.4 cm (defaults: 1.9 cm, 0.9 cm); mpc+velocity falls on seed 2 at 49.2 s.
zmp_com:
  walking:
    k_zmp: [3, 3]
    k_com: [4.5, 4.5]
estimation:
  zmp_cutoff_hz: 5
dcm_controller:
  mpc:
    r: [30000, 30000]
