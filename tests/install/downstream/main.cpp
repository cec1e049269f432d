// A downstream program of the installed package: the core (cmpcc::cmpcc), the file formats
// (cmpcc::io, with its yaml-cpp dependency found through find_package(cmpcc)) and the
// simulator (cmpcc::sim): CMPCC flies a short straight track in a box.
#include <cmpcc/geometry/polyhedron.hpp>
#include <cmpcc/io/corridor_file.hpp>
#include <cmpcc/sim/flight_run.hpp>
#include <cmpcc/trajectory/interpolation.hpp>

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
  if (!same) return 1;

  // cmpcc::sim: 4 m along x in 4 s, rest to rest, inside a 6 m x 2 m x 2 m box.
  cmpcc::TrajectorySamples samples;
  for (int i = 0; i <= 8; ++i) {
    const double t = 0.5 * i;
    const double s = t / 4.0;
    samples.times.push_back(t);
    samples.positions.emplace_back(4.0 * s * s * s * (10.0 - 15.0 * s + 6.0 * s * s), 0.0, 1.0);
  }
  const cmpcc::Trajectory track = cmpcc::fitSamples(samples, cmpcc::TrajectoryTopology::open);
  Eigen::VectorXd room_offsets(6);
  room_offsets << 5.0, 1.0, 1.0, 1.0, 2.0, 0.0;
  const cmpcc::Corridor room({cmpcc::Polyhedron(box_normals, room_offsets)});
  cmpcc::sim::FlightSettings settings;
  settings.flying_start = false;
  const cmpcc::sim::FlightLog log = cmpcc::sim::runFlight(track, room, settings);
  const bool flown = log.completed && !log.ticks.empty() &&
                     (log.ticks.back().position - Eigen::Vector3d(4.0, 0.0, 1.0)).norm() < 0.3;
  std::cout << "sim: " << log.ticks.size() << " ticks, completed " << log.completed << ", ends at "
            << log.ticks.back().position.transpose() << "\n";
  return flown ? 0 : 1;
}
