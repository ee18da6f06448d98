# Relaxation length over the impact velocity: the default scene hit at 500 to 3000 m/s.
# Geometry and relax are shared by the runs of a case (they do not depend on v0);
# impact, average and analysis run once per velocity. The wall shock reaches the
# suspension at L_f / (c + s v0), earlier the faster the impact, so snapshots count
# from that moment and each run ends 1 ns after it.
#
# Above 2000 m/s the Table 1 gold leaves its EOS (the Grueneisen term in the seed's
# gamma rho form has c^2 < 0 past rho/rho0 = 1.842) in a few gold particles, and the
# guard stops the run. Measured (2026-12-17): at 3000 m/s at step 735, t = 1.263 ns
# (rho/rho0 = 1.83); at 4000 m/s at step 674, t = 0.908 ns (1.857). A longer water
# column does not cure it: with 12 um of water the 3000 m/s run still stops 1.2-1.4 ns
# after contact (at 1.75 rho0 with this file's scheme, at 1.86 with the centred energy
# split and h = 1.3 d), and at 4000 m/s 0.9 ns after it (1.93 rho0, centred, 1.3 d).
# So the second case takes gold with the same Hugoniot in the common gamma0 rho0 form
# (no such limit before the Hugoniot's own at 3.1 rho0), which also needs the centred
# energy split and h = 1.3 d: with this file's scheme the water at the fixed wall
# collapses the time step when the reflected wave comes back (3000 m/s at 1.51 ns,
# 4000 m/s at 1.07 ns). At 3000 m/s that runs through; its zone fills the shocked
# suspension and the reflection reaches it 0.4 ns after contact, so its lengths are
# lower bounds, flagged. 4000 m/s is not in the file: with the gamma0 rho0 gold, the
# centred split and h = 1.3 d its time step fell from 0.76 fs to 0.18 fs between 0.6
# and 0.9 ns after contact (t = 1.02 to 1.31 ns), then so far that the run had not
# gone 0.15 ns further in 21 min, when it was stopped.
set:
  impact.snapshots_from_contact: true
  impact.snapshots: [-0.4e-9, -0.2e-9, 0.0, 0.2e-9, 0.4e-9, 0.6e-9, 0.8e-9, 1.0e-9]
cases:
  - name: table-1 gold
    base: ../pipeline.yaml
    zip:
      impact.v0: [500.0, 1000.0, 1500.0, 2000.0]
      impact.t_end: [2.2e-9, 1.95e-9, 1.8e-9, 1.65e-9]
  - name: gamma0 rho0 gold
    base: ../pipeline.yaml
    set:
      materials: [{name: gold_g0, rho0: 19320.0, c: 1593.0, s: 1.477, gamma: 2.05,
                   form: gamma_rho0}]
      geometry.metal: gold_g0
      impact.scheme.energy: centred
      impact.smoothing: 1.3
    zip:
      impact.v0: [3000.0]
      impact.t_end: [1.55e-9]
