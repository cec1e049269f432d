#pragma once
/// @file
/// Projection of a position onto the reference: the reference time t whose point p(t) is nearest,
/// searched near the previous t so that progress along the track stays continuous.

#include <Eigen/Core>
#include <cstddef>
#include <vector>

#include "cmpcc/core/setting_fields.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc {

/// Settings of ClosestPointProjector. Times are reference time (s), distances m.
struct ProjectionSettings {
  /// Half-width of the search window around the previous t (s). The planner runs at 20 Hz and
  /// advances t by vt * 0.05 s with vt <= 1, i.e. at most 0.05 s per step: 0.5 s leaves room for
  /// ten missed steps, yet at the speeds of the reference (a few m/s) covers only a few metres of
  /// track, so a far part of the track that passes nearby is normally outside the window (and
  /// when it is inside, the basin rule below still keeps the current branch).
  double window_half_width = 0.5;
  /// Samples over the whole window (>= 3). 41 gives 0.025 s spacing at the default width: finer
  /// than any turn of a flyable reference, so every local minimum of the distance has a sample
  /// in its basin.
  int window_samples = 41;
  /// Forward ridge crossing (m, >= 0; 0 disables): after the descent, the walk goes on towards
  /// larger t over a rise of the distance of at most this much when the distance then drops
  /// below the minimum found. A reference that starts by moving a few millimetres backwards
  /// (a spline through rest-to-rest samples often does) has a false minimum at its start right
  /// behind a vehicle that has begun to move, and progress would stop there for good. 0.02 m is
  /// far below the ridge between two branches of a track that a corridor separates.
  double ridge_tolerance = 0.02;
  /// Refinement stops when a Newton or bisection step moves t by less than this (s).
  double time_tolerance = 1e-9;
  /// Cap on refinement iterations (each is one trajectory evaluation).
  int max_refinement_iterations = 60;
  /// A window result farther than this from the position is distrusted and a global search is
  /// run (m). 1 m: a drone tracking its corridor stays well within a metre of the reference; a
  /// larger gap means the window looks at the wrong part of the track (e.g. after a reset).
  double lost_distance = 1.0;
  /// The global result replaces the distrusted window result only when its distance is at most
  /// this fraction of the window distance: clearly better, not a near tie between two branches.
  double global_acceptance_ratio = 0.5;
  /// Spacing of the coarse global sample table (s); each piece gets at least
  /// `global_samples_per_segment` samples so short pieces are not skipped.
  double global_sample_spacing = 0.02;
  int global_samples_per_segment = 4;

  /// Throws std::invalid_argument naming the first field out of range and its value (the
  /// ranges of projectionSettingFields()).
  void validate() const;
};

/// Every field's name, unit, help and valid range, in declaration order (the ranges validate()
/// checks; settings_description.hpp lists them as "projection.<name>").
SettingFields<ProjectionSettings> projectionSettingFields();

/// Result of a projection.
struct Projection {
  /// Reference time of the nearest point found, normalised (Trajectory::normalizeTime) (s).
  double t = 0.0;
  /// |position - p(t)| (m).
  double distance = 0.0;
  /// True when the result came from the global search (the window result was distrusted and the
  /// global one was clearly better).
  bool used_global_search = false;
  /// True when the window result lies on the window's edge (not an end of an open trajectory):
  /// the nearest point of this branch lies beyond, and t moved by the full half-width.
  bool at_window_edge = false;
};

/// Closest-point projection onto one trajectory. The trajectory is copied; all buffers are sized
/// in the constructor, and project() / projectGlobal() do not allocate.
///
/// project(): samples the window [t_prev - w, t_prev + w] (clamped to an open trajectory, wrapped
/// across the seam of a closed one) by descending from the sample nearest t_prev to the local
/// minimum of the distance whose basin holds t_prev (crossing forward over ridges lower than
/// ridge_tolerance), then refines it by safeguarded Newton on d/dt |p(t) - x|^2 = 0. Following
/// the basin of t_prev, rather than taking the smallest distance in the window, is what keeps the
/// projection on the current branch where another branch passes closer than the window's
/// half-width (hairpins, self-crossings).
class ClosestPointProjector {
 public:
  /// Throws std::invalid_argument when settings.validate() does.
  explicit ClosestPointProjector(const Trajectory& trajectory, ProjectionSettings settings = {});

  /// Nearest point near `previous_t` (any t: it is normalised first), with the global fallback.
  Projection project(const Eigen::Vector3d& position, double previous_t) const;
  /// Nearest point over the whole trajectory: the best few local minima of the coarse table are
  /// refined and the nearest wins.
  Projection projectGlobal(const Eigen::Vector3d& position) const;
  /// The window search of project() alone, without the fallback.
  Projection projectWindow(const Eigen::Vector3d& position, double previous_t) const;

  const Trajectory& trajectory() const { return trajectory_; }
  const ProjectionSettings& settings() const { return settings_; }
  std::size_t globalSampleCount() const { return table_times_.size(); }

 private:
  double squaredDistance(const Eigen::Vector3d& position, double t) const;
  /// Minimises |p(t) - x|^2 over [lower, upper] starting from `start`, the best sample there.
  Projection refine(const Eigen::Vector3d& position, double lower, double start,
                    double upper) const;

  Trajectory trajectory_;
  ProjectionSettings settings_;
  std::vector<double> table_times_;
  std::vector<Eigen::Vector3d> table_positions_;
};

}  // namespace cmpcc
