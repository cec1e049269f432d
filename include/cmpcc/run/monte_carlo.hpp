#pragma once
/// @file
/// The flights of a Monte Carlo study (`cmpcc montecarlo`, docs/run-output.md "Monte Carlo
/// study"): the settings every run starts from and each run's draw, which `cmpcc fly
/// --montecarlo-run` repeats to replay a run bit for bit. The study itself is split by concept:
/// study_spec.hpp (what it is), run_record.hpp (one run), study_runner.hpp (flying it),
/// study_summary.hpp (its statistics), study_files.hpp (its folder) and study_merge.hpp (shards).
///
/// Everything in runs.jsonl and summary.json is a function of the scenario, the study's spec and
/// the flights (bit-reproducible); wall-clock solve times go to timing.jsonl and timing.json, so
/// that the same study gives the same bytes whatever the number of threads or shards.

#include <cstdint>

#include "cmpcc/run/monte_carlo_draw.hpp"
#include "cmpcc/run/study_spec.hpp"
#include "cmpcc/scenario/scenario.hpp"
#include "cmpcc/sim/flight_run.hpp"

namespace cmpcc::run {

/// The flight settings of a run (resolveFlightSettings): the scenario's with the spec's laps,
/// duration and controller options, no plan snapshots, then `draw` (none: before the draw).
sim::FlightSettings studyFlightSettings(const scenario::Scenario& scenario, const StudySpec& spec,
                                        const MonteCarloDraw* draw = nullptr);
/// Run `index`'s draw (drawRun with the spec's seed, sweep step and ranges).
MonteCarloDraw studyDraw(const StudySpec& spec, std::uint64_t index, double nominal_duration_s);

}  // namespace cmpcc::run
