import sys, numpy as np
d=np.genfromtxt(sys.argv[1]+'/run/log.csv',delimiter=',',names=True)
t0,t1,dt=[float(x) for x in sys.argv[2:5]]
v=np.gradient(d['com_x_true'],d['t']); vy=np.gradient(d['com_y_true'],d['t'])
print(' t    w ph  dcmx_d dcmx_m dcmx_e  dcmy_d dcmy_m dcmy_e | zx_des zx_meas zx_true  zy_des zy_meas zy_true | comx_t comy_t | cL cR anchor ik dcm | baseroll_t/d basepitch_t/d')
for t in np.arange(t0,t1,dt):
    i=np.argmin(abs(d['t']-t))
    print('%.2f %d %d  %6.3f %6.3f %6.3f  %6.3f %6.3f %6.3f | %6.3f %6.3f %6.3f  %6.3f %6.3f %6.3f | %6.3f %6.3f | %d %d %d %d %d | %5.1f %5.1f %5.1f %5.1f'%(d['t'][i],d['walking'][i],d['phase'][i],d['dcm_x_des'][i],d['dcm_x_meas'][i],d['dcm_x_edge'][i],d['dcm_y_des'][i],d['dcm_y_meas'][i],d['dcm_y_edge'][i],d['zmp_x_des'][i],d['zmp_x_meas'][i],d['zmp_x_true'][i],d['zmp_y_des'][i],d['zmp_y_meas'][i],d['zmp_y_true'][i],d['com_x_true'][i],d['com_y_true'][i],d['contact_left'][i],d['contact_right'][i],d['anchor'][i],d['ik_status'][i],d['dcm_status'][i],d['base_roll_true_deg'][i],d['base_roll_des_deg'][i],d['base_pitch_true_deg'][i],d['base_pitch_des_deg'][i]))
