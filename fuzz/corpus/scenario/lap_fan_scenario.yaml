format: cmpcc-scenario
version: 1
name: lap-fan
description: the example lap with a fan blowing across the track and a hit at 11 s
reference: reference.yaml
corridor: corridor.yaml
laps: 1
disturbances:
  seed: 1
  fans:
    - box: {min: [1.2, 0.6, 0.5], max: [2.8, 2.4, 2.5]}
      wind: [8.0, -8.0, 0.0]
  impulses:
    - {force: [-10.0, 6.0, 0.0], start: 11.0, duration: 0.1}
