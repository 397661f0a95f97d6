"""td.py RUN...: for the first right-foot swing after the push (phase 1 = left stance): its true lift-off, its first
true contact, the plan's touchdown (rfoot_z_des back to 0 with phase 0), the target y at contact and at the end, the
true y at contact, the max true left-foot height after the contact, the trunk roll before/after, fell/time."""
import sys, json, numpy as np
def sm(x, n): return np.convolve(x, np.ones(n) / n, mode="same")
for run in sys.argv[1:]:
    L = np.genfromtxt(run + "/log.csv", delimiter=",", names=True); t = L["t"]
    try: s = json.load(open(run + "/summary.json")); fell = s.get("fell"); ft = s.get("fall_time_s")
    except Exception: fell = ft = None
    xi = L["com_y_true"] + np.gradient(sm(L["com_y_true"], 3), t) / 4.3
    k0 = np.argmax((t > 5.3) & (L["phase"] == 1))  # left stance after the push
    cr = L["contact_right"]; cl = L["contact_left"]
    lo = k0 + np.argmax(cr[k0:] == 0)
    tc = lo + np.argmax(cr[lo:] == 1)
    ktd = tc + np.argmax(L["phase"][tc:] != 1)  # plan leaves left stance
    # planned touchdown: rfoot_z_des reaches 0 after lift-off
    kz = lo + 5 + np.argmax(L["rfoot_z_des"][lo + 5:] <= 1e-4)
    end = min(len(t) - 1, tc + 40)
    lz = L["lfoot_z_true"][tc:end].max() * 1000
    print(f"{run.split('/')[-1]:24s} fell {str(fell):5s} {ft}  | R lift {t[lo]:.2f} contact {t[tc]:.2f} plan-td {t[kz]:.2f} "
          f"(early {t[kz]-t[tc]:.2f}) | y tgt@c {L['rfoot_y_des'][tc]*100:6.1f} tgt@td {L['rfoot_y_des'][kz]*100:6.1f} "
          f"true@c {L['rfoot_y_true'][tc]*100:6.1f} nom {L['rfoot_y_des'][lo]*100:6.1f} | L lifts {lz:5.1f} mm | xi@c {xi[tc]*100:5.1f} L {L['lfoot_y_true'][tc]*100:5.1f}"
          f" | xi max {np.nanmax(xi[tc:end])*100:5.1f} | broll@c {L['base_roll_true_deg'][tc]:5.1f}")
