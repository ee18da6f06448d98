# Water onto gold (docs/validation.md), in 1D: a column of water
# (-L_f < x < 0) and a solid slab of gold behind it (phi = 1: the whole suspension
# region 0 < x < L_fM is gold, no random addition), both moving at -2000 m/s onto the
# fixed wall at x = -L_f. The wall shock (12.32 GPa, water at rest, 4160 m/s) reaches
# the gold at L_f / 6160 = 4.870 ns; there the shocked water meets the gold still
# moving at -2000 m/s, and the contact state is the exact impedance match of the
# water's second-shock Hugoniot (from the wall state, 1480.8 kg/m3) against gold's
# Hugoniot from rest (the equilibrium mixture at phi = 1 is gold): contact pressure
# 31.336 GPa, contact velocity -1360.74 m/s, gold behind the transmitted shock at
# 25 827 kg/m3, transmitted shock at 537.19 m/s in the wall frame (2537.19 m/s into the
# gold). The analysis prints these beside the simulated values (and the water plateau
# before the contact against 12.32 GPa). The reshock reflected into the water comes
# back from the wall about 3.5 ns later; the analysis flags the snapshots it may have
# reached (from 8.5 ns on) and measures at the last one before. There it also writes
# the particles' L1 errors against the exact whole-box solution of the slab:
# the reflected shock (9437 m/s into the wall-shocked water, which it compresses to
# 1730.2 kg/m3) reaches the wall at 7.02 ns, and the third shock that brings the water
# to rest there (64.19 GPa) meets the contact at 8.26 ns, the end of the exact window.
#
# Why not the two-block test of tests/exact_wall.rs (water at 1000 m/s onto gold at
# rest: 109.38 m/s, 3.708 GPa): there water at its reference state hits gold directly,
# so both Hugoniots start from rest. In this scene water and gold move together, and
# only the wall shock brings them into contact, so the water side starts from the
# shocked state and the contact pressure is set by a reshock, not by the first shock.
# The two-block problem needs the two regions at different velocities, which the
# impact scene (one v0 for everything) does not have.
#
# Spacing D / 10 = 100 nm, 420 particles; the water column is long so that the
# transmitted shock crosses 16 spacings before the reflection returns:
# `mesoshock run experiments/validation/water-gold.yaml`.
geometry:
  dims: 1
  diameter: 1.0e-6
  particles_per_diameter: 10
  fluid_length: 30.0e-6
  suspension_length: 12.0e-6
  cross_section: 1.0e-6
  phi: 1.0
  fluid: water
  metal: gold
impact:
  v0: 2000.0
  t_end: 8.0e-9
  snapshots: [1.0e-9, 2.0e-9, 3.0e-9, 4.0e-9, 4.5e-9, 5.0e-9, 5.5e-9, 6.0e-9, 6.5e-9, 7.0e-9,
              7.5e-9, 8.0e-9]
