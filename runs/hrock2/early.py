import numpy as np, sys
tag=sys.argv[1]
for s in range(8):
    d=np.genfromtxt('runs/sw_%s/mpc+position_12.5_%d/run/log.csv'%(tag,s),delimiter=',',names=True)
    t=d['t']; sw=(d['phase']>0.5)&(t>2.3)&(t<3.5)
    i0=np.where(sw)[0]; tl=t[i0[0]]; ttd=t[i0[-1]]+0.01
    f='left' if d['phase'][i0[0]]>1.5 else 'right'; o='right' if f=='left' else 'left'
    c=np.where(sw&(d['contact_'+f]>0.5)&(t>tl+0.1))[0]
    tc=t[c[0]] if len(c) else np.nan
    j=np.searchsorted(t,tc)
    print(s,f,'lift %.2f touch %.2f planned %.2f early %.2f  z_des at touch %.4f  stance lifted max z %.4f pitch stance@touch %.1f'%(tl,tc,ttd,ttd-tc,d[f[0]+'foot_z_des'][j], d[o[0]+'foot_z_true'][j:j+20].max(), d[o[0]+'foot_pitch_true_deg'][j]))
