# Gold onto the wall at 2000 m/s (docs/validation.md), in 1D: a column
# of liquid gold alone (phi = 0, gold as the fluid) moving at -2000 m/s hits the fixed
# wall at x = -L_f. Exact (Table 1 gold, Us = 1593 + 1.477 Up from rest): Us =
# 4547 m/s, so behind the wall shock the gold is at rest at P = rho0 Us Up =
# 175.70 GPa and rho = 34 490.8 kg/m3 (rho/rho0 = 1.785, close to where this EOS
# loses its sound speed, 1.842), and the shock runs at 2547 m/s in the wall frame. The
# step is exact for the whole box until the shock reaches the right wall at
# (L_f + L_fM) / Us = 4.398 ns.
#
# With phi = 0 the diameter is only the length unit (spacing D / 20 = 50 nm, 400
# particles). `mesoshock run experiments/validation/gold-wall.yaml`.
geometry:
  dims: 1
  diameter: 1.0e-6
  particles_per_diameter: 20
  fluid_length: 15.0e-6
  suspension_length: 5.0e-6
  cross_section: 1.0e-6
  phi: 0.0
  fluid: gold
impact:
  v0: 2000.0
  t_end: 4.0e-9
  snapshots: [0.5e-9, 1.0e-9, 1.5e-9, 2.0e-9, 2.5e-9, 3.0e-9, 3.5e-9, 4.0e-9]
