import json,sys,glob
keys=['fell','dcm_error_max_m','com_error_max_m','dcm_error_true_max_m','com_error_true_max_m','dcm_error_stance_true_max_m','drift_true_m','zmp_error_rms_m']
arch=sys.argv[1]
for d in (2,10):
  for s in (0,1):
    row=[]
    for p in (0,1):
      j=json.load(open(f'runs/walk_{arch}_p{p}_d{d}_s{s}/summary.json'))
      row.append(' '.join(f"{j[k]*100:.2f}" if isinstance(j[k],float) else str(j[k]) for k in keys))
    print(f"{d}m s{s}: off [{row[0]}] -> on [{row[1]}]")
print('cm:',keys)
