"""Rebound timeline (ground truth): reb.py RUN T0 T1 [STEP]
t, phase, contacts L R, torso roll des/meas [deg], base roll true, lfoot y des/true, rfoot y des/true [cm],
true DCM y [cm], true DCM - left sole outer edge (y_L + 0.036) [cm], true CoP y, desired ZMP y, dcm_y_des, dcm_y_meas"""
import sys, numpy as np
w = 4.30
def sm(x, n): return np.convolve(x, np.ones(n) / n, mode="same")
L = np.genfromtxt(sys.argv[1] + "/log.csv", delimiter=",", names=True)
t0, t1 = float(sys.argv[2]), float(sys.argv[3]); step = int(sys.argv[4]) if len(sys.argv) > 4 else 1
t = L["t"]
xi = L["com_y_true"] + np.gradient(sm(L["com_y_true"], 3), t) / w
print("  t   ph cLR trR_d trR_m bRoll | lyD   lyT   ryD   ryT  | xiT  xi-Ledge  copT  zmpD  dcmD  dcmM  dcmM-xiT")
for k in range(len(t)):
    if not (t0 <= t[k] <= t1) or k % step: continue
    c = lambda n: L[n][k] * 100
    print(f"{t[k]:5.2f} {int(L['phase'][k])} {int(L['contact_left'][k])}{int(L['contact_right'][k])} "
          f"{L['s_torso_roll_des'][k]:5.1f} {L['s_torso_roll_meas'][k]:5.1f} {L['base_roll_true_deg'][k]:5.1f} | "
          f"{c('lfoot_y_des'):5.1f} {c('lfoot_y_true'):5.1f} {c('rfoot_y_des'):5.1f} {c('rfoot_y_true'):5.1f} | "
          f"{xi[k]*100:5.1f} {(xi[k]-L['lfoot_y_true'][k]-0.036)*100:5.1f} {c('zmp_y_true'):5.1f} {c('zmp_y_des'):5.1f} "
          f"{c('dcm_y_des'):5.1f} {c('dcm_y_meas'):5.1f} {(L['dcm_y_meas'][k]-xi[k])*100:5.1f}")
