# expect: zipped lists go together and need one length
base: ../../pipeline.yaml
zip:
  impact.v0: [1000.0, 2000.0]
  impact.t_end: [2.0e-9]
