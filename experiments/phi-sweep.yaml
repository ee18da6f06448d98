# Relaxation length over the volume fraction of gold: the paper's reduced scene
# (paper.yaml: 24 um of water, 16 um of suspension, 4 D x 4 D, 5 per D, h = 1.3 d, the
# centred energy split) at four values of phi. Random sequential addition of spheres
# jams at phi = 0.384 in 3D, and sooner in this box (the spheres must lie inside its
# 16 um x 4 D x 4 D of suspension): 0.35 is not reached here, so 0.34 is the largest
# value (0.4 is refused with that reason). Each phi has its own geometry, relax, impact,
# average and analysis (the phi = 0.3 run is paper.yaml's, shared with it through the
# cache); `mesoshock study experiments/phi-sweep.yaml` writes
# artifacts/studies/phi-sweep/summary.{csv,nc} and relaxation_length.{png,svg}.
#
# The water column is the same at every phi, so the wall shock enters the suspension at
# the same moment (3.90 ns) and the waves it reflects reach the zone at about the same
# time after it; the snapshots count from that moment, as in paper.yaml. The lower the
# phi, the faster the wave crosses the suspension and the longer its zone, so at low
# phi some zones still fill the shocked suspension when the last clean snapshot is
# taken; those lengths are lower bounds (the summary's *_is_lower_bound columns; the
# plot's legend says "lower bound" on such a line). Measuring them needs a longer
# suspension and more water in front: more particles and longer runs. Results and run
# times: docs/results.md, "The relaxation length over phi".
base: paper.yaml
sweep:
  geometry.phi: [0.1, 0.2, 0.3, 0.34]
