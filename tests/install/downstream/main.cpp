// A downstream program of the installed package: the core (cmpcc::cmpcc) and the file formats
// (cmpcc::io, with its yaml-cpp dependency found through find_package(cmpcc)).
#include <cmpcc/geometry/polyhedron.hpp>
#include <cmpcc/io/corridor_file.hpp>

#include <cstdio>
#include <filesystem>
#include <iostream>
#include <string>

int main() {
  cmpcc::Polyhedron::Normals normals(2, 3);
  normals << 2.0, 0.0, 0.0, -1.0, 0.0, 0.0;
  Eigen::VectorXd offsets(2);
  offsets << 2.0, 1.0;
  const cmpcc::Polyhedron slab(normals, offsets);
  const bool inside = slab.contains(Eigen::Vector3d(0.5, 7.0, -3.0));
  std::cout << "faces=" << slab.faceCount() << " inside=" << inside << "\n";
  if (!inside || slab.faceCount() != 2) return 1;

  // cmpcc::io: a unit box corridor written in the project's format and loaded back.
  cmpcc::Polyhedron::Normals box_normals(6, 3);
  box_normals << 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1, 0, 0, 0, 1, 0, 0, -1;
  Eigen::VectorXd box_offsets = Eigen::VectorXd::Ones(6);
  const cmpcc::Corridor corridor({cmpcc::Polyhedron(box_normals, box_offsets)});
  const std::string path =
      (std::filesystem::temp_directory_path() / "cmpcc_downstream_corridor.yaml").string();
  cmpcc::io::saveCorridor(path, corridor, "downstream test");
  const cmpcc::Corridor loaded = cmpcc::io::loadCorridor(path);
  std::remove(path.c_str());
  const bool same = loaded.size() == 1 && loaded.polyhedra()[0].faceCount() == 6 &&
                    loaded.polyhedra()[0].contains(Eigen::Vector3d(0.9, -0.9, 0.5)) &&
                    !loaded.polyhedra()[0].contains(Eigen::Vector3d(1.1, 0.0, 0.0));
  std::cout << "io: corridor of " << loaded.size() << " polyhedron, round trip "
            << (same ? "ok" : "DIFFERENT") << "\n";
  return same ? 0 : 1;
}
