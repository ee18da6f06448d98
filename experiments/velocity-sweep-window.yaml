# Relaxation length over the impact velocity, in the paper's window (paper-window.yaml:
# phi 0.3, the 4 D x 4 D cross-section, 5 per D, h = 1.3 d, the centred energy split),
# so that the zones the full-box sweep (velocity-sweep.yaml) could only bound, the 0.02
# zone at 500 m/s above all, are measured. Each run goes to 8 ns after the shock enters
# the suspension (cutting into its buffer once 16 um lie behind the front); the wall
# shock reaches the suspension 86.7, 68.8, 57.0 and 48.7 ns after the impact at 500,
# 1000, 1500 and 2000 m/s, which sets each t_end. `mesoshock study experiments/velocity-sweep-window.yaml --dry-run`
# gives the runs; each run's own `mesoshock run --dry-run` cost is minutes to tens of
# minutes on two cores.
base: paper-window.yaml
set:
  impact.snapshots: [0.8e-9, 2.0e-9, 3.0e-9, 4.0e-9, 5.0e-9, 6.0e-9, 8.0e-9]
zip:
  impact.v0: [500.0, 1000.0, 1500.0, 2000.0]
  impact.t_end: [94.8e-9, 76.9e-9, 65.1e-9, 56.8e-9]
