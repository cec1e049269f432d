#include "cmpcc/io/trajectory_file.hpp"

#include "cmpcc/io/load_error.hpp"
#include "cmpcc/io/trajectory_csv.hpp"
#include "cmpcc/io/trajectory_yaml.hpp"

namespace cmpcc::io {

Trajectory loadTrajectory(const std::string& path) {
  const std::size_t slash = path.find_last_of("/\\");
  const std::size_t dot = path.find_last_of('.');
  std::string extension;
  if (dot != std::string::npos && (slash == std::string::npos || dot > slash)) {
    extension = path.substr(dot);
    for (char& c : extension) {
      if (c >= 'A' && c <= 'Z') c = static_cast<char>(c - 'A' + 'a');
    }
  }
  if (extension == ".yaml" || extension == ".yml") return loadTrajectoryYaml(path);
  if (extension == ".csv") return loadTrajectoryCsv(path);
  throw LoadError(path, "", "unknown trajectory file type: expected .yaml, .yml or .csv",
                  extension.empty() ? "no extension" : extension);
}

}  // namespace cmpcc::io
