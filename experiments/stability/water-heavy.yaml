# Stability map (experiments/stability.yaml): as stability/water-gold.yaml, with a
# hypothetical metal of 2x gold's density (38640 kg/m3) and gold's c, s and gamma
# (1593 m/s, 1.477, 2.05, seed form): only the density ratio to the water differs
# (38.64 against gold's 19.32). The water, lengths, resolution and times are
# those of water-gold.yaml (the times depend on the water alone).
materials:
  - {name: heavy, rho0: 38640, c: 1593, s: 1.477, gamma: 2.05}
geometry:
  dims: 1
  diameter: 1.0e-6
  particles_per_diameter: 10
  fluid_length: 12.0e-6
  suspension_length: 6.0e-6
  cross_section: 1.0e-6
  phi: 1.0
  fluid: water
  metal: heavy
impact:
  v0: 2000.0
  t_end: 2.685e-9
  snapshots_from_contact: true
  snapshots: [0.0]
