format: cmpcc-trajectory
version: 1
topology: closed
segments:
  - duration: 1
    x: [0, 1]
    y: [0]
    z: [1]
  - {duration: 1, x: [1, -1], y: [0, 0.5, -0.5], z: [1]}
