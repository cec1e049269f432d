#include "corridor_yaml.hpp"

#include <cmath>
#include <stdexcept>

#include "cmpcc/core/number_text.hpp"

namespace cmpcc::io::detail {

Polyhedron buildPolyhedron(const YamlField& polyhedron, const std::vector<YamlField>& faces,
                           const Polyhedron::Normals& normals, const Eigen::VectorXd& offsets,
                           const CleanupSettings& cleanup, CleanupReport* report) {
  for (Eigen::Index face = 0; face < normals.rows(); ++face) {
    const YamlField& field = faces[static_cast<std::size_t>(face)];
    const double length = normals.row(face).norm();
    if (length < 1e-12) {
      field.fail("zero normal", shortestNumberText(normals(face, 0)) + ", " +
                                    shortestNumberText(normals(face, 1)) + ", " +
                                    shortestNumberText(normals(face, 2)));
    }
    // |d| / |n| overflowing would make the normalised offset infinite.
    if (!std::isfinite(offsets(face) / length)) field.fail("normal too short for its offset", "");
  }
  try {
    return cleanPolyhedron(Polyhedron(normals, offsets), cleanup, report);
  } catch (const std::invalid_argument& error) {
    polyhedron.fail(std::string("invalid polyhedron (") + std::to_string(normals.rows()) +
                        " faces): " + error.what(),
                    "");
  }
}

}  // namespace cmpcc::io::detail
