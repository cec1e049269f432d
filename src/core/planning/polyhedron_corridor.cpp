#include "cmpcc/planning/polyhedron_corridor.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>

namespace cmpcc::planning {

void PolyhedronGrowthSettings::validate() const {
  if (!(max_half_size > 0.0) || !std::isfinite(max_half_size)) {
    std::ostringstream message;
    message << "PolyhedronGrowthSettings.max_half_size = " << max_half_size
            << ": must be positive and finite";
    throw std::invalid_argument(message.str());
  }
  if (iterations < 1) {
    throw std::invalid_argument("PolyhedronGrowthSettings.iterations = " +
                                std::to_string(iterations) + ": must be at least 1");
  }
}

Polyhedron growPolyhedron(const InflatedObstacles&, const AxisBox&,
                          const std::vector<Eigen::Vector3d>&,
                          const PolyhedronGrowthSettings& settings) {
  settings.validate();
  throw std::invalid_argument("corridor_kind = polyhedron: not implemented yet");
}

}  // namespace cmpcc::planning
