#pragma once
/// @file
/// The minimum-jerk reference through a corridor: a triple-integrator optimal control problem per
/// axis at a fine step, each stage's position inside its assigned polyhedron, velocity and
/// acceleration limits, solved with our interior-point OCP-QP solver; the total time refined
/// until the limits are nearly reached. The result is C2 by construction (each step is an exact
/// cubic under the held jerk) and inside the corridor between the stages too (rows tightened by
/// the bound on the cubic's bulge).

#include <vector>

#include "cmpcc/planning/path_corridor.hpp"
#include "cmpcc/planning/taught_polyline.hpp"
#include "cmpcc/qp/ipm_info.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::planning {

struct ReferenceSettings {
  double max_speed = 4.0;         ///< m/s, per axis (hard) and the target of the time refinement
  double max_acceleration = 5.0;  ///< m/s^2, per axis (hard)
  double dt = 0.02;               ///< s, stage step
  /// Cost: integral of |jerk|^2 + acceleration_weight |a|^2 (the second keeps the stages
  /// between corners from rocking; small against the jerk term at the tracks' scales).
  double acceleration_weight = 0.01;
  /// The time refinement stops once max(peak speed / max_speed, sqrt(peak axis acceleration /
  /// max_acceleration)) is in [target_ratio_low, 1].
  double target_ratio_low = 0.93;
  int max_rounds = 10;  ///< QP solves at most

  /// Throws std::invalid_argument naming the field and value when out of range.
  void validate() const;
};

struct ReferenceReport {
  int rounds = 0;                       ///< QP solves made
  double duration = 0.0;                ///< s, of the accepted reference
  double peak_speed = 0.0;              ///< m/s, |v| over the stages
  double peak_axis_acceleration = 0.0;  ///< m/s^2
  IpmInfo solver;                       ///< of the accepted solve
  /// m. Largest gap between the solver's stage states and the exact roll-out of its jerks.
  double rollout_deviation = 0.0;
  /// m/s^3. How much the last three jerks moved to land exactly on the end state.
  double landing_jerk_change = 0.0;
};

/// Most stages a reference QP may have (its duration / dt): about 400 MB and a minute of solving
/// (measured: 20000 stages, 490 MB, 64 s). The planner's ranges keep a world of a few tens of
/// metres far below it; a longer path at a small dt and max_speed is refused instead of
/// exhausting memory.
inline constexpr int kMaxReferenceStages = 20000;

/// Throws std::invalid_argument when no time in the refinement range gives a feasible QP, or
/// when a round would need more than kMaxReferenceStages stages (naming the count and dt).
Trajectory optimizeReference(const PathCorridor& corridor, const TaughtPolyline& path,
                             const ReferenceSettings& settings, ReferenceReport* report = nullptr);

/// m. How far a face is moved in for the stage rows so that the cubic between two stages inside
/// the moved face stays inside the real one: the cubic's deviation from its chord is at most
/// dt^2 / 8 times the largest |a| on the step per axis (|a| is linear between stages, so at most
/// max_acceleration), i.e. |n|_1 max_acceleration dt^2 / 8 along the unit normal n; plus 1e-6 m
/// for the solver's tolerance.
double faceMargin(const Eigen::Vector3d& normal, double max_acceleration, double dt);

}  // namespace cmpcc::planning
