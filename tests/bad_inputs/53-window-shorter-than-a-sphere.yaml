# expect: geometry.window.behind: 5e-7 m is less than one inclusion diameter
# The relaxation zone behind the front would leave through the piston.
geometry:
  dims: 1
  diameter: 1.0e-6
  particles_per_diameter: 10
  fluid_length: 10.0e-6
  suspension_length: 20.0e-6
  cross_section: 1.0e-6
  phi: 0.3
  window:
    fluid: 2.0e-6
    ahead: 1.0e-6
    behind: 0.5e-6
impact:
  v0: 2000.0
  t_end: 5.0e-9
  snapshots_from_contact: true
