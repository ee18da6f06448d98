# The default pipeline: a small 3D suspension scene (gold spheres in water, 10 368
# particles) through all five stages, about 40 s on 2 cores. Units are SI. It is a
# smoke test of the whole chain, not the paper's physics: with 4 D of water the waves
# reflected from the left wall reach the suspension about 0.5 ns after the shock does,
# and the analysis flags every result measured later (experiments/paper.yaml is the
# paper's scene).
geometry:
  dims: 3
  diameter: 1.0e-6            # D
  particles_per_diameter: 6
  fluid_length: 4.0e-6        # L_f: pure water in front of the suspension
  suspension_length: 8.0e-6   # L_fM
  cross_section: 2.0e-6       # L_y = L_z, periodic
  phi: 0.3
  seed: 1
  fluid: water
  metal: gold
relax:
  p0: 0.0
impact:
  v0: 2000.0
  # The wall shock (4160 m/s in the wall frame, 6160 m/s relative to the water moving at
  # -v0) reaches the suspension at 0.65 ns; the transmitted shock runs at 1346 m/s.
  t_end: 1.6e-9
  snapshots: [0.2e-9, 0.4e-9, 0.6e-9, 0.8e-9, 1.0e-9, 1.2e-9, 1.4e-9, 1.6e-9]
  cfl: 0.3
  scheme:
    order: first
average:
  bin_width: 0.25             # in D
analysis:
  thresholds: [0.1, 0.05, 0.02]
