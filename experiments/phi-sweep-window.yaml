# Relaxation length over the volume fraction of gold, in the paper's window
# (paper-window.yaml: 2000 m/s, the 4 D x 4 D cross-section, 5 per D, h = 1.3 d, the
# centred energy split), so that the zones the full-box sweep (phi-sweep.yaml) could
# only bound at phi 0.1 and 0.2 are measured. Each run goes to 8 ns after the shock
# enters the suspension, cutting into its buffer from about 5 ns on (at phi 0.3; what
# a cut sends back is measured in docs/window.md). Random sequential addition
# jams before 0.35 in this cross-section, so 0.34 is the largest value.
base: paper-window.yaml
set:
  impact.t_end: 56.8e-9
  impact.snapshots: [0.8e-9, 2.0e-9, 3.0e-9, 4.0e-9, 5.0e-9, 6.0e-9, 8.0e-9]
# The window must reach past the zone: at phi 0.1 with the paper-window's 16 um
# behind the front, the 0.1 v0 zone measured 11.6-16.7 D and the 0.05 and 0.02 zones
# filled the window (docs/results.md), so the sparse suspensions keep all they shock
# in 8 ns (about 37 um at 0.1, 29 um at 0.2).
zip:
  geometry.phi: [0.1, 0.2, 0.3, 0.34]
  geometry.window.behind: [40.0e-6, 30.0e-6, 16.0e-6, 16.0e-6]
