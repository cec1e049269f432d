#pragma once
/// @file
/// A path re-timed by a separate time profile, as one trajectory: what a planner that hands over
/// a path and its time profile (the authors' planner does) amounts to for the controller. The
/// motion p(t) = r(s(t)) is sampled on a fixed time step with its exact velocity r' ds/dt and
/// acceleration r'' (ds/dt)^2 + r' d2s/dt2, and fitted by quintic Hermite pieces through those
/// samples. The profile's acceleration jumps (piecewise-constant d2s/dt2) fall inside pieces, so
/// the fit is C2 while p(t) itself is only C1; between samples it departs from the path by at
/// most about |jump of the acceleration| step^2 / 8 (0.1 mm at 10 m/s^2 and 10 ms).

#include "cmpcc/planning/time_profile.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::planning {

/// The re-timed reference on [profile.time.front(), profile.time.back()], closed when `path` is
/// (the profile must then cover one lap, as optimizeTimeProfile's periodic profile does), open
/// otherwise. Throws std::invalid_argument when sample_step is not positive and finite or the
/// profile has fewer than two nodes.
Trajectory retimedReference(const Trajectory& path, const TimeProfile& profile,
                            double sample_step = 0.01);

}  // namespace cmpcc::planning
