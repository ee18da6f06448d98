# The paper's scene in its window (paper-window.yaml) at three resolutions, with the
# solver settings of paper.yaml (contact SPH, h = 1.3 d, the centred energy split), the
# seed's own (h = d, the star split) and the Monaghan baseline: do the relaxation
# lengths converge, and do the schemes converge to one answer as the spheres become
# resolved? Lattice nodes per D are whole numbers, so 8 stands for the 7.5 of the
# question. `mesoshock study experiments/window-resolution.yaml --dry-run` gives the
# cost of each run; 10 per D takes hours here, so run the 5 per D rows first (each run
# resumes from its checkpoints when the study is started again).
base: paper-window.yaml
sweep:
  geometry.particles_per_diameter: [5, 8, 10]
zip:
  impact.scheme.kind: [contact, contact, monaghan]
  impact.scheme.energy: [centred, star, star]
  impact.smoothing: [1.3, 1.0, 1.3]
