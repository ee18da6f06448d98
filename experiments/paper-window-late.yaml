# The paper's scene at its late time (Fig. 5, 48 ns after the shock enters the
# suspension), in a window that follows the transmitted shock (geometry.window,
# docs/window.md). The same scene as paper-window.yaml, which stops after Fig. 4
# (19.3 ns); this one goes on to Fig. 5, cutting into a buffer behind the zone all the
# way (the buffer's disturbance, about 1 % of the jump, is measured in docs/window.md).
# `mesoshock run experiments/paper-window-late.yaml --dry-run` prints the cost beside
# the full box's.
geometry:
  dims: 3
  diameter: 1.0e-6
  particles_per_diameter: 5
  fluid_length: 300.0e-6
  suspension_length: 200.0e-6
  cross_section: 4.0e-6
  phi: 0.3
  seed: 1
  fluid: water
  metal: gold
  window:
    fluid: 4.0e-6
    ahead: 2.0e-6
    behind: 16.0e-6
relax:
  p0: 0.0
impact:
  v0: 2000.0
  t_end: 96.8e-9
  snapshots_from_contact: true
  snapshots: [0.8e-9, 3.0e-9, 6.0e-9, 8.0e-9, 11.1e-9, 13.0e-9, 15.0e-9, 17.0e-9, 19.3e-9,
              25.0e-9, 30.0e-9, 35.0e-9, 40.0e-9, 44.0e-9, 48.0e-9]
  cfl: 0.3
  smoothing: 1.3
  scheme:
    order: first
    energy: centred
  series_count: 250
  checkpoint_interval: 2.0e-9
average:
  bin_width: 0.25
analysis:
  thresholds: [0.1, 0.05, 0.02]
