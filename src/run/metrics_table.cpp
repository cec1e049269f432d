#include "cmpcc/run/metrics_table.hpp"

#include <iomanip>
#include <sstream>

#include "cmpcc/sim/metric_description.hpp"

namespace cmpcc::run {

std::string metricsTable(const RunResult& result) {
  constexpr int kLabelWidth = 34;
  constexpr int kValueWidth = 14;
  std::ostringstream out;
  out << std::left << std::setw(kLabelWidth) << "metric";
  for (const FlownController& flight : result.flights)
    out << std::right << std::setw(kValueWidth) << sim::toString(flight.log.controller);
  out << "\n";
  const sim::MetricDescription* previous = nullptr;
  for (const sim::MetricDescription& metric : sim::flightMetricDescription()) {
    bool any = false;
    for (const FlownController& flight : result.flights)
      any = any || sim::hasMetric(metric, flight.metrics);
    if (!any) continue;
    if (previous == nullptr || previous->group != metric.group)
      out << "[" << sim::toString(metric.group) << "]\n";
    previous = &metric;
    out << std::left << std::setw(kLabelWidth) << sim::labelWithUnit(metric);
    for (const FlownController& flight : result.flights) {
      const bool has = sim::hasMetric(metric, flight.metrics) &&
                       sim::controllerHasMetric(metric, flight.log.controller);
      out << std::right << std::setw(kValueWidth)
          << (has ? sim::formatMetric(metric, metric.value(flight.metrics)) : "-");
    }
    out << "\n";
  }
  return out.str();
}

}  // namespace cmpcc::run
