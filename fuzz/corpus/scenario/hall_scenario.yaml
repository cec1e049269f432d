# A world + path scenario (docs/formats.md, "Scenario"): the example hall, a path taught around
# its two walls, planned by `cmpcc plan --scenario examples/hall_scenario.yaml --out DIR`, flown
# by `cmpcc fly --scenario examples/hall_scenario.yaml`.
format: cmpcc-scenario
version: 1
name: hall
description: around the two walls of the example hall, rest to rest
world: world.yaml
path:
  closed: false
  waypoints:
    - [-8, 0, 1.2]
    - [-4, -4, 1.2]
    - [0, 0, 1.5]
    - [3, 4, 1.5]
    - [8, 0, 1.2]
planner:
  vehicle_radius: 0.2
  corridor: box
  max_speed: 4
  max_acceleration: 5
