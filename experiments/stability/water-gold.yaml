# Stability map, scene 1 (experiments/stability.yaml): water onto a solid gold slab in
# 1D, as experiments/validation/water-gold.yaml but short. A column of water
# (-L_f < x < 0) and gold behind it (phi = 1), both moving at -v0 onto the fixed wall
# at x = -L_f: the wall shock runs through the water, reaches the gold at
# t_c = L_f / (c + s v0) (water: c 2560 m/s, s 1.8) and sends a shock into the gold
# and one back into the water, which reaches the wall at t_w (the exact slab
# solution: from 1.72 t_c at 500 m/s onto the lightest metal down to 1.22 t_c at
# 8000 m/s onto the heaviest; the faster, the closer the twice-shocked water is to the Hugoniot
# singularity, rho/rho0 = 2.25, and the faster that shock). The study sets v0 and
# t_end = t_c + 0.9 (t_w - t_c) together: the transmitted shock is then 10 to 20
# spacings inside the metal, and the third shock that the wall sends back (at
# 8000 m/s into water at 2.24 rho0, against the singularity at 2.25) has not formed.
# The metal is long enough (6 um) that the transmitted shock does not reach the right
# wall before t_end either (its reflection there would drive the light metal past its
# EOS at 2000 m/s). 1D because the question is the time integration and the pair terms
# across a strong shock and a density jump, which a line of particles poses as sharply
# as a lattice at a thousandth of the cost: 180 particles (L_f = 12 um, 6 um of metal,
# 10 per um).
geometry:
  dims: 1
  diameter: 1.0e-6
  particles_per_diameter: 10
  fluid_length: 12.0e-6
  suspension_length: 6.0e-6
  cross_section: 1.0e-6
  phi: 1.0
  fluid: water
  metal: gold
impact:
  v0: 2000.0
  t_end: 2.721e-9
  snapshots_from_contact: true
  snapshots: [0.0]
