#include "cmpcc/node/node_status.hpp"

namespace cmpcc::node {

const char* toString(NodeState state) {
  switch (state) {
    case NodeState::waiting:
      return "waiting";
    case NodeState::hovering:
      return "hovering";
    case NodeState::flying:
      return "flying";
    case NodeState::fallback:
      return "fallback";
    case NodeState::completed:
      return "completed";
  }
  return "unknown";
}

}  // namespace cmpcc::node
