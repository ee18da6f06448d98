# Relaxation length over the impact velocity: the default scene hit at 500 to 2000 m/s.
# Faster impacts leave the Table 1 gold's EOS (Grueneisen term in the seed's gamma rho
# form) at this resolution, and the guard stops the run: at 3000 m/s at step 735,
# t = 1.263 ns (c^2 < 0 at rho = 35 320 kg/m3, rho/rho0 = 1.83, in one gold particle);
# at 4000 m/s at step 674, t = 0.908 ns (rho/rho0 = 1.857). Both happen after the
# waves reflected from the left wall arrive; sweeping higher needs a longer water
# column or the gamma_rho0 form (a custom material, see the README).
# Geometry and relax are shared by every run (they do not depend on v0); impact,
# average and analysis run once per velocity. The wall shock reaches the suspension at
# L_f / (c + s v0), earlier the faster the impact, so snapshots count from that moment
# and each run ends 1 ns after it.
base: ../pipeline.yaml
set:
  impact.snapshots_from_contact: true
  impact.snapshots: [-0.4e-9, -0.2e-9, 0.0, 0.2e-9, 0.4e-9, 0.6e-9, 0.8e-9, 1.0e-9]
zip:
  impact.v0: [500.0, 1000.0, 1500.0, 2000.0]
  impact.t_end: [2.2e-9, 1.95e-9, 1.8e-9, 1.65e-9]
