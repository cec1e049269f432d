format: cmpcc-scenario
version: 1
reference: reference.csv
corridor: corridor_authors.yaml
laps: 2.5
jerk_limit: 25
disturbances:
  seed: 9
  constant_wind: [1, 2, 3]
  fans:
    - cylinder: {point: [0, 0, 0], direction: [0, 0, 2], radius: 0.5, length: 2}
      wind: [0, 0, -4]
    - box: {min: [0, 0, 0], max: [1, 1, 1]}
      wind: [1, 0, 0]
  impulses:
    - {force: [-10.0, 6.0, 0.0], start: 11.0, duration: 0.1}
  gusts:
    - {intensity: 0.5, correlation_time: 0.3}
  mismatch: {mass_factor: 1.1, drag_factor: 0.5}
