format: cmpcc-scenario
version: 1
name: inline
planner: {vehicle_radius: 0.2, corridor: box, max_speed: 3, dt: 0.05, time_profile: true}
path:
  closed: false
  waypoints:
    - [0.5, 0.5, 1]
    - [3.5, 0.5, 1]
    - [3.5, 3, 1.5]
world:
  bounds: {min: [0, 0, 0], max: [4, 4, 2]}
  boxes:
    - {center: [2, 2, 1], size: [1, 1, 2], yaw: 0.3}
  cylinders:
    - {center: [1, 3], radius: 0.25, z: [0, 1.5]}
  points:
    - [3, 3, 1]
