import json, sys, glob
keys = ["fell","distance_m","step_adjustments","liftoff_delays","dcm_error_max_m","dcm_error_rms_m","zmp_error_rms_m","com_error_max_m","dcm_error_true_max_m","dcm_error_stance_true_max_m","drift_true_m"]
for d in sorted(glob.glob(sys.argv[1])):
    j = json.load(open(d + "/summary.json"))
    print(d.split("/")[-1], " ".join(f"{k.replace('_m','')}={j[k]:.4g}" if isinstance(j[k], float) else f"{k}={j[k]}" for k in keys))
