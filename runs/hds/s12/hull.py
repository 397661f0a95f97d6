import sys, pandas as pd, numpy as np
d=pd.read_csv(sys.argv[1]+'/log.csv'); t0,t1=float(sys.argv[2]),float(sys.argv[3])
# sole rectangle relative to the foot frame from the single-support polygons (approx): x [-0.047,+0.114]?? use support box of SS
om=4.3
d['xi_y_true']=d.com_y_true+np.gradient(d.com_y_true,d.t)/om
d['xi_x_true']=d.com_x_true+np.gradient(d.com_x_true,d.t)/om
for _,r in d[(d.t>=t0)&(d.t<=t1)].iterrows():
    print(f"{r.t:.2f} ph{r.phase:.0f} meas=({r.dcm_x_meas:.3f},{r.dcm_y_meas:.3f}) true=({r.xi_x_true:.3f},{r.xi_y_true:.3f}) des=({r.dcm_x_des:.3f},{r.dcm_y_des:.3f}) Lmeas=({r.lfoot_x_meas:.3f},{r.lfoot_y_meas:.3f}) Rmeas=({r.rfoot_x_meas:.3f},{r.rfoot_y_meas:.3f}) box x[{r.support_x_min:.3f},{r.support_x_max:.3f}] y[{r.support_y_min:.3f},{r.support_y_max:.3f}]")
