# Speed against accuracy: every exact case at several resolutions with each
# scheme, the same particles and the same time-step rule (CFL 0.3) for all of them.
#
# Lines: contact SPH first order; second order with minmod; second order with van Leer
# (both with the shock switch); the baseline, standard SPH with Monaghan artificial
# viscosity (alpha 1, beta 2); and contact SPH first order with the leapfrog, which
# evaluates the rates once a step where SSP-RK2 (every other line) does twice. Each case is a file of experiments/validation/ (or the
# default pipeline), swept over particles per D; its charted errors are the analysis'
# L1 errors against the exact solution and the relative errors of the post-shock state
# and the shock. The 3D suspension is the default pipeline's scene: its water plateau
# against the Hugoniot, and its transmitted shock speed and the aspect ratio of the
# shocked spheres against the finest run of the same scheme (they have no exact value).
# Its relaxation length is not charted: in this scene the zone still fills the whole
# shocked suspension when the first reflection arrives (a lower bound only). The last
# case is the scene where the zone ends inside the shocked suspension, paper.yaml's
# (80 000 particles at 5 per D), too dear for a sweep of every scheme: it runs contact
# SPH first order alone (paper.yaml's scheme), at 4, 5 and 6 per D, and charts the
# relaxation lengths and the transmitted shock against the finest run, and the water
# plateau against the Hugoniot. Its 5 per D run is paper.yaml's, shared through the
# cache.
#
# `mesoshock study experiments/convergence.yaml` writes, into
# artifacts/studies/convergence/: summary.{csv,nc} (every run, with its cost:
# particles, steps, particle-steps, the impact's wall time), convergence.{csv,nc} (one
# row per charted point, with the observed order of its line) and
# convergence_<case>.{png,svg}: error against cost (particles times rate
# evaluations), log-log, one line per scheme. Adding a resolution to a list computes only that resolution. Results and run
# times: docs/results.md, "Speed against accuracy".
#
# The schemes are zipped per case (`zip: *schemes`, a YAML alias of the first case's),
# so that the paper scene can run one of them.
cases:
  - name: water-wall
    base: validation/water-wall.yaml
    sweep: {geometry.particles_per_diameter: [5, 10, 20, 40, 80]}
    zip: &schemes
      impact.scheme.kind: [contact, contact, contact, monaghan, contact]
      impact.scheme.order: [first, second, second, first, first]
      impact.scheme.limiter: [minmod, minmod, van_leer, minmod, minmod]
      impact.scheme.integrator: [rk2, rk2, rk2, rk2, leapfrog]
    errors: [l1_error_density, l1_error_velocity, l1_error_pressure, fluid_pressure,
             fluid_shock_speed]
  - name: water-gold
    base: validation/water-gold.yaml
    sweep: {geometry.particles_per_diameter: [5, 10, 20, 40]}
    zip: *schemes
    errors: [l1_error_density, l1_error_velocity, l1_error_pressure, mixture_pressure,
             mixture_shock_speed]
  - name: sod
    base: validation/sod.yaml
    sweep: {geometry.particles_per_diameter: [2, 4, 8, 16]}
    zip: *schemes
    errors: [l1_error_density, l1_error_velocity, l1_error_pressure, star_pressure,
             shock_position]
  - name: suspension-3d
    base: ../pipeline.yaml
    sweep: {geometry.particles_per_diameter: [4, 6, 8, 10]}
    zip: *schemes
    errors: [fluid_pressure]
    against_finest: [mixture_shock_speed_simulated, aspect_ratio_behind]
  - name: paper-scene
    base: paper.yaml
    sweep: {geometry.particles_per_diameter: [4, 5, 6]}
    zip:
      impact.scheme.kind: [contact]
      impact.scheme.order: [first]
      impact.scheme.limiter: [minmod]
      impact.scheme.integrator: [rk2]
    errors: [fluid_pressure]
    against_finest: [relaxation_length_D_0.1, relaxation_length_D_0.05,
                     relaxation_length_D_0.02, mixture_shock_speed_simulated,
                     mixture_pressure_simulated, suspension_fluid_pressure_simulated,
                     suspension_metal_pressure_simulated]
convergence:
  along: geometry.particles_per_diameter
  labels: [contact 1st order, contact 2nd minmod, contact 2nd van Leer, Monaghan AV,
           contact 1st leapfrog]
