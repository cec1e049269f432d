format: cmpcc-world
version: 1
bounds: {min: [0, 0, 0], max: [4, 4, 2]}
boxes:
  - {center: [2, 2, 1], size: [1, 1, 2]}
point_clouds:
  - file: shelf.xyz
