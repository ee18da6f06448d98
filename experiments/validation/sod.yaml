# Sod's shock tube (G. A. Sod, J. Comput. Phys. 27, 1978; docs/validation.md): ideal
# gas (gamma 1.4) at rest in a unit tube between fixed walls, left of the
# diaphragm at x = 0 rho 1, p 1, right of it rho 0.125, p 0.1, run to t = 0.2. The two
# states are geometry.initial (the fluid region x < 0 and the suspension region x > 0,
# both gas: phi = 0), nothing is relaxed and nothing is hit (v0 = 0). Exact Riemann
# solution (Toro, Riemann Solvers, 3rd ed., Tables 4.2-4.3): a rarefaction to the left
# (head at -1.1832 t, tail at -0.0703 t), the contact at u* = 0.92745, a shock to the
# right at 1.75216, at t = 0.2 at x = 0.35043; star pressure p* = 0.30313, densities
# 0.42632 left of the contact and 0.26557 right of it. The first wave reaches a wall at
# 0.5 / 1.75216 = 0.285. The analysis prints p*, u*, both star densities and the shock
# position against these (plateaus sampled 2 D inside the wave edges and the contact),
# and the L1 errors of rho, u and P over all particles against the exact solution.
# Units are those of the problem (SI, all of order one).
#
# 400 particles of equal volume (spacing D / 4 = 0.0025): the masses carry the 8 : 1
# density jump: `mesoshock run experiments/validation/sod.yaml`.
materials:
  # rho0 is where an impact scene would fill the gas; the tube's states replace it.
  - {name: sod-gas, kind: ideal_gas, gamma: 1.4, rho0: 1.0}
geometry:
  dims: 1
  diameter: 0.01
  particles_per_diameter: 4
  fluid_length: 0.5
  suspension_length: 0.5
  cross_section: 0.01
  phi: 0.0
  fluid: sod-gas
  initial:
    fluid: {rho: 1.0, p: 1.0}
    suspension: {rho: 0.125, p: 0.1}
impact:
  v0: 0.0
  t_end: 0.2
  snapshots: [0.05, 0.1, 0.15, 0.2]
analysis:
  margin: 2.0
