format: cmpcc-trajectory
version: 1
topology: open
start_time: 2.5
segments:
  - duration: .inf
    x: [0, 1]
    y: [0]
    z: [1]
    w: [3]
