#pragma once
/// @file
/// Scenarios built into cmpcc, so that `cmpcc fly` needs no files.

#include <string>
#include <vector>

#include "cmpcc/scenario/scenario.hpp"

namespace cmpcc::scenario {

/// The example lap: p(t) = (4 sin(w t), 2 sin(2 w t), 1.5 + 0.5 cos(w t)), w = 2 pi / 20 s,
/// a figure-eight crossing itself at (0, 0) at heights 2.0 m and 1.0 m, as `segments` quintic
/// Hermite pieces matching p, p', p'' at their knots (closed, C2).
Trajectory figureEightReference(int segments = 80);

/// Oriented boxes (half-width `half_width` m, default 0.5, half-height 0.35 m, 0.3 m overlap)
/// along chords of the figure-eight taken every 0.5 s of reference time: 40 polyhedra, every
/// other one with chamfered edges (14 faces), so tubes are not all rectangles. Throws
/// std::invalid_argument unless half_width is in [0.2, 1.5] m (wider boxes reach across the
/// loops of the track).
Corridor figureEightCorridor(double half_width = 0.5);

/// The obstacles addUnmappedObstacles places: a pillar (m), a ball (m) and the ball's speed
/// (m/s).
inline constexpr double kUnmappedPillarRadius = 0.3;
inline constexpr double kUnmappedBallRadius = 0.4;
inline constexpr double kUnmappedBallSpeed = 1.0;

/// A ball of `radius` (m) not in the global map crossing `reference` horizontally at right angles
/// at `speed` (m/s, constant velocity), at the reference's point of `fraction` of its duration
/// exactly when a vehicle on time is there (flight time fraction x duration).
planning::UnmappedObstacle crossingBall(const Trajectory& reference, double fraction, double speed,
                                        double radius);

/// Adds two obstacles that are not in the global map (planning::World::unmapped) to a
/// planner-made scenario: a pillar from floor to ceiling standing on the reference where it is at
/// `standing_fraction` of its duration, and a ball crossing the reference horizontally at right
/// angles at kUnmappedBallSpeed, at the reference's point of `crossing_fraction` exactly when a
/// vehicle on time is there. The corridor is not changed: a controller flying it meets both.
/// Throws std::invalid_argument when the scenario has no world.
void addUnmappedObstacles(Scenario& scenario, double standing_fraction = 0.4,
                          double crossing_fraction = 0.7);

/// Names of the built-in scenarios; the first is the default of `cmpcc fly`.
std::vector<std::string> builtinScenarioNames();

/// A built-in scenario by name. Throws std::invalid_argument naming the unknown name and the
/// known ones.
///   - "figure-eight": the lap with a fan blowing across the track and a hit (the default);
///   - "figure-eight-calm": the same lap undisturbed;
///   - "figure-eight-fan": only the fan;
///   - "figure-eight-hit": only the hit;
/// and the planner-made ones (Scenario::world, path and planner set; planned on every call,
/// about a second each):
///   - "room": a cluttered room (planning::randomWorld seed 6, kind room; peak speed 3.8 m/s)
///     with a 12 m/s fan where the reference comes closest to the corridor boundary, blowing
///     towards that wall, and a 1.2 N s hit towards the wall at the next tight spot (measured:
///     the tracking baseline leaves the corridor, CMPCC keeps 2.6 cm);
///   - "room-calm": the same track undisturbed;
///   - "forest": pillars (randomWorld seed 1, kind forest), undisturbed;
///   - "window": a wall with a narrow window (randomWorld seed 1, kind window), undisturbed;
///   - "figure-eight-open": the figure-eight lap taught as an open path (16 waypoints) around
///     two pillars, planned rest to rest, undisturbed;
///   - "forest-unmapped": "forest" with addUnmappedObstacles' pillar on the reference and ball
///     crossing it at 1 m/s, neither in the map the track was planned on (both controllers
///     collide: the global corridor does not know them);
///   - "forest-crossing": "forest" undisturbed, whose `montecarlo:` ranges draw a ball not in
///     the map crossing the reference (obstacle_speed 0-2 m/s, obstacle_crossing 0.3-0.8,
///     obstacle_radius 0.2-0.5 m) and no hit, wind or gust (the obstacle study of issue 25).
Scenario builtinScenario(const std::string& name);

}  // namespace cmpcc::scenario
