# The authors' planner settings file (CMPCC release, mpcParameters.yaml) as they ship it: cmpcc_node
# reads its keys (docs/ros.md, "Parameters"). State order x, vx, ax, y, vy, ay, z, vz, az, t, vt,
# at; input order jx, jy, jz, jt. Position and t bounds are not used (the corridor bounds the
# position, the reference the time).
horizon: 20
corridorConstrains: 1
qVTheta: 0.005
stateUpper: [ 100, 10, 10,  100, 10, 10,  100, 10, 10,  100,  1,  20]
stateLower: [-100,-10,-10, -100,-10,-10, -100,-10,-10, -0.1, -0.1,-20]
inputUpper: [ 8, 8, 8, 15]
inputLower: [-8,-8,-8,-15]
