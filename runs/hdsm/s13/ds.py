import sys, pandas as pd, numpy as np
d=pd.read_csv(sys.argv[1]+'/log.csv'); om=4.30
for a in 'xy':
    d[f'xi_{a}']=d[f'com_{a}_true']+np.gradient(d[f'com_{a}_true'],d.t)/om
t0,t1=float(sys.argv[2]),float(sys.argv[3])
d=d[(d.t>=t0)&(d.t<=t1)]
print("   t ph  xi_true      xi_meas     xi_des      zmp_des     zmp_ref     zmp_true   Lx/Rx")
for i,r in d.iterrows():
    print(f"{r.t:5.2f} {int(r.phase)} ({r.xi_x:.3f},{r.xi_y:.3f}) ({r.dcm_x_meas:.3f},{r.dcm_y_meas:.3f}) ({r.dcm_x_des:.3f},{r.dcm_y_des:.3f}) ({r.zmp_x_des:.3f},{r.zmp_y_des:.3f}) ({r.zmp_x_ref:.3f},{r.zmp_y_ref:.3f}) ({r.zmp_x_true:.3f},{r.zmp_y_true:.3f}) {r.lfoot_x_des:.3f}/{r.rfoot_x_des:.3f} sup[{r.support_x_min:.3f},{r.support_x_max:.3f}]")
