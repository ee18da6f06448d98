# The paper's scene (Egorova et al., "Shock interaction with suspension of metallic
# particles in liquid") reduced to what a 2-core machine runs in under 30 minutes: 1 um
# gold spheres at phi = 0.3 in water, hit at 2000 m/s, P0 = 0, the paper's 4 D x 4 D
# periodic cross-section. experiments/paper-full.yaml is the scene as the paper states
# it (24.3 M particles; `run --dry-run` prints its cost). Results and run times:
# docs/results.md, "The paper's experiment".
#
# The reductions, and what each changes:
# - Water column L_f = 24 um instead of 300 um. The water in front only carries the wall
#   shock to the suspension and delays the waves reflected from the wall and the
#   contact; the shock that reaches the suspension is the same (its state is the wall
#   state of water, whatever the column's length). The price is time: the analysis
#   flags every result that a reflected wave may reach (bounded by the fastest signal),
#   and with 24 um a zone of 5 D behind the front stays clean until 3.3 ns after the
#   shock enters the suspension, when 7.3 D of suspension is shocked; a longer zone is
#   reported as a lower bound ("L >= ...").
# - t_end = 3.3 ns after the shock enters the suspension (7.2 ns): the last snapshot
#   the reflection bound leaves clean is 3.0 ns after it. The solver's defaults (the
#   paper's h = d and star energy split) do not hold this scene that long; the two
#   settings under impact below do (docs/results.md, "Why paper.yaml departs from the
#   solver's defaults"), and the zone then ends inside the shocked suspension.
# - Suspension L_fM = 16 um instead of 150 um: the front crosses about 6 um of it by
#   t_end, and the right wall (moving with the suspension) sees nothing before then.
# - 5 particles per D instead of 15: the one reduction that changes the physics, since
#   each sphere is resolved by about 65 particles instead of 1 770. The relaxation
#   length and the sphere deformation are resolution-dependent quantities; the
#   convergence study (experiments/convergence.yaml) is where their dependence is
#   measured. The plateau states behind the shocks are set by the Hugoniots and do
#   not depend on it.
# 40 x 4 x 4 D at 5 per D: 200 x 20 x 20 = 80 000 particles.
#
# Snapshots are counted from the moment the wall shock enters the suspension, as the
# paper's times are from its 64.3 ns (48.7 ns for Table 1's EOS; here 3.90 ns): the
# paper's Fig. 2 is 0.8 ns after it. Its Figs. 3-5 (11.1, 19.3 and 48 ns after it) lie
# beyond what this scene keeps free of reflections; the later snapshots here follow the
# zone as far as the run goes.
geometry:
  dims: 3
  diameter: 1.0e-6
  particles_per_diameter: 5
  fluid_length: 24.0e-6
  suspension_length: 16.0e-6
  cross_section: 4.0e-6
  phi: 0.3
  seed: 1
  fluid: water
  metal: gold
relax:
  p0: 0.0
impact:
  v0: 2000.0
  t_end: 7.2e-9
  snapshots_from_contact: true
  snapshots: [0.8e-9, 1.2e-9, 1.8e-9, 2.4e-9, 3.0e-9, 3.3e-9]
  cfl: 0.3
  # Both off the solver's defaults (the paper's), both because with the defaults the run
  # stops before t_end: h = 1.3 d keeps the compressed 3D lattice at the wall from
  # rearranging until a wall particle reaches the wall (tests/smoothing.rs), and the
  # centred energy split keeps internal energies on their own P dV path, where the star
  # split drives gold to negative internal energy and an imaginary sound speed
  # (tests/energy_split.rs; docs/method.md). Together the run reaches t_end.
  smoothing: 1.3
  scheme:
    order: first
    energy: centred
  series_count: 250
  checkpoint_interval: 0.5e-9
average:
  bin_width: 0.25
analysis:
  thresholds: [0.1, 0.05, 0.02]
