# expect: impact.smoothing: smoothing 0.8 is outside [1, 2]
geometry:
  dims: 1
  diameter: 1.0e-6
  particles_per_diameter: 20
  fluid_length: 10.0e-6
  suspension_length: 5.0e-6
  cross_section: 1.0e-6
  phi: 0.0
impact:
  v0: 2000.0
  t_end: 1.0e-9
  smoothing: 0.8
  scheme:
    order: first

