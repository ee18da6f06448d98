# expect: geometry.cross_section: a periodic cross-section of 1.2e-6 m is less than two kernel supports
# Four particles per D with h = 1.3 d reach 0.63 um: a 1.2 um periodic cross-section
# would see a neighbour and its own periodic image; refused before anything runs,
# not at the impact's first step.
geometry:
  dims: 3
  diameter: 1.0e-6
  particles_per_diameter: 4
  fluid_length: 4.0e-6
  suspension_length: 8.0e-6
  cross_section: 1.2e-6
  phi: 0.3
impact:
  v0: 2000.0
  t_end: 4.0e-9
  smoothing: 1.3
