# Where methods fail: for each scheme, how every run of a map over impact
# velocity, density ratio and CFL number ends: stable; oscillating (the water's
# pressure behind the wall shock strays from its plateau by more than 10 %); or the
# first failure the solver's guards name (NaN, negative density, EOS limit, through a
# wall, time-step collapse) or particles passing through each other (1D), with its step,
# time, particle and place.
#
# Scenes (experiments/stability/): water onto a solid slab of gold in 1D, and of two
# hypothetical metals with gold's c, s and gamma and 2x and 1/4 of its density, so the
# density ratio metal/water is 38.6, 19.3 and 4.8. Each v0 comes with its t_end, per
# case (stability/water-gold.yaml says why): t_c + 0.9 (t_w - t_c), where t_c is when
# the wall shock reaches the metal and t_w when the shock reflected from the metal
# reaches the wall (the analysis' exact slab solution); for the light metal at
# 6000 and 8000 m/s, where there is no exact solution (its transmitted state is past
# its EOS), gold's. The transmitted shock is then well inside the metal and the water
# has not been shocked a third time. Velocities 500 to 8000 m/s; CFL 0.1 to 1.0
# (validation refuses more than 1). Schemes: contact SPH first order; second order with minmod and
# with van Leer (both with the shock switch); the Monaghan baseline (alpha 1, beta 2);
# all with SSP-RK2; and contact SPH first order with the leapfrog.
#
# Beyond the EOS: from some v0 on, the exact state of the scene itself is beyond the
# seed-form Mie-Grueneisen EOS's limit (imaginary sound speed; for gold from
# rho/rho0 = 1.842 on the isentrope): that is a limit of the material model, not of a
# scheme, so those runs are marked in the table (past_eos_limit) and in the charts'
# captions and do not bound the CFL limit.
#
# `mesoshock study experiments/stability.yaml` writes, into
# artifacts/studies/stability/: stability.{csv,nc} (one row per run) and
# stability_<n>.{png,svg}, one chart per scheme, and prints the CFL limit of each: the
# largest CFL at which every run of the scheme at that CFL or below, not past the EOS
# limit, is stable. A failed run is recorded in artifacts/failures/<stage>/<key>.json,
# so a rerun and `mesoshock figures experiments/stability.yaml` compute nothing.
# Results and run times: docs/results.md, "Where methods fail".
cases:
  - name: water-heavy (rho ratio 38.6)
    base: stability/water-heavy.yaml
    zip:
      impact.v0: [500.0, 1000.0, 2000.0, 4000.0, 6000.0, 8000.0]
      impact.t_end: [5.522e-9, 4.074e-9, 2.685e-9, 1.584e-9, 1.112e-9, 0.8503e-9]
  - name: water-gold (rho ratio 19.3)
    base: stability/water-gold.yaml
    zip:
      impact.v0: [500.0, 1000.0, 2000.0, 4000.0, 6000.0, 8000.0]
      impact.t_end: [5.561e-9, 4.115e-9, 2.721e-9, 1.611e-9, 1.133e-9, 0.8678e-9]
  - name: water-light (rho ratio 4.8)
    base: stability/water-light.yaml
    zip:
      impact.v0: [500.0, 1000.0, 2000.0, 4000.0, 6000.0, 8000.0]
      impact.t_end: [5.713e-9, 4.263e-9, 2.838e-9, 1.696e-9, 1.133e-9, 0.8678e-9]
sweep:
  impact.cfl: [0.1, 0.2, 0.3, 0.5, 0.7, 1.0]
zip:
  impact.scheme.kind: [contact, contact, contact, monaghan, contact]
  impact.scheme.order: [first, second, second, first, first]
  impact.scheme.limiter: [minmod, minmod, van_leer, minmod, minmod]
  impact.scheme.integrator: [rk2, rk2, rk2, rk2, leapfrog]
stability:
  oscillation_limit: 0.1
  labels: [contact 1st order, contact 2nd minmod, contact 2nd van Leer, Monaghan AV,
           contact 1st leapfrog]
