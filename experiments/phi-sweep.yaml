# Relaxation length over the volume fraction of gold: the default scene at four values
# of phi. Random sequential addition of spheres jams at phi = 0.384 in 3D, so 0.35 is
# the largest value it can reach (0.4 is refused with that reason). Geometry, relax and
# everything below run once per phi; `mesoshock study experiments/phi-sweep.yaml`
# writes artifacts/studies/phi-sweep/summary.{csv,nc} and relaxation_length.{png,svg}.
base: ../pipeline.yaml
sweep:
  geometry.phi: [0.1, 0.2, 0.3, 0.35]
