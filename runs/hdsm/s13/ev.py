import sys, pandas as pd, numpy as np
d=pd.read_csv(sys.argv[1]+'/log.csv'); om=4.30
for a in 'xy':
    d[f'xi_{a}']=d[f'com_{a}_true']+np.gradient(d[f'com_{a}_true'],d.t)/om
t0=float(sys.argv[2]) if len(sys.argv)>2 else 5.3
d=d[d.t>t0].reset_index(drop=True)
prev=None
for i,r in d.iterrows():
    key=(r.phase,int(r.contact_left),int(r.contact_right))
    if key!=prev:
        out_x=max(r.support_x_min-r.xi_x, r.xi_x-r.support_x_max,0); out_y=max(r.support_y_min-r.xi_y, r.xi_y-r.support_y_max,0)
        print(f"{r.t:5.2f} {r.phase:>14} cL{int(r.contact_left)} cR{int(r.contact_right)} L=({r.lfoot_x_true:.3f},{r.lfoot_y_true:.3f},z{r.lfoot_z_true*1000:.0f}mm,roll{r.lfoot_roll_true_deg:.0f}) R=({r.rfoot_x_true:.3f},{r.rfoot_y_true:.3f},z{r.rfoot_z_true*1000:.0f},roll{r.rfoot_roll_true_deg:.0f}) xi=({r.xi_x:.3f},{r.xi_y:.3f}) des=({r.dcm_x_des:.3f},{r.dcm_y_des:.3f}) sup x[{r.support_x_min:.3f},{r.support_x_max:.3f}] y[{r.support_y_min:.3f},{r.support_y_max:.3f}] out({out_x*100:.1f},{out_y*100:.1f})cm zmpT=({r.zmp_x_true:.3f},{r.zmp_y_true:.3f}) base_roll{r.base_roll_true_deg:.0f}")
        prev=key
