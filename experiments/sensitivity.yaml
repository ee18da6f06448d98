# How short the water column and how narrow the cross-section of the paper's scene can
# be before the relaxation length moves ("model no more than a scene needs").
#
# Every run is paper.yaml (5 particles per D, h = 1.3 d, centred energy split) with one
# thing changed, and every run ends 3.3 ns after the shock reaches the suspension
# (t_end = t_contact + 3.3 ns, t_contact = L_f / (4160 + 2000) m/s: the shock runs at
# 4160 m/s from the wall into water that comes at it at 2000 m/s), so all runs have the
# same snapshots after contact; the analysis flags those a wave reflected from the wall
# may have reached, and reads its headline numbers at the last clean one; it also
# writes each length's mean and sd over the clean snapshots that see the whole zone
# (relaxation_length_D_<thr>_mean, _sd, _snapshots). The seed case places the spheres
# three ways at each cross-section: how much the length moves with the placement alone
# sets what a 5 % change means, and the mean over seeds is what to compare.
#
#   mesoshock study experiments/sensitivity.yaml
#
# Results and run times: docs/results.md, "How short the water column and how narrow
# the cross-section can be".
cases:
  - name: cross-section
    base: paper.yaml
    sweep: {geometry.cross_section: [2.0e-6, 3.0e-6, 4.0e-6]}
  - name: water-length
    base: paper.yaml
    zip:
      geometry.fluid_length: [6.0e-6, 12.0e-6, 24.0e-6]
      impact.t_end: [4.28e-9, 5.25e-9, 7.2e-9]
  - name: seed
    base: paper.yaml
    sweep: {geometry.cross_section: [2.0e-6, 3.0e-6, 4.0e-6], geometry.seed: [1, 2, 3]}
