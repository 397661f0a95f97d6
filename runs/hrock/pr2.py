import sys, numpy as np
d=np.genfromtxt(sys.argv[1]+'/run/log.csv',delimiter=',',names=True)
t0,t1,dt=[float(x) for x in sys.argv[2:5]]
om=4.30
def tdcm(a):
    v=np.gradient(d['com_%s_true'%a],d['t']); v=np.convolve(v,np.ones(3)/3,mode='same'); return d['com_%s_true'%a]+v/om
dx,dy=tdcm('x'),tdcm('y')
print(' t   ph dcmx_d dcmx_m dcmx_T  dcmy_d dcmy_m dcmy_T | comx_m comx_T comy_m comy_T | tilt_T tilt_e | lfz_des lfz_T rfz_des rfz_T | cL cR anc')
for t in np.arange(t0,t1,dt):
    i=np.argmin(abs(d['t']-t))
    print('%.2f %d %6.3f %6.3f %6.3f  %6.3f %6.3f %6.3f | %6.3f %6.3f %6.3f %6.3f | %5.1f %5.1f | %6.3f %6.3f %6.3f %6.3f | %d %d %d'%(d['t'][i],d['phase'][i],d['dcm_x_des'][i],d['dcm_x_meas'][i],dx[i],d['dcm_y_des'][i],d['dcm_y_meas'][i],dy[i],d['com_x_meas'][i],d['com_x_true'][i],d['com_y_meas'][i],d['com_y_true'][i],d['base_tilt_true_deg'][i],d['base_tilt_est_deg'][i],d['lfoot_z_des'][i],d['lfoot_z_true'][i],d['rfoot_z_des'][i],d['rfoot_z_true'][i],d['contact_left'][i],d['contact_right'][i],d['anchor'][i]))
