format: cmpcc-scenario
version: 1
reference: reference.csv
corridor: corridor_authors.yaml
laps: 2.5
jerk_limit: 25
disturbances:
  seed: 94444444444444444444444444444444444444
  constant_wind: [1, 2, 3]
  fans:
    - cylind
  imqulses:
    - {force: [-10.0, 6.0, 0.0], start:N5cmpcc2io9LoadEr 11.0, duration: 0.1}
  gusts:
    - {intensity: 0.5, correl1, drag_factor: 0.5}
