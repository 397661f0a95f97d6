# An example sweep (`dcmwalk sweep python/dcmwalk/data/sweeps/example.yaml --out runs/sweep`): the four
# architectures over three seeds and two CoM gains, 2 m straight at 0.2 m/s under nominal realism: 24 walks.
# Keys: see python/dcmwalk/sweep.py.
realism: nominal
scenario: {speed: 0.2, distance: 2.0}
architectures: all
seeds: 3
grid:
  wholebody.com_kp: [15, 30]
metrics: [dcm_error_max_m, com_error_max_m, zmp_error_rms_m, zmp_in_polygon_ratio]
