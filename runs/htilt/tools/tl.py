"""Timeline of the estimate against ground truth in one run: tl.py RUN T0 T1 [STEP]
Columns: t, plan phase (0 DS, 1 L stance, 2 R stance as logged), anchor (0 L, 1 R), plant contact flags L R,
true sole rolls L R [deg], true sole heights L R [mm], base tilt true / est [deg], base_y est - true [cm],
DCM y: estimate, truth [cm]; eA: lateral DCM error relative to the anchor sole (estimate - anchor's estimated sole)
- (truth - anchor's true sole) [cm]; eR, eL: the same relative to the right / left sole; ez base z est - true [mm]."""
import sys, numpy as np
w = 4.30
def sm(x, n): return np.convolve(x, np.ones(n) / n, mode="same")
L = np.genfromtxt(sys.argv[1] + "/log.csv", delimiter=",", names=True)
t0, t1 = float(sys.argv[2]), float(sys.argv[3]); step = int(sys.argv[4]) if len(sys.argv) > 4 else 1
t = L["t"]
xi = {a: L[f"com_{a}_true"] + np.gradient(sm(L[f"com_{a}_true"], 3), t) / w for a in "xy"}
eR = (L["dcm_y_meas"] - L["rfoot_y_meas"]) - (xi["y"] - L["rfoot_y_true"])
eL = (L["dcm_y_meas"] - L["lfoot_y_meas"]) - (xi["y"] - L["lfoot_y_true"])
eA = np.where(L["anchor"] == 0, eL, eR)
print(" t    ph A cLR rollL rollR   zL   zR  tiltT tiltE  dBy  | dcmE  dcmT   eA    eR    eL  | ez")
for k in range(len(t)):
    if not (t0 <= t[k] <= t1) or k % step: continue
    print(f"{t[k]:5.2f} {int(L['phase'][k])} {int(L['anchor'][k])} {int(L['contact_left'][k])}{int(L['contact_right'][k])} "
          f"{L['lfoot_roll_true_deg'][k]:5.1f} {L['rfoot_roll_true_deg'][k]:5.1f} {L['lfoot_z_true'][k]*1000:5.1f} "
          f"{L['rfoot_z_true'][k]*1000:5.1f} {L['base_tilt_true_deg'][k]:5.1f} {L['base_tilt_est_deg'][k]:5.1f} "
          f"{(L['base_y_est'][k]-L['base_y_true'][k])*100:5.1f} | {L['dcm_y_meas'][k]*100:5.1f} {xi['y'][k]*100:5.1f} "
          f"{eA[k]*100:5.1f} {eR[k]*100:5.1f} {eL[k]*100:5.1f} | {(L['base_z_est'][k]-L['base_z_true'][k])*1000:5.1f}")
