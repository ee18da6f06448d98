# expect: geometry.phi = 0.45
base: ../../pipeline.yaml
sweep:
  geometry.phi: [0.2, 0.45]
