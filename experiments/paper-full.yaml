# The paper's scene exactly as the paper (Egorova, Mursov, Zhakhovsky, Parshikov, "Shock
# interaction with suspension of metallic particles in liquid") states it (section 3):
# 1 um gold spheres at phi = 0.3 in water, L_f = 300 um, L_fM = 150 um, L_y = L_z = 4 D,
# 15 SPH particles per D (60 across the cross-section): 6750 x 60 x 60 = 24.3 M
# particles, P0 = 0, v0 = 2000 m/s. It is far beyond a 2-core machine: `mesoshock run
# experiments/paper-full.yaml --dry-run` prints its particle count, memory and an
# estimate of its cost from the measured throughput (docs/results.md quotes it);
# experiments/paper.yaml is the reduced scene that runs on two cores, and
# experiments/paper-window.yaml follows the paper's times in a window.
#
# Snapshot times are counted from the moment the wall shock enters the suspension, as
# the paper's are from its 64.3 ns (with Table 1's EOS that moment is 48.7 ns: the
# paper's clock does not match its own EOS, see the analysis' paper_note). Figs. 2, 3
# and 4 are at 65.1, 75.4 and 83.6 ns, i.e. 0.8, 11.1 and 19.3 ns after it. Fig. 5 is
# at 112.3 ns (48.0 ns after it), but with Table 1's EOS the transmitted shock crosses
# the 150 um of suspension in 44.8 ns, so the last snapshot is taken at 44.0 ns, before
# the shock meets the right wall.
geometry:
  dims: 3
  diameter: 1.0e-6
  particles_per_diameter: 15
  fluid_length: 300.0e-6
  suspension_length: 150.0e-6
  cross_section: 4.0e-6
  phi: 0.3
  seed: 1
  fluid: water
  metal: gold
relax:
  p0: 0.0
impact:
  v0: 2000.0
  t_end: 93.0e-9
  snapshots_from_contact: true
  snapshots: [0.8e-9, 11.1e-9, 19.3e-9, 44.0e-9]
  cfl: 0.3
  scheme:
    order: first
  checkpoint_interval: 1.0e-9
average:
  bin_width: 0.25
analysis:
  thresholds: [0.1, 0.05, 0.02]
