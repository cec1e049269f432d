#pragma once
/// @file
/// The metrics table `cmpcc fly` prints: one row per entry of sim::flightMetricDescription()
/// that a flight has, under its group's heading, one column per controller, "-" where a
/// controller has no such figure (the baseline's solve times).

#include <string>

#include "cmpcc/run/run_result.hpp"

namespace cmpcc::run {

/// The table as text, lines ending in '\n'.
std::string metricsTable(const RunResult& result);

}  // namespace cmpcc::run
