// PlannerSettings::face_handovers: planned corridors cut so that consecutive polyhedra only
// touch, on random worlds of every kind with box and general polyhedron corridors.

#include <gtest/gtest.h>

#include <cstdio>
#include <optional>
#include <stdexcept>

#include "cmpcc/geometry/corridor_validation.hpp"
#include "cmpcc/geometry/face_handover.hpp"
#include "cmpcc/planning/face_cut.hpp"
#include "cmpcc/planning/global_planner.hpp"
#include "cmpcc/planning/random_world.hpp"
#include "support/build_kind.hpp"

namespace cmpcc::planning {
namespace {

TEST(FaceCut, PlannedCorridorsMeetFaceToFaceAndStillCoverTheReference) {
  int planned = 0;
  int plannable = 0;
  // The sanitizer build plans seed 1's eight tracks (two minutes there).
  const std::uint64_t seeds = test::repetitions(3, 1);
  for (std::uint64_t seed = 1; seed <= seeds; ++seed) {
    for (WorldKind kind : {WorldKind::forest, WorldKind::room, WorldKind::window, WorldKind::lap}) {
      for (CorridorKind corridor_kind : {CorridorKind::box, CorridorKind::polyhedron}) {
        SCOPED_TRACE(std::string(toString(kind)) + " seed " + std::to_string(seed) +
                     (corridor_kind == CorridorKind::box ? " boxes" : " polyhedra"));
        const RandomWorld world = randomWorld(seed, kind);
        PlannerSettings settings;
        settings.corridor_kind = corridor_kind;
        std::optional<PlannedTrack> overlapping;
        try {
          overlapping = planTrack(world.world, world.path, settings);
        } catch (const std::invalid_argument&) {
          continue;  // the random worlds are made plannable for boxes; not every one for both
        }
        settings.face_handovers = true;
        ++plannable;
        PlannedTrack touching = *overlapping;
        try {
          touching = planTrack(world.world, world.path, settings);
        } catch (const std::invalid_argument& error) {
          // The greedy cut can fail (a polyhedron between two close cuts, a reference turning
          // back): it must say so, naming the pair.
          std::printf("not cut: %s\n", error.what());
          EXPECT_NE(std::string(error.what()).find("face_handovers: "), std::string::npos);
          EXPECT_NE(std::string(error.what()).find("polyhedrons["), std::string::npos);
          continue;
        }
        ++planned;
        const Corridor& corridor = touching.corridor;
        ASSERT_EQ(corridor.size(), overlapping->corridor.size());
        // The reference is the one planned with overlaps: the cut comes after it.
        EXPECT_EQ(touching.reference.duration(), overlapping->reference.duration());
        CorridorValidationSettings check;
        check.sample_step = 0.002;
        const CorridorValidation validation = validateCorridor(corridor, touching.reference, check);
        EXPECT_TRUE(validation.covered());
        const std::size_t pairs =
            touching.reference.isClosed() ? corridor.size() : corridor.size() - 1;
        // Every consecutive pair touches and none overlaps.
        EXPECT_EQ(validation.non_overlapping.size(), pairs);
        EXPECT_EQ(findFaceHandovers(corridor).handovers.size(),
                  corridor.size() >= 3 || !touching.reference.isClosed() ? pairs : pairs - 1);
        if (corridor_kind == CorridorKind::box) {
          for (const Polyhedron& polyhedron : corridor.polyhedra()) {
            for (Eigen::Index face = 0; face < polyhedron.faceCount(); ++face) {
              EXPECT_EQ(polyhedron.normal(face).cwiseAbs().maxCoeff(), 1.0);
            }
          }
        }
      }
    }
  }
  std::printf("cut %d of %d planned tracks\n", planned, plannable);
  // Measured: 22 of the 24 (the two that fail say which pair).
  EXPECT_GE(planned, static_cast<int>(test::repetitions(12, 4)));
  EXPECT_GE(3 * planned, 2 * plannable);
}

TEST(FaceCut, AReferenceNeverInBothPolyhedraIsRefusedNamingThePair) {
  Polyhedron::Normals normals(6, 3);
  normals << -1, 0, 0, 1, 0, 0, 0, -1, 0, 0, 1, 0, 0, 0, -1, 0, 0, 1;
  Eigen::VectorXd a(6), b(6);
  a << 0, 1, 1, 1, 1, 1;
  b << -2, 3, 1, 1, 1, 1;  // x in [2, 3]: apart from [0, 1]
  PolynomialSegment segment;
  segment.duration = 3.0;
  segment.coefficients = Eigen::MatrixXd::Zero(3, 2);
  segment.coefficients(0, 1) = 1.0;
  const Trajectory line(0.0, {segment});
  try {
    cutToFaceHandovers(Corridor({Polyhedron(normals, a), Polyhedron(normals, b)}), line,
                       CorridorKind::box);
    FAIL() << "no error";
  } catch (const std::invalid_argument& error) {
    EXPECT_NE(std::string(error.what()).find("polyhedrons[0] and polyhedrons[1]"),
              std::string::npos)
        << error.what();
  }
}

}  // namespace
}  // namespace cmpcc::planning
