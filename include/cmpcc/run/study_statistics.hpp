#pragma once
/// @file
/// Statistics of a Monte Carlo study: success rates with Wilson score intervals, and the largest
/// swept magnitude at which a controller still succeeds often enough.

#include <cstdint>
#include <optional>
#include <vector>

namespace cmpcc::run {

/// z of a two-sided 95 % interval, as customarily rounded.
inline constexpr double kZ95 = 1.96;

struct Interval {
  double low = 0.0;
  double high = 1.0;
};

/// Wilson score interval of a binomial proportion: successes of trials at quantile z,
/// (p + z^2 / 2n +- z sqrt(p (1 - p) / n + z^2 / 4n^2)) / (1 + z^2 / n), clamped to [0, 1].
/// [0, 1] for no trials. Throws std::invalid_argument when successes > trials.
Interval wilsonInterval(std::uint64_t successes, std::uint64_t trials, double z = kZ95);

/// One step of a sweep: the fixed magnitude and how its runs went.
struct SweepPoint {
  double value = 0.0;
  std::uint64_t runs = 0;
  std::uint64_t successes = 0;
};

/// How a sweep step counts as passing `rate` (0.95).
enum class PassCriterion {
  point_estimate,  ///< successes / runs >= rate
  lower_bound      ///< the Wilson interval's lower end >= rate (needs >= 73 runs at 100 %)
};

/// The largest value of `points` (in the given order, increasing magnitude) up to which every
/// step passes: the value of the last step before the first failing one; std::nullopt when the
/// first step already fails or has no runs. A step without runs fails.
std::optional<double> largestPassingValue(const std::vector<SweepPoint>& points, double rate,
                                          PassCriterion criterion);

}  // namespace cmpcc::run
