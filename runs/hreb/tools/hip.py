"""hip.py RUN ERRFILE T0 T1 [STEP]: hip strategy's lateral error (e_h.y), k_hip roll, solution roll momentum, beside
phase, contacts, torso roll des/meas [deg], base roll true, rfoot/lfoot roll true, true DCM y, feet y true, CoP true"""
import sys, numpy as np
w = 4.30
def sm(x, n): return np.convolve(x, np.ones(n) / n, mode="same")
L = np.genfromtxt(sys.argv[1] + "/log.csv", delimiter=",", names=True)
H = np.array([[float(v) for v in l.split()[1:]] for l in open(sys.argv[2]) if l.startswith("HIP")])
t0, t1 = float(sys.argv[3]), float(sys.argv[4]); step = int(sys.argv[5]) if len(sys.argv) > 5 else 1
t = L["t"]; n = min(len(t), len(H))
xi = L["com_y_true"] + np.gradient(sm(L["com_y_true"], 3), t) / w
print("  t   ph cLR  e_y[cm] k_hip  k_sol | trD  trM  bRoll rfR  lfR |  xiT   lyT   ryT  copT zmpD")
for k in range(n):
    if not (t0 <= t[k] <= t1) or k % step: continue
    d = np.degrees
    print(f"{t[k]:5.2f} {int(L['phase'][k])} {int(L['contact_left'][k])}{int(L['contact_right'][k])} {H[k,0]*100:6.1f} {H[k,1]:6.2f} {H[k,2]:6.2f} | "
          f"{d(L['s_torso_roll_des'][k]):5.1f} {d(L['s_torso_roll_meas'][k]):5.1f} {L['base_roll_true_deg'][k]:5.1f} "
          f"{L['rfoot_roll_true_deg'][k]:5.1f} {L['lfoot_roll_true_deg'][k]:5.1f} | {xi[k]*100:5.1f} {L['lfoot_y_true'][k]*100:5.1f} "
          f"{L['rfoot_y_true'][k]*100:5.1f} {L['zmp_y_true'][k]*100:5.1f} {L['zmp_y_des'][k]*100:5.1f}")
