"""Timeline with the diagnostic columns (runs/htilt/diag_columns.patch): tl2.py RUN T0 T1 [STEP]
t, phase, anchor, plant contacts, F/T normal force L R [N], CoP y in sole L R [cm], base roll true / est [deg],
sole roll true / est L, R [deg], true sole z L R [mm], eA lateral DCM error rel. anchor sole [cm]."""
import sys, numpy as np
w = 4.30
def sm(x, n): return np.convolve(x, np.ones(n) / n, mode="same")
L = np.genfromtxt(sys.argv[1] + "/log.csv", delimiter=",", names=True)
t0, t1 = float(sys.argv[2]), float(sys.argv[3]); step = int(sys.argv[4]) if len(sys.argv) > 4 else 1
t = L["t"]
xi = L["com_y_true"] + np.gradient(sm(L["com_y_true"], 3), t) / w
eR = (L["dcm_y_meas"] - L["rfoot_y_meas"]) - (xi - L["rfoot_y_true"])
eL = (L["dcm_y_meas"] - L["lfoot_y_meas"]) - (xi - L["lfoot_y_true"])
eA = np.where(L["anchor"] == 0, eL, eR)
print(" t   ph A cLR   fzL   fzR  copL  copR | rollB T/E   | rollL T/E  | rollR T/E  |  zL   zR  |  eA")
for k in range(len(t)):
    if not (t0 <= t[k] <= t1) or k % step: continue
    g = lambda c: L[c][k]
    print(f"{t[k]:5.2f} {int(g('phase'))} {int(g('anchor'))} {int(g('contact_left'))}{int(g('contact_right'))} "
          f"{g('fz_L'):5.0f} {g('fz_R'):5.0f} {g('cop_L_y')*100:5.1f} {g('cop_R_y')*100:5.1f} | "
          f"{g('base_roll_true_deg'):5.1f} {g('base_roll_est_deg'):5.1f} | {g('lfoot_roll_true_deg'):5.1f} "
          f"{g('lfoot_roll_est_deg'):5.1f} | {g('rfoot_roll_true_deg'):5.1f} {g('rfoot_roll_est_deg'):5.1f} | "
          f"{g('lfoot_z_true')*1000:4.1f} {g('rfoot_z_true')*1000:4.1f} | {eA[k]*100:5.1f}")
