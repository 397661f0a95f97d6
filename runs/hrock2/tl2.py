import sys, numpy as np
d = np.genfromtxt(sys.argv[1], delimiter=",", names=True)
t0, t1, st = float(sys.argv[2]), float(sys.argv[3]), int(sys.argv[4])
t = d["t"]
def tdcm(a):
    v = np.convolve(np.gradient(d["com_%s_true" % a], t), np.ones(3) / 3, mode="same")
    return d["com_%s_true" % a] + v / 4.30
X, Y = tdcm("x"), tdcm("y")
mx = 0.5 * (d["lfoot_x_true"] + d["rfoot_x_true"]); my = 0.5 * (d["lfoot_y_true"] + d["rfoot_y_true"])
mxe = 0.5 * (d["lfoot_x_meas"] + d["rfoot_x_meas"]); mye = 0.5 * (d["lfoot_y_meas"] + d["rfoot_y_meas"])
print("t     xiT-mid  xiE-midE  xiDes-midE  zmpDes-midE zmpT-mid | yT-mid yE-midE yDes-midE zdes-midE zT-mid | comErrX(rel) tiltE tiltT  pitL pitR  cL cR")
for i in np.where((t >= t0) & (t <= t1))[0][::st]:
    cex = (d["com_x_meas"][i] - mxe[i]) - (d["com_x_true"][i] - mx[i])
    print("%.2f  %7.3f %7.3f %7.3f %7.3f %7.3f | %7.3f %7.3f %7.3f %7.3f %7.3f | %7.3f %5.1f %5.1f %6.1f %6.1f %d %d" % (
        t[i], X[i] - mx[i], d["dcm_x_meas"][i] - mxe[i], d["dcm_x_des"][i] - mxe[i], d["zmp_x_des"][i] - mxe[i], d["zmp_x_true"][i] - mx[i],
        Y[i] - my[i], d["dcm_y_meas"][i] - mye[i], d["dcm_y_des"][i] - mye[i], d["zmp_y_des"][i] - mye[i], d["zmp_y_true"][i] - my[i],
        cex, d["base_tilt_est_deg"][i], d["base_tilt_true_deg"][i], d["lfoot_pitch_true_deg"][i], d["rfoot_pitch_true_deg"][i], d["contact_left"][i], d["contact_right"][i]))
