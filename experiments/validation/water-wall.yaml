# Water onto the wall at 2000 m/s (docs/validation.md), in 1D: a column
# of water alone (phi = 0) moving at -2000 m/s hits the fixed wall at x = -L_f. Exact
# (Table 1 water, linear Hugoniot Us = c + s Up from rest): the water behind the wall
# shock is at rest at P = rho0 Us Up = 12.32 GPa, rho = rho0 Us / (Us - Up) =
# 1480.8 kg/m3, and the shock runs at Us - v0 = 2560 + 1.8 * 2000 - 2000 = 4160 m/s in
# the wall frame. The right wall moves with the water, so that step is the exact
# solution of the whole box until the shock reaches the right wall at
# (L_f + L_fM) / Us = 3.247 ns. The analysis prints the fitted shock speed and the
# plateau behind the front at the last snapshot before then against these numbers, and
# the L1 errors of the particles against the exact step.
#
# With phi = 0 there are no inclusions: the diameter is only the length unit of the
# lattice spacing (D / 20 = 50 nm, 400 particles), the bins and the plateau margin.
# `mesoshock run experiments/validation/water-wall.yaml`.
geometry:
  dims: 1
  diameter: 1.0e-6
  particles_per_diameter: 20
  fluid_length: 15.0e-6
  suspension_length: 5.0e-6
  cross_section: 1.0e-6
  phi: 0.0
  fluid: water
impact:
  v0: 2000.0
  t_end: 3.0e-9
  snapshots: [0.5e-9, 1.0e-9, 1.5e-9, 2.0e-9, 2.5e-9, 3.0e-9]
