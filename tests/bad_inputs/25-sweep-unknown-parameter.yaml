# expect: unknown parameter 'impact.speed'
base: ../../pipeline.yaml
sweep:
  impact.speed: [1000.0, 2000.0]
