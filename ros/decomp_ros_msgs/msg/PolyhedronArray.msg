Header header
Polyhedron[] polyhedrons
