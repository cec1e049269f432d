// Seeds 1..20 of every random world kind, planned with default settings: the reference is inside
// the corridor at every 1 ms sample, C2 at every breakpoint, within the speed and acceleration
// limits, rest to rest (open) or closed (laps), and the tracks look like planner tracks.

#include <gtest/gtest.h>

#include "support/build_kind.hpp"

#include "cmpcc/geometry/corridor_validation.hpp"
#include "cmpcc/planning/taught_polyline.hpp"
#include "support/planner_tracks.hpp"

namespace cmpcc::planning {
namespace {

// 20 seeds x 4 kinds (2 x 4 under the sanitizers, support/build_kind.hpp).
constexpr std::size_t kTracks = ::cmpcc::test::repetitions(80, 8);

/// p, p', p'' of a piece at local time s.
Eigen::Matrix3d derivatives(const PolynomialSegment& piece, double s) {
  Eigen::Matrix3d out = Eigen::Matrix3d::Zero();  // columns: p, v, a
  for (Eigen::Index power = 0; power < piece.coefficients.cols(); ++power) {
    const Eigen::Vector3d c = piece.coefficients.col(power);
    const double p = static_cast<double>(power);
    out.col(0) += c * std::pow(s, p);
    if (power >= 1) out.col(1) += c * p * std::pow(s, p - 1.0);
    if (power >= 2) out.col(2) += c * p * (p - 1.0) * std::pow(s, p - 2.0);
  }
  return out;
}

// ctest runs every test case in its own process, so each track is checked by one test case
// (one planning run) with the checks below as its parts.

void expectInsideTheCorridorAtEveryMillisecond(const test::PlannerTrack& track) {
  CorridorValidationSettings settings;
  settings.sample_step = 0.001;
  const CorridorValidation validation = validateCorridor(track.corridor, track.reference, settings);
  EXPECT_TRUE(validation.covered()) << track.name() << ": " << validation.gaps.size() << " gaps";
  EXPECT_TRUE(validation.non_overlapping.empty()) << track.name();
  // The stage rows are tightened by |n|_1 a_max dt^2 / 8 + 1e-6 m >= 1e-6 m, which bounds the
  // cubic's bulge between stages: the clearance stays positive.
  EXPECT_GT(validation.min_clearance, 0.0) << track.name();
}

void expectC2AtEveryBreakpoint(const test::PlannerTrack& track) {
  const Trajectory& reference = track.reference;
  const std::size_t pieces = reference.segmentCount();
  const std::size_t joints = reference.isClosed() ? pieces : pieces - 1;
  double worst[3] = {0.0, 0.0, 0.0};
  for (std::size_t k = 0; k < joints; ++k) {
    const PolynomialSegment& left = reference.segment(k);
    const PolynomialSegment& right = reference.segment((k + 1) % pieces);
    const Eigen::Matrix3d gap = derivatives(left, left.duration) - derivatives(right, 0.0);
    for (int order = 0; order < 3; ++order)
      worst[order] = std::max(worst[order], gap.col(order).cwiseAbs().maxCoeff());
  }
  // Each piece starts from the exact roll-out of the previous one, so the joints differ only by
  // the rounding of evaluating a cubic at dt (values of tens of metres: ~1e-14 m); 1e-9 leaves
  // a wide margin and is still far below anything physical.
  EXPECT_LE(worst[0], 1e-9) << track.name();
  EXPECT_LE(worst[1], 1e-9) << track.name();
  EXPECT_LE(worst[2], 1e-9) << track.name();
}

void expectLimitsEndsAndShape(const test::PlannerTrack& track) {
  const Trajectory& reference = track.reference;
  const PlannerSettings defaults;
  double peak_axis_speed = 0.0, peak_axis_acceleration = 0.0, peak_speed = 0.0;
  for (double t = 0.0; t <= reference.duration(); t += 0.001) {
    const TrajectorySample sample = reference.evaluate(t);
    peak_axis_speed = std::max(peak_axis_speed, sample.velocity.cwiseAbs().maxCoeff());
    peak_axis_acceleration =
        std::max(peak_axis_acceleration, sample.acceleration.cwiseAbs().maxCoeff());
    peak_speed = std::max(peak_speed, sample.velocity.norm());
  }
  // Hard bounds of the QP, on the continuous reference: the speed bound is tightened by
  // a_max dt / 4 for the quadratic v between stages, a is linear between stages. Slack: the
  // solver's inequality tolerance (1e-8 relative) and the landing of the last three jerks
  // (a moves by at most 3 dt x their change, measured <= 0.1 m/s^3 -> 6e-3 m/s^2).
  EXPECT_LE(peak_axis_speed, defaults.max_speed + 1e-6) << track.name();
  EXPECT_LE(peak_axis_acceleration, defaults.max_acceleration + 6e-3) << track.name();
  // Like planner tracks: the time refinement takes the peak speed near the limit.
  EXPECT_GE(peak_speed, 3.0) << track.name();
  EXPECT_LE(peak_speed, std::sqrt(3.0) * defaults.max_speed) << track.name();
  const TaughtPolyline path(track.world.path);
  EXPECT_GE(path.length(), 25.0) << track.name();
  EXPECT_LE(path.length(), 60.0) << track.name();
  EXPECT_GE(track.corridor.size(), 4u) << track.name();
  if (reference.isClosed()) {
    EXPECT_TRUE(track.world.path.closed) << track.name();
    return;
  }
  // Rest to rest at the first and last waypoints: the start is the given initial state, the end
  // is landed on exactly (rounding of the three-step solve: ~1e-12).
  const TrajectorySample start = reference.evaluate(reference.startTime());
  const TrajectorySample end = reference.evaluate(reference.endTime());
  EXPECT_LE((start.position - track.world.path.waypoints.front()).norm(), 1e-12) << track.name();
  EXPECT_LE(start.velocity.norm() + start.acceleration.norm(), 1e-12) << track.name();
  EXPECT_LE((end.position - track.world.path.waypoints.back()).norm(), 1e-9) << track.name();
  EXPECT_LE(end.velocity.norm(), 1e-9) << track.name();
  EXPECT_LE(end.acceleration.norm(), 1e-9) << track.name();
}

void expectClosedLapClosed(const test::PlannerTrack& track) {
  if (!track.world.path.closed) return;
  const Trajectory& reference = track.reference;
  ASSERT_TRUE(reference.isClosed());
  const PolynomialSegment& last = reference.segment(reference.segmentCount() - 1);
  const Eigen::Matrix3d seam =
      derivatives(last, last.duration) - derivatives(reference.segment(0), 0.0);
  // The last three jerks land exactly on the lap's first state (rounding only).
  EXPECT_LE(seam.cwiseAbs().maxCoeff(), 1e-9) << track.name();
}

class PlannedTrack : public ::testing::TestWithParam<std::size_t> {};

TEST_P(PlannedTrack, MeetsEveryRequirement) {
  const test::PlannerTrack& track = test::plannerTrack(GetParam());
  expectInsideTheCorridorAtEveryMillisecond(track);
  expectC2AtEveryBreakpoint(track);
  expectLimitsEndsAndShape(track);
  expectClosedLapClosed(track);
}

INSTANTIATE_TEST_SUITE_P(Seeds1To20, PlannedTrack, ::testing::Range<std::size_t>(0, kTracks),
                         [](const ::testing::TestParamInfo<std::size_t>& info) {
                           return std::string(toString(test::plannerTrackKind(info.param))) +
                                  "_seed" + std::to_string(info.param / 4 + 1);
                         });

}  // namespace
}  // namespace cmpcc::planning
