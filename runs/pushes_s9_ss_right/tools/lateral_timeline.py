import sys, numpy as np
d = sys.argv[1]; t0 = float(sys.argv[2]) if len(sys.argv) > 2 else 4.9; t1 = float(sys.argv[3]) if len(sys.argv) > 3 else 9
step = float(sys.argv[4]) if len(sys.argv) > 4 else 0.04
L = np.genfromtxt(d + "/log.csv", delimiter=",", names=True)
t = L["t"]; dt = np.median(np.diff(t)); w = 4.30
def sm(x, n):
    k = np.ones(n) / n; return np.convolve(x, k, mode="same")
cy = L["com_y_true"]; vy = np.gradient(sm(cy, 3), t); xi_t = cy + vy / w
cx = L["com_x_true"]; vx = np.gradient(sm(cx, 3), t); xix_t = cx + vx / w
zt = sm(L["zmp_y_true"], int(round(0.02 / dt)))
print(f"dt={dt}  cols: t ph cL cR | xi_des xi_meas xi_true (est-true) | zmp_des zmp_true | r_edge(out) r_y l_y | r_roll l_roll base_roll torso_roll | lz  anchor")
for i in range(len(t)):
    if t[i] < t0 - 1e-9 or t[i] > t1: continue
    if abs((t[i] - t0) / step - round((t[i] - t0) / step)) > 1e-3: continue
    ry = L["rfoot_y_true"][i]
    print(f"{t[i]:5.2f} {int(L['phase'][i])} {int(L['contact_left'][i])}{int(L['contact_right'][i])} | {L['dcm_y_des'][i]:+.3f} {L['dcm_y_meas'][i]:+.3f} {xi_t[i]:+.3f} ({L['dcm_y_meas'][i]-xi_t[i]:+.3f}) |"
          f" {L['zmp_y_des'][i]:+.3f} {zt[i]:+.3f} | {ry-0.036:+.3f} {ry:+.3f} {L['lfoot_y_true'][i]:+.3f} | {L['rfoot_roll_true_deg'][i]:+5.1f} {L['lfoot_roll_true_deg'][i]:+5.1f} {L['base_roll_true_deg'][i]:+5.1f} {np.degrees(L['s_torso_roll_meas'][i]):+5.1f} | {L['lfoot_z_true'][i]*1000:5.1f} {int(L['anchor'][i])}")
