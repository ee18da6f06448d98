# Relaxation length over the impact velocity on the paper's scene (paper.yaml: 1 um
# gold at phi = 0.3 in water, 5 particles per D, 24 um of water, 16 um of suspension,
# h = 1.3 d, the centred energy split). Geometry and relax are shared with paper.yaml
# (they do not depend on v0); impact, average and analysis run once per velocity, and
# the 2000 m/s run is paper.yaml's own.
#
# The wall shock enters the suspension at L_f / (c + s v0) for Table 1 water (6.94,
# 5.50, 4.56, 3.90, 3.02 ns at 500, 1000, 1500, 2000, 3000 m/s). Snapshots count from
# that moment (paper.yaml's, 0.8 to 3.3 ns after it, and later ones where the impact is
# slower). The slower the impact, the longer the zone, but the slower the reflected
# waves too, so the slower runs go on longer; the analysis flags every snapshot a wave
# reflected from a wall may have reached and the summary reads the last one before
# that. Results, run times and the snapshot each run is read at: docs/results.md, "The
# relaxation length over v0".
#
# Above 2000 m/s the Table 1 gold leaves its EOS: its Grueneisen term in the paper's
# gamma rho form has c^2 < 0 past rho/rho0 = 1.842, which the shocked gold reaches at
# 3000 m/s and above. So the second case takes gold with the same Hugoniot in the
# common gamma0 rho0 form (no such limit before the Hugoniot's own at 3.1 rho0).
#
# 4000 m/s is not in the file: there the Table 1 water gives out. The water at the
# contact, squeezed between the wall shock and the gold, approaches the linear
# Hugoniot's singular compression s / (s - 1) = 2.25, where this EOS's pressure and
# sound speed diverge and the CFL step falls with them (docs/results.md describes the
# run). It needs a water EOS that holds past 2.2 rho0, not another solver setting.
set:
  impact.snapshots_from_contact: true
cases:
  - name: table-1 gold
    base: paper.yaml
    zip:
      impact.v0: [500.0, 1000.0, 1500.0, 2000.0]
      impact.t_end: [14.94e-9, 11.51e-9, 9.07e-9, 7.2e-9]
      impact.snapshots:
        - [0.8e-9, 1.2e-9, 1.8e-9, 2.4e-9, 3.0e-9, 3.3e-9, 4.0e-9, 5.0e-9, 6.0e-9, 7.0e-9, 8.0e-9]
        - [0.8e-9, 1.2e-9, 1.8e-9, 2.4e-9, 3.0e-9, 3.3e-9, 4.0e-9, 5.0e-9, 6.0e-9]
        - [0.8e-9, 1.2e-9, 1.8e-9, 2.4e-9, 3.0e-9, 3.3e-9, 4.0e-9, 4.5e-9]
        - [0.8e-9, 1.2e-9, 1.8e-9, 2.4e-9, 3.0e-9, 3.3e-9]
  - name: gamma0 rho0 gold
    base: paper.yaml
    set:
      materials: [{name: gold_g0, rho0: 19320.0, c: 1593.0, s: 1.477, gamma: 2.05,
                   form: gamma_rho0}]
      geometry.metal: gold_g0
    zip:
      impact.v0: [3000.0]
      impact.t_end: [6.32e-9]
