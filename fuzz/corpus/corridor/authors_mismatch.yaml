polyhedrons:
  - points:
      - {x: 1, y: 0, z: 0}
    normals:
      - {x: 1, y: 0, z: 0}
      - {x: -1, y: 0, z: 0}
