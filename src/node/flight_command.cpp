#include "cmpcc/node/flight_command.hpp"

namespace cmpcc::node {

const char* toString(TrajectoryFlag flag) {
  switch (flag) {
    case TrajectoryFlag::empty:
      return "empty";
    case TrajectoryFlag::ready:
      return "ready";
    case TrajectoryFlag::completed:
      return "completed";
  }
  return "unknown";
}

}  // namespace cmpcc::node
