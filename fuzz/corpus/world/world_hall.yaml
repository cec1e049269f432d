# An example world for the global planner (docs/formats.md, "World (cmpcc YAML)"): a 20 m x 12 m
# hall, 3 m high, with two walls, a turned crate, two pillars and a scanned shelf.
format: cmpcc-world
version: 1
description: hall with two walls, a crate, two pillars and a scanned shelf
bounds: {min: [-10, -6, 0], max: [10, 6, 3]}
boxes:
  - {center: [-4, 2, 1.5], size: [0.3, 8, 3]}      # wall from the north side
  - {center: [3, -2, 1.5], size: [0.3, 8, 3]}       # wall from the south side
  - {center: [0, 3, 0.5], size: [1.2, 0.8, 1], yaw: 0.6}   # crate on the floor
cylinders:
  - {center: [-7, -3], radius: 0.3}                 # floor to ceiling
  - {center: [7, 3], radius: 0.4, z: [0, 2.2]}
point_clouds:
  - file: shelf.xyz
