import sys, pandas as pd, numpy as np
a = pd.read_csv(sys.argv[1]); b = pd.read_csv(sys.argv[2])
t0, t1, step = float(sys.argv[3]), float(sys.argv[4]), int(sys.argv[5]) if len(sys.argv) > 5 else 2
cols = ["phase","contact_left","contact_right","dcm_y_des","dcm_y_meas","com_y_true","zmp_y_des","zmp_y_true","base_roll_true_deg","lfoot_roll_true_deg","rfoot_roll_true_deg","rfoot_z_true","lfoot_z_true","lfoot_y_true","rfoot_y_true"]
def dcm_true(df):
    om = 4.30; v = np.gradient(df.com_y_true.values, df.t.values); return df.com_y_true.values + v/om
a["xi_true"] = dcm_true(a); b["xi_true"] = dcm_true(b)
cols = cols + ["xi_true"]
m = (a.t >= t0) & (a.t <= t1)
A = a[m].iloc[::step]; B = b.set_index("t").reindex(A.t.values)
pd.set_option("display.width", 250); pd.set_option("display.max_columns", 40)
out = pd.DataFrame({"t": A.t.values})
for c in sys.argv[6].split(",") if len(sys.argv) > 6 else cols:
    out[c+"_a"] = A[c].values; out[c+"_b"] = B[c].values
print(out.round(3).to_string(index=False))
