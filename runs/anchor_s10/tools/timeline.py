import sys, numpy as np
w=4.3
def sm(x, n): return np.convolve(x, np.ones(n) / n, mode="same")
runs=sys.argv[1].split(","); t0,t1=float(sys.argv[2]),float(sys.argv[3]); step=int(sys.argv[4]) if len(sys.argv)>4 else 2
R=[]
for r in runs:
    L=np.genfromtxt(r+"/log.csv",delimiter=",",names=True); t=L["t"]
    xi=L["com_y_true"]+np.gradient(sm(L["com_y_true"],3),t)/w
    e=L["dcm_y_meas"]-xi-(L["base_y_est"]-L["base_y_true"])
    vl=np.gradient(sm(L["lfoot_y_true"],3),t); vr=np.gradient(sm(L["rfoot_y_true"],3),t)
    va=np.where(L["anchor"]==0,vl,vr)
    R.append((t,e,L["anchor"],va,L["lfoot_z_true"],L["rfoot_z_true"],L["contact_left"],L["contact_right"]))
print("t | per run: anchor e_y[cm] vA_y[m/s] | lz rz [mm] cL cR (first run)")
t=R[0][0]
for k in range(0,len(t),step):
    if t0<=t[k]<=t1:
        s=f"{t[k]:.2f} |"
        for x in R:
            if k<len(x[0]): s+=f" {int(x[2][k])} {x[1][k]*100:6.1f} {x[3][k]:5.2f} |"
        x=R[0]; s+=f" {x[4][k]*1000:5.1f} {x[5][k]*1000:5.1f} {int(x[6][k])}{int(x[7][k])}"
        print(s)
