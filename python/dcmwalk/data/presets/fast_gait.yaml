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
