# expect: relax.p0: a window lets the undisturbed lattice in as it stands at P0 = 0
# A window takes its unshocked suspension from the lattice at rest; a pre-pressure
# would need the relaxed state to enter instead.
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
    behind: 5.0e-6
relax:
  p0: 1.0e8
impact:
  v0: 2000.0
  t_end: 5.0e-9
  snapshots_from_contact: true
