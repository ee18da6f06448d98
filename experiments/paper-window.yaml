# The paper's scene (1 um gold spheres at phi 0.3 in water, hit at 2000 m/s; Egorova
# et al., docs/results.md) at the paper's first three times, in a window that follows
# the transmitted shock (geometry.window, docs/window.md): the 4 D x 4 D periodic
# cross-section, snapshots at the paper's event-aligned times (0.8 ns after the shock
# enters the suspension: Fig. 2; 11.1 ns: Fig. 3; 19.3 ns: Fig. 4) and between;
# paper-window-late.yaml goes on to Fig. 5 (48 ns).
#
# The box is the paper's own, virtually: 300 um of water (the shock reaches the
# suspension 48.7 ns after the impact, as in the paper's 64.3 ns for its EOS), and
# 200 um of suspension. Only the window holds particles: 4 um of the water, already in
# its wall-shock state, 2 um of unshocked suspension ahead of the front, and up to
# 16 um of material behind it (over twice the 0.02 v0 zone measured at 8 per D; what
# lies farther back is cut into a buffer that lets waves out, docs/window.md); the
# rest of the box never needs to exist.
#
# The solver settings are those of experiments/paper.yaml (h = 1.3 d, the centred
# energy split); experiments/window-resolution.yaml runs this file at 5, 8 and 10 per
# D with these settings, the seed's (h = d, the star split) and the Monaghan baseline.
# `mesoshock run experiments/paper-window.yaml --dry-run` prints the cost beside the
# full box's.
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
  t_end: 68.5e-9
  snapshots_from_contact: true
  snapshots: [0.8e-9, 3.0e-9, 6.0e-9, 8.0e-9, 11.1e-9, 13.0e-9, 15.0e-9, 17.0e-9, 19.3e-9]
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
