import numpy as np, sys, glob, os
for tag in sys.argv[1:]:
    out = []
    for f in sorted(glob.glob('runs/sw_%s/*/run/log.csv' % tag)):
        d = np.genfromtxt(f, delimiter=',', names=True); t = d['t']
        w = (t > 2.8) & (t < 5.95)
        bad = np.zeros(len(t), bool)
        for ft in ('lfoot', 'rfoot'):
            bad |= (np.abs(d[ft + '_z_true']) > 0.002) | (np.abs(d[ft + '_pitch_true_deg']) > 2.0)
        b = np.where(w & bad)[0]
        fell = t[-1] < 5.9
        out.append((os.path.basename(os.path.dirname(os.path.dirname(f))), 'fell' if fell else '%.2f' % (t[b[-1]] if len(b) else 2.8)))
    print(tag, ' '.join('%s:%s' % (a.split('_')[-1], b) for a, b in out))
