#include "cmpcc/run/study_statistics.hpp"

#include <algorithm>
#include <cmath>
#include <stdexcept>
#include <string>

namespace cmpcc::run {

Interval wilsonInterval(std::uint64_t successes, std::uint64_t trials, double z) {
  if (successes > trials) {
    throw std::invalid_argument("wilsonInterval: " + std::to_string(successes) + " successes of " +
                                std::to_string(trials) + " trials");
  }
  if (trials == 0) return {0.0, 1.0};
  const double n = static_cast<double>(trials);
  const double p = static_cast<double>(successes) / n;
  const double z2 = z * z;
  const double denominator = 1.0 + z2 / n;
  const double centre = p + z2 / (2.0 * n);
  const double spread = z * std::sqrt(p * (1.0 - p) / n + z2 / (4.0 * n * n));
  return {std::max(0.0, (centre - spread) / denominator),
          std::min(1.0, (centre + spread) / denominator)};
}

std::optional<double> largestPassingValue(const std::vector<SweepPoint>& points, double rate,
                                          PassCriterion criterion) {
  std::optional<double> largest;
  for (const SweepPoint& point : points) {
    if (point.runs == 0) break;
    const double measure =
        criterion == PassCriterion::point_estimate
            ? static_cast<double>(point.successes) / static_cast<double>(point.runs)
            : wilsonInterval(point.successes, point.runs).low;
    if (measure < rate) break;
    largest = point.value;
  }
  return largest;
}

}  // namespace cmpcc::run
