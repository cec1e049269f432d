// General convex polyhedra (CorridorKind::polyhedron): free of the inflated obstacles (checked
// by features, independently of the planner's GJK), overlapping, covering, plannable, and
// less conservative than boxes where the free space is not axis-aligned.

#include <gtest/gtest.h>

#include <vector>

#include "support/build_kind.hpp"

#include <Eigen/Geometry>

#include "cmpcc/geometry/chebyshev_center.hpp"
#include "cmpcc/geometry/corridor_validation.hpp"
#include "cmpcc/planning/global_planner.hpp"
#include "cmpcc/planning/path_corridor.hpp"
#include "cmpcc/planning/random_world.hpp"
#include "planning/planning_test_support.hpp"

namespace cmpcc::planning {
namespace {

void expectFreePolyhedra(const World& world, const Corridor& corridor, double radius,
                         const std::string& name) {
  for (std::size_t i = 0; i < corridor.size(); ++i) {
    const Polyhedron& polyhedron = corridor.polyhedron(i);
    const std::vector<Eigen::Vector3d> vertices = polyhedronVertices(polyhedron);
    const std::vector<FacePolygon> faces = polyhedronFacePolygons(polyhedron);
    ASSERT_FALSE(vertices.empty()) << name << " polyhedron " << i;
    for (const Eigen::Vector3d& v : vertices) {
      // Inside the free bounds (vertex enumeration is feasible to 1e-9 m).
      EXPECT_TRUE((v.array() >= (world.bounds_min.array() + radius - 1e-9)).all() &&
                  (v.array() <= (world.bounds_max.array() - radius + 1e-9)).all())
          << name << " polyhedron " << i;
    }
    for (std::size_t b = 0; b < world.boxes.size(); ++b) {
      // Exact by features up to vertex rounding (1e-9 m); the planes keep 1e-6 m extra.
      EXPECT_GE(test::polyhedronOrientedBoxDistance(polyhedron, faces, vertices, world.boxes[b]),
                radius - 1e-9)
          << name << " polyhedron " << i << " box " << b;
    }
    for (std::size_t c = 0; c < world.cylinders.size(); ++c) {
      const Cylinder& cylinder = world.cylinders[c];
      // Cheap exact rejection first: the face-violation bound.
      const Eigen::Vector3d middle(cylinder.center.x(), cylinder.center.y(),
                                   0.5 * (cylinder.z_min + cylinder.z_max));
      const double reach = std::hypot(cylinder.radius, 0.5 * (cylinder.z_max - cylinder.z_min));
      if (polyhedron.signedDistance(middle) - reach >= radius) continue;
      // Sampled lower bound (test helper): within 0.02 m of exact. The planner's own check is
      // GJK with certified bounds (obstacle_inflation tests check it against closed forms).
      EXPECT_GE(test::polyhedronCylinderDistanceLowerBound(polyhedron, faces, cylinder, 0.02),
                radius - 0.02)
          << name << " polyhedron " << i << " cylinder " << c;
    }
    double nearest = 1e300;
    for (const Eigen::Vector3d& point : world.points) {
      if (polyhedron.signedDistance(point) >= radius) continue;  // exact lower bound suffices
      nearest = std::min(nearest, test::pointPolyhedronDistance(point, polyhedron, faces));
    }
    EXPECT_GE(nearest, radius - 1e-9) << name << " polyhedron " << i;
    EXPECT_GT(chebyshevCenter(polyhedron).radius, 0.1) << name << " polyhedron " << i;
  }
}

TEST(PolyhedronCorridor, RandomWorldsFreeCoveredAndPlanned) {
  PlannerSettings settings;
  settings.corridor_kind = CorridorKind::polyhedron;
  // Under the sanitizers (support/build_kind.hpp) the lap only: closed, so the last pair wraps.
  const std::vector<WorldKind> kinds =
      ::cmpcc::test::kSanitizedBuild ? std::vector<WorldKind>{WorldKind::lap}
                                     : std::vector<WorldKind>{WorldKind::forest, WorldKind::room,
                                                              WorldKind::window, WorldKind::lap};
  for (WorldKind kind : kinds) {
    for (std::uint64_t seed = 1; seed <= 1; ++seed) {
      const std::string name = std::string(toString(kind)) + " seed " + std::to_string(seed);
      const RandomWorld random = randomWorld(seed, kind);
      const PlannedTrack track = planTrack(random.world, random.path, settings);
      expectFreePolyhedra(random.world, track.corridor, settings.vehicle_radius, name);
      const std::size_t pairs =
          random.path.closed ? track.corridor.size() : track.corridor.size() - 1;
      for (std::size_t i = 0; i < pairs; ++i) {
        EXPECT_GE(chebyshevCenterOfIntersection(
                      track.corridor.polyhedron(i),
                      track.corridor.polyhedron((i + 1) % track.corridor.size()))
                      .radius,
                  settings.min_overlap - 1e-9)
            << name << " pair " << i;
      }
      CorridorValidationSettings validation;
      validation.sample_step = 0.001;
      EXPECT_TRUE(validateCorridor(track.corridor, track.reference, validation).covered()) << name;
    }
  }
}

TEST(PolyhedronCorridor, FewerPiecesThanBoxesAlongADiagonalCanyon) {
  // Two long walls turned 45 degrees about z with a 2 m wide canyon between them: boxes must be
  // small to stay out of the walls, half-spaces can follow them.
  World world;
  world.bounds_min = {-2.0, -2.0, 0.0};
  world.bounds_max = {22.0, 22.0, 3.0};
  const Eigen::Matrix3d yaw =
      Eigen::AngleAxisd(0.25 * 3.14159265358979, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  const Eigen::Vector3d across = yaw.col(1);
  for (double side : {-1.0, 1.0}) {
    world.boxes.push_back({Eigen::Vector3d(10.0, 10.0, 1.5) + side * 1.5 * across, yaw,
                           Eigen::Vector3d(14.0, 0.5, 1.5)});
  }
  TaughtPath path;
  path.waypoints = {{1.0, 1.0, 1.5}, {19.0, 19.0, 1.5}};
  const InflatedObstacles obstacles(world, 0.2);
  PathCorridorSettings boxes;
  PathCorridorSettings polyhedra;
  polyhedra.kind = CorridorKind::polyhedron;
  const PathCorridor box_corridor = buildPathCorridor(obstacles, TaughtPolyline(path), boxes);
  const PathCorridor polyhedron_corridor =
      buildPathCorridor(obstacles, TaughtPolyline(path), polyhedra);
  expectFreePolyhedra(world, polyhedron_corridor.corridor, 0.2, "canyon");
  EXPECT_LT(2 * polyhedron_corridor.corridor.size(), box_corridor.corridor.size())
      << polyhedron_corridor.corridor.size() << " polyhedra vs " << box_corridor.corridor.size()
      << " boxes";
}

}  // namespace
}  // namespace cmpcc::planning
