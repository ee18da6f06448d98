# The paper's question at the paper's times, over resolution: the paper's scene in its
# window (paper-window.yaml: the 4 D x 4 D cross-section, to 19.8 ns after the
# contact, snapshots at the paper's 0.8, 11.1 and 19.3 ns and between) at 5, 8 and 10
# particles per D, with the solver settings of paper.yaml (contact SPH, h = 1.3 d,
# the centred energy split) and the leapfrog, which in a window gives SSP-RK2's
# lengths at about 0.57 of the cost (docs/window.md). Lattice nodes per D are whole
# numbers, so 8 stands for the question's 7.5.
#
# The 5 per D run takes minutes on two cores, 8 per D hours, 10 per D several (the
# dry run prints each); a run resumes from its checkpoints when the study is started
# again, so `mesoshock study experiments/paper-window-resolution.yaml` can be stopped
# and resumed across sessions.
base: paper-window.yaml
set:
  impact.scheme.integrator: leapfrog
sweep:
  geometry.particles_per_diameter: [5, 8, 10]
