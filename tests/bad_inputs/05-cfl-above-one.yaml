# expect: outside (0, 1]
# A copy of an early default pipeline (a small 3D suspension scene, gold spheres in
# water; units SI) with one field made wrong: the error must name the file, the line
# and the field, or the physical reason.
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
  t_end: 4.0e-9
  snapshots: [1.0e-9, 2.0e-9, 3.0e-9, 4.0e-9]
  cfl: 1.5
  scheme:
    order: first
average:
  bin_width: 0.25             # in D
analysis:
  thresholds: [0.1, 0.05, 0.02]
