#include "cmpcc/sim/flight_end.hpp"

namespace cmpcc::sim {

bool flightEndReached(const Trajectory& reference, double progress, double duration,
                      const Eigen::Vector3d& position) {
  const bool progressed = progress >= duration - 1e-9;
  const bool at_end =
      reference.isClosed() ||
      (position - reference.position(reference.endTime())).norm() < kEndReachedDistance;
  return progressed && at_end;
}

}  // namespace cmpcc::sim
