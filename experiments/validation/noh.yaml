# The planar Noh problem (W. F. Noh, J. Comput. Phys. 72, 1987; docs/validation.md):
# cold ideal gas (gamma 5/3, rho 1, p 0) moving at u = -1 onto the
# fixed wall at x = -L_f = -0.5, run to t = 0.6. It is the impact scene with the gas as
# the fluid alone (phi = 0, v0 = 1; relax at P0 = 0 leaves it at rho0 = 1, e = 0), and
# the right wall moves with the gas, as in Noh's problem. Exact: the shock leaves the
# wall at (gamma - 1) v0 / 2 = 1/3; behind it the gas is at rest with
# rho = (gamma + 1)/(gamma - 1) = 4 and p = rho0 v0^2 (gamma + 1)/2 = 4/3; ahead it is
# unchanged. At t = 0.6 the shock is at x = -0.5 + 0.2 = -0.3. The analysis prints the
# fitted shock speed and the plateau (sampled 1 D clear of the wall, past the wall
# heating, and of the front) against these, and the L1 errors of rho, u and P over all
# particles. Units are those of the problem (SI, all of order one).
#
# 400 particles (spacing D / 4 = 0.0025 on a unit column):
# `mesoshock run experiments/validation/noh.yaml`.
materials:
  - {name: noh-gas, kind: ideal_gas, gamma: 1.6666666666666667, rho0: 1.0}
geometry:
  dims: 1
  diameter: 0.01
  particles_per_diameter: 4
  fluid_length: 0.5
  suspension_length: 0.5
  cross_section: 0.01
  phi: 0.0
  fluid: noh-gas
impact:
  v0: 1.0
  t_end: 0.6
  snapshots: [0.1, 0.2, 0.3, 0.4, 0.5, 0.6]
analysis:
  margin: 1.0
