import sys, numpy as np
d = sys.argv[1]; t0 = float(sys.argv[2]); t1 = float(sys.argv[3])
L = np.genfromtxt(d + "/log.csv", delimiter=",", names=True)
t = L["t"]; w = 4.30
def sm(x, n):
    k = np.ones(n) / n; return np.convolve(x, k, mode="same")
cy = L["com_y_true"]; vy = np.gradient(sm(cy, 3), t); xi_t = cy + vy / w
off = L["base_y_est"] - L["base_y_true"]
print(" t     ph cLcR anc | xi_meas xi_true | offset(base est-true) | com err (est-off-true) | xi err - off | lz rz(mm)")
for i in range(len(t)):
    if t[i] < t0 - 1e-9 or t[i] > t1: continue
    print(f"{t[i]:5.2f} {int(L['phase'][i])} {int(L['contact_left'][i])}{int(L['contact_right'][i])} {int(L['anchor'][i])} | {L['dcm_y_meas'][i]:+.3f} {xi_t[i]:+.3f} | {off[i]:+.4f} | {L['com_y_meas'][i]-off[i]-cy[i]:+.4f} | {L['dcm_y_meas'][i]-off[i]-xi_t[i]:+.4f} | {L['lfoot_z_true'][i]*1000:5.1f} {L['rfoot_z_true'][i]*1000:5.1f}")
