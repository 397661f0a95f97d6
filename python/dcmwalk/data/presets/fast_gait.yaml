# Planner limits that admit straight walking up to sqrt(0.34^2 - 0.16^2) / 0.5 = 0.60 m/s (the benchmark's range):
# longer (0.34 m between the feet) and quicker (0.5 s) steps than iCub's defaults (0.20 m, 0.55 s, which cap the
# speed near 0.22 m/s, as the paper notes for its own planner defaults).
planner:
  step_length_max: 0.34
  step_duration_min: 0.5
  step_duration_nominal: 0.6
  step_duration_max: 0.75
  # Step timing by the time cost alone at low speeds (0.6 s steps, as with the defaults), longer then quicker
  # steps only when the speed needs them.
  cost_weight_position: 0.05
  # Short double supports and a swing whose horizontal motion spans the whole swing: the swing leg then moves
  # with lower accelerations, so its momentum (which the LIP ignores) pushes the stance CoP less. Measured with
  # mpc+position, 10 m, nominal: at 0.25 m/s DS 30 % falls at 13.5 s, DS 20 % walks; at 0.40 m/s DS 5 % with the
  # full-swing horizontal motion walks (DCM error max 5.0 cm), DS 10 % falls at 4.9 s.
  double_support_ratio: 0.05
  swing_horizontal_ratio: 1.0
