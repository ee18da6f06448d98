# expect: /etc/passwd is not a pipeline file: a base names a .yaml or .yml pipeline
base: /etc/passwd
sweep:
  impact.v0: [1000.0, 2000.0]
