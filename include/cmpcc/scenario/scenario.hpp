#pragma once
/// @file
/// A scenario: what a flight needs besides the controller settings: a reference, a corridor,
/// the disturbances, and how long to fly.

#include <string>

#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/sim/disturbance.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::scenario {

struct Scenario {
  std::string name;
  std::string description;
  Trajectory reference;
  Corridor corridor;
  sim::DisturbanceSpec disturbances;
  /// Laps of a closed reference (ignored for an open one).
  double laps = 1.0;
  /// Jerk bound of x, y, z (m/s^3) the scenario is tuned for; 0 keeps MpcSettings' default (the
  /// authors' 8). The built-in disturbed scenarios use 30: the simulated vehicle turns its thrust
  /// that fast, and recovering a velocity error dv takes 2 sqrt(dv / j) (docs/decisions.md).
  double jerk_limit = 0.0;
};

}  // namespace cmpcc::scenario
