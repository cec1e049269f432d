format: cmpcc-corridor
version: 1
polyhedra:
  - faces:
      - [1, 0, 0, 1]
      - [-1, 0, 0, -1]
      - [0, 1, 0, 1]
      - [0, -1, 0, 1]
      - [0, 0, 1, 1]
      - [0, 0, -1, 1]
      - [0, 0, 0, 2]
