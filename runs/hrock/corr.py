import sys, glob, numpy as np
for tag in sys.argv[1:]:
  for a in ("mpc+position","mpc+velocity"):
    for j in ("12.0","12.5","13.0"):
      for s in range(4):
        p=f"runs/sw_{tag}/{a}_{j.rstrip('0').rstrip('.') if j!='12.5' else j}_{s}/run/log.csv"
        p=glob.glob(f"runs/sw_{tag}/{a}_{j[:-2] if j.endswith('.0') else j}_{s}/run/log.csv")
        if not p: continue
        d=np.genfromtxt(p[0],delimiter=",",names=True)
        w=(d["walking"]>0.5)&(d["t"]>2.2)
        if not w.any(): continue
        # touchdown: first tick after the swing (phase 2 or 1) back to phase 0
        ph=d["phase"]; idx=np.where(w)[0]
        sw=idx[ph[idx]!=0]
        if len(sw)==0: continue
        k=sw[0]
        while k<len(ph)-1 and ph[k]!=0: k+=1
        td=d["t"][k]
        m=(d["t"]>td)&(d["t"]<td+1.5)
        te=np.abs(d["base_tilt_true_deg"][m]-d["base_tilt_est_deg"][m]).max()
        ey=np.abs(d["com_y_meas"][m]-d["com_y_true"][m]).max(); ex=np.abs(d["com_x_meas"][m]-d["com_x_true"][m]).max()
        rp=np.abs(d["rfoot_pitch_true_deg"][m][:15]).max(); lp=np.abs(d["lfoot_pitch_true_deg"][m][:15]).max()
        print(tag,a,j,s,"td %.2f tilt_err %.1f deg com_err x %.1f y %.1f cm  stance/landed foot pitch at td %.1f/%.1f"%(td,te,100*ex,100*ey,rp,lp))
