format: cmpcc-world
version: 1
description: two walls, a pillar and a scan
bounds: {min: [-5, -4, 0], max: [5, 4, 3]}
boxes:
  - {center: [1, 2, 1.5], size: [2, 0.5, 3]}
  - {center: [0, 0, 1], size: [1, 2, 2], yaw: 1.5707963267948966}
  - center: [0, 0, 1]
    size: [1, 1, 1]
    rotation: [0.7071, 0.7071, 0, 0]
cylinders:
  - {center: [3, -1], radius: 0.25}
  - {center: [-3, 1], radius: 0.5, z: [0.5, 2]}
points:
  - [1, 1, 1]
point_clouds:
  - file: shelf.xyz
