# Does the paper's relaxation zone converge with resolution, and do the schemes agree
# as the spheres become resolved? The paper's scene in its window (paper-window.yaml)
# at 5, 8 and 10 particles per D, each with the solver settings of paper.yaml
# (contact SPH, h = 1.3 d, the centred energy split), the seed's own (h = d, the star
# split) and the Monaghan baseline. Lattice nodes per D are whole numbers, so 8 stands
# for the 7.5 of the question.
#
# Sized to be affordable: the zone is steady from about 3 ns after the contact on
# (docs/window.md), so the runs stop at 6 ns after it (at 5 per D the window first
# cuts into its buffer about 5.3 ns after the contact; docs/window.md measures what a
# cut sends back); and the cross-section is 3 D, not 4 D, which holds 0.56 times the
# particles. The
# 5 per D rows take minutes, 8 per D about an hour each on two cores, 10 per D several;
# a run resumes from its checkpoints when the study is started again, so
# `mesoshock study experiments/window-resolution.yaml` can be stopped and resumed.
base: paper-window.yaml
set:
  geometry.cross_section: 3.0e-6
  impact.t_end: 54.8e-9
  impact.snapshots: [0.8e-9, 2.0e-9, 3.0e-9, 4.0e-9, 5.0e-9, 6.0e-9]
  impact.checkpoint_interval: 1.0e-9
sweep:
  geometry.particles_per_diameter: [5, 8, 10]
zip:
  impact.scheme.kind: [contact, contact, monaghan]
  impact.scheme.energy: [centred, star, star]
  impact.smoothing: [1.3, 1.0, 1.3]
