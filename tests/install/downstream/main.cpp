#include <cmpcc/geometry/polyhedron.hpp>

#include <iostream>

int main() {
  cmpcc::Polyhedron::Normals normals(2, 3);
  normals << 2.0, 0.0, 0.0, -1.0, 0.0, 0.0;
  Eigen::VectorXd offsets(2);
  offsets << 2.0, 1.0;
  const cmpcc::Polyhedron slab(normals, offsets);
  const bool inside = slab.contains(Eigen::Vector3d(0.5, 7.0, -3.0));
  std::cout << "faces=" << slab.faceCount() << " inside=" << inside << "\n";
  return inside && slab.faceCount() == 2 ? 0 : 1;
}
