// cmpcc._cmpcc: scenarios, flights (run::flyScenario, the same call as `cmpcc fly`), plans and
// Monte Carlo studies (run::runStudy, as `cmpcc montecarlo`). Long calls release the GIL and
// look for a Ctrl-C about every 50 ms of wall time (a flight: every simulated second).

#include <pybind11/eigen.h>
#include <pybind11/functional.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <atomic>
#include <chrono>
#include <exception>
#include <filesystem>
#include <future>
#include <sstream>
#include <string>
#include <tuple>
#include <vector>

#include "bindings.hpp"
#include "cmpcc/report/report_writer.hpp"
#include "cmpcc/run/flight_request.hpp"
#include "cmpcc/run/run_output.hpp"
#include "cmpcc/run/scenario_argument.hpp"
#include "cmpcc/run/study_files.hpp"
#include "cmpcc/run/study_merge.hpp"
#include "cmpcc/run/study_runner.hpp"
#include "cmpcc/run/study_summary.hpp"
#include "cmpcc/scenario/builtin_scenarios.hpp"

namespace py = pybind11;

namespace cmpcc::python {
namespace {

sim::ControllerKind controllerKind(const std::string& name) {
  if (name == "cmpcc") return sim::ControllerKind::cmpcc;
  if (name == "tracking") return sim::ControllerKind::tracking;
  throw std::invalid_argument("controller '" + name + "': expected 'cmpcc' or 'tracking'");
}

// A flown run: what it was asked for (scenario and settings) and what it gave.
struct FlownRun {
  run::PreparedFlight flight;
  run::RunResult result;

  const run::FlownController& controller(const std::string& name) const {
    for (const run::FlownController& flown : result.flights) {
      if (name == sim::toString(flown.log.controller)) return flown;
    }
    throw py::key_error("controller '" + name + "' did not fly in this run");
  }
};

// The ticks as {column: (n,) array} with the run log's columns (run::flightLogColumns): the
// values log_<controller>.csv holds, without formatting and parsing them.
py::dict logArrays(const std::vector<sim::FlightTick>& ticks) {
  py::dict out;
  for (const run::FlightLogColumn& column : run::flightLogColumns()) {
    py::array_t<double> values(static_cast<py::ssize_t>(ticks.size()));
    double* data = values.mutable_data();
    for (std::size_t i = 0; i < ticks.size(); ++i) data[i] = column.value(ticks[i]);
    out[column.name] = values;
  }
  return out;
}

// A study and its result, for the Python layer (JSON as text: the package parses it).
struct Study {
  run::StudyResult result;
};

/// The controller options from the JSON the Python package writes (cmpcc._run._controller_json).
run::ControllerOptions controllerOptions(const std::string& text) {
  try {
    return run::controllerOptionsFromJson(nlohmann::json::parse(text));
  } catch (const nlohmann::json::exception& error) {
    throw std::invalid_argument(std::string("controller options: ") + error.what());
  }
}

run::StudySpec studySpec(const scenario::Scenario& scenario, const std::string& scenario_argument,
                         std::uint64_t seed, std::uint64_t runs, const std::string& sweep,
                         double laps, double duration, const std::string& controller_json,
                         std::uint64_t shard_index, std::uint64_t shard_count) {
  run::StudySpec spec;
  spec.scenario_argument = scenario_argument;
  spec.scenario_name = scenario.name;
  spec.seed = seed;
  spec.runs = runs;
  if (!sweep.empty()) spec.sweep = run::parseSweep(sweep);
  spec.laps = laps;
  spec.duration = duration;
  spec.controller = controllerOptions(controller_json);
  spec.ranges = scenario.montecarlo;
  spec.shard = run::Shard{shard_index, shard_count};
  spec.validate();
  return spec;
}

// The runs' lines of runs.jsonl or timing.jsonl (run::runLine, run::timingLine).
std::vector<std::string> jsonLines(const std::vector<run::RunRecord>& runs,
                                   std::string (*line)(const run::RunRecord&)) {
  std::vector<std::string> out;
  out.reserve(runs.size());
  for (const run::RunRecord& record : runs) out.push_back(line(record));
  return out;
}

// Runs the study on its own thread while this one (the interpreter's, GIL released between
// looks) watches for Ctrl-C: a signal cancels the study (the runs in flight finish) and raises
// KeyboardInterrupt. `progress(done, total, elapsed_s)` is called here, with the GIL.
Study runStudyInterruptibly(const scenario::Scenario& scenario, const run::StudySpec& spec,
                            unsigned jobs, const py::object& progress) {
  std::atomic<bool> cancel{false};
  std::atomic<std::uint64_t> done{0};
  const std::uint64_t total = spec.shardIndices().size();
  run::StudyOptions options;
  options.jobs = jobs;
  options.cancel = &cancel;
  options.progress = [&done](const run::StudyProgress& p) { done.store(p.done); };
  const auto start = std::chrono::steady_clock::now();
  std::future<run::StudyResult> future =
      std::async(std::launch::async, [&] { return run::runStudy(scenario, spec, options); });
  std::uint64_t reported = 0;
  bool interrupted = false;
  while (true) {
    std::future_status status;
    {
      py::gil_scoped_release release;
      status = future.wait_for(std::chrono::milliseconds(50));
    }
    if (!interrupted && PyErr_CheckSignals() != 0) {
      interrupted = true;
      cancel.store(true);
    }
    if (!interrupted && !progress.is_none() && done.load() != reported) {
      reported = done.load();
      const double elapsed =
          std::chrono::duration<double>(std::chrono::steady_clock::now() - start).count();
      progress(reported, total, elapsed);
    }
    if (status == std::future_status::ready) break;
  }
  if (interrupted) {
    // The KeyboardInterrupt PyErr_CheckSignals set stays pending; wait for the workers first.
    {
      py::gil_scoped_release release;
      future.wait();
    }
    throw py::error_already_set();
  }
  return Study{future.get()};
}

void bindScenario(py::module_& m) {
  py::class_<scenario::Scenario>(
      m, "Scenario",
      "A scenario: reference, corridor, disturbances, laps (C++ cmpcc::scenario::Scenario); "
      "from cmpcc.load_scenario or cmpcc.plan.")
      .def_readonly("name", &scenario::Scenario::name)
      .def_readonly("description", &scenario::Scenario::description)
      .def_readonly("reference", &scenario::Scenario::reference, "the Trajectory flown")
      .def_readonly("corridor", &scenario::Scenario::corridor, "the Corridor")
      .def_readonly("laps", &scenario::Scenario::laps, "laps of a closed reference")
      .def_readonly("jerk_limit", &scenario::Scenario::jerk_limit,
                    "jerk bound the scenario is tuned for (m/s^3; 0: MpcSettings' default)")
      .def_property_readonly(
          "planned", [](const scenario::Scenario& s) { return s.world.has_value(); },
          "made by the global planner from a world and a taught path")
      .def_property_readonly(
          "disturbed", [](const scenario::Scenario& s) { return run::isDisturbed(s.disturbances); },
          "has any disturbance")
      .def("__repr__", [](const scenario::Scenario& s) {
        return "Scenario('" + s.name + "': " + s.description + ")";
      });
  m.def(
      "load_scenario",
      [](const std::filesystem::path& name_or_file) {
        py::gil_scoped_release release;
        return run::loadScenarioArgument(name_or_file.string());
      },
      py::arg("name_or_file"),
      "A built-in scenario by name, else a scenario file (a world + path scenario is planned). "
      "Raises ValueError listing the built-in names, cmpcc.LoadError for a bad file.");
  m.def("builtin_scenarios", &scenario::builtinScenarioNames, "The built-in scenario names.");
}

void bindFlight(py::module_& m) {
  py::class_<run::FlightRequest>(m, "FlightRequest",
                                 "What to fly (C++ cmpcc::run::FlightRequest); cmpcc.fly fills "
                                 "it from its keyword arguments.")
      .def(py::init<>())
      .def_readwrite("scenario", &run::FlightRequest::scenario)
      .def_readwrite("reference", &run::FlightRequest::reference)
      .def_readwrite("corridor", &run::FlightRequest::corridor)
      .def_property(
          "controllers",
          [](const run::FlightRequest& r) {
            std::vector<std::string> names;
            for (const sim::ControllerKind kind : r.controllers) names.push_back(toString(kind));
            return names;
          },
          [](run::FlightRequest& r, const std::vector<std::string>& names) {
            r.controllers.clear();
            for (const std::string& name : names) r.controllers.push_back(controllerKind(name));
          })
      .def_readwrite("laps", &run::FlightRequest::laps)
      .def_readwrite("duration", &run::FlightRequest::duration)
      .def_readwrite("no_disturbance", &run::FlightRequest::no_disturbance)
      .def_readwrite("seed", &run::FlightRequest::seed)
      .def_readwrite("wind", &run::FlightRequest::wind)
      .def_property(
          "hit",
          [](const run::FlightRequest& r) -> py::object {
            if (!r.hit) return py::none();
            return py::make_tuple(r.hit->start_time, r.hit->force.x(), r.hit->force.y(),
                                  r.hit->force.z(), r.hit->duration);
          },
          [](run::FlightRequest& r, const std::optional<std::vector<double>>& hit) {
            if (!hit) {
              r.hit.reset();
              return;
            }
            if (hit->size() != 5) {
              throw std::invalid_argument("hit: expected (t, fx, fy, fz, duration), got " +
                                          std::to_string(hit->size()) + " numbers");
            }
            sim::ImpulseDisturbance impulse;
            impulse.start_time = (*hit)[0];
            impulse.force = Eigen::Vector3d((*hit)[1], (*hit)[2], (*hit)[3]);
            impulse.duration = (*hit)[4];
            r.hit = impulse;
          })
      .def_readwrite("gust", &run::FlightRequest::gust)
      .def_property(
          "controller_json",
          [](const run::FlightRequest& r) {
            return run::controllerOptionsJson(r.controller).dump();
          },
          [](run::FlightRequest& r, const std::string& text) {
            r.controller = controllerOptions(text);
          },
          "the controller options (run::ControllerOptions) as JSON, {\"set\": "
          "{\"mpc.horizon\": 40, ...}}")
      .def_readwrite("solve_latency", &run::FlightRequest::solve_latency)
      .def_readwrite("injected_latency", &run::FlightRequest::injected_latency)
      .def_property(
          "odometry_faults",
          [](const run::FlightRequest& r) {
            std::vector<std::tuple<std::string, double, double>> faults;
            for (const sim::OdometryFault& f : r.odometry_faults) {
              faults.emplace_back(sim::toString(f.kind), f.start_time, f.duration);
            }
            return faults;
          },
          [](run::FlightRequest& r,
             const std::vector<std::tuple<std::string, double, double>>& faults) {
            r.odometry_faults.clear();
            for (const auto& [kind, start, duration] : faults) {
              sim::OdometryFault fault;
              fault.kind = sim::odometryFaultKindFrom(kind);
              fault.start_time = start;
              fault.duration = duration;
              r.odometry_faults.push_back(fault);
            }
          })
      .def_property(
          "montecarlo",
          [](const run::FlightRequest& r) -> py::object {
            if (!r.montecarlo) return py::none();
            return py::make_tuple(r.montecarlo->seed, r.montecarlo->run, r.montecarlo->runs,
                                  r.montecarlo->sweep);
          },
          [](run::FlightRequest& r,
             const std::optional<
                 std::tuple<std::uint64_t, std::uint64_t, std::uint64_t, std::string>>& replay) {
            if (!replay) {
              r.montecarlo.reset();
              return;
            }
            run::MonteCarloReplay value;
            std::tie(value.seed, value.run, value.runs, value.sweep) = *replay;
            r.montecarlo = value;
          })
      .def_readwrite("undisturbed_companion", &run::FlightRequest::undisturbed_companion);

  py::class_<FlownRun>(m, "FlownRun", "A flown run in memory (wrapped by cmpcc.Run).")
      .def_property_readonly(
          "scenario",
          [](const FlownRun& r) -> const scenario::Scenario& { return r.flight.scenario; })
      .def_property_readonly("controllers",
                             [](const FlownRun& r) {
                               std::vector<std::string> names;
                               for (const run::FlownController& f : r.result.flights) {
                                 names.push_back(sim::toString(f.log.controller));
                               }
                               return names;
                             })
      .def_property_readonly(
          "controller_settings", [](const FlownRun& r) { return r.flight.settings.cmpcc; },
          "the ControllerSettings CMPCC flew with (the scenario's and the options')")
      .def("summary_json", [](const FlownRun& r) { return run::runSummary(r.result).dump(); })
      .def("report_data_json",
           [](const FlownRun& r) { return run::reportData(r.flight.scenario, r.result).dump(); })
      .def("log_arrays",
           [](const FlownRun& r, const std::string& name) {
             return logArrays(r.controller(name).log.ticks);
           })
      .def("timing_csv",
           [](const FlownRun& r, const std::string& name) {
             std::ostringstream out;
             run::writeTimingLog(out, r.controller(name).log);
             return out.str();
           })
      .def("undisturbed_arrays",
           [](const FlownRun& r) -> py::object {
             if (r.result.undisturbed_cmpcc.empty()) return py::none();
             return logArrays(r.result.undisturbed_cmpcc);
           })
      .def("montecarlo_draw_json",
           [](const FlownRun& r) -> py::object {
             if (!r.flight.montecarlo_draw) return py::none();
             return py::str(run::drawJson(*r.flight.montecarlo_draw).dump());
           })
      .def("write", [](const FlownRun& r, const std::string& directory) {
        py::gil_scoped_release release;
        return run::writeRunDirectory(directory, r.flight.scenario, r.result);
      });

  m.def(
      "fly",
      [](const run::FlightRequest& request, const py::object& progress,
         const scenario::Scenario* loaded) {
        py::gil_scoped_release release;
        run::PreparedFlight flight =
            loaded ? run::prepareFlight(request, *loaded) : run::prepareFlight(request);
        run::RunResult result = run::flyScenario(
            flight, [&progress](sim::ControllerKind kind, double time, double end) {
              py::gil_scoped_acquire acquire;
              if (!progress.is_none()) progress(sim::toString(kind), time, end);
              throwIfInterrupted();
            });
        return FlownRun{std::move(flight), std::move(result)};
      },
      py::arg("request"), py::arg("progress") = py::none(), py::arg("scenario") = nullptr,
      "Flies a FlightRequest (run::flyScenario, as `cmpcc fly`), on `scenario` when given "
      "instead of request.scenario; progress(controller, time_s, end_s) about once per "
      "simulated second.");
  m.def(
      "write_report",
      [](const std::string& run_dir) {
        py::gil_scoped_release release;
        return report::writeReport(run_dir);
      },
      py::arg("run_dir"), "Re-creates RUN_DIR/report.html (`cmpcc report`); returns its path.");
}

void bindPlan(py::module_& m) {
  m.def(
      "plan_summary_json",
      [](const scenario::Scenario& s, double planning_time_s) {
        return run::planSummary(s, planning_time_s).dump();
      },
      py::arg("scenario"), py::arg("planning_time_s"), "plan.json of a scenario (`cmpcc plan`).");
  m.def(
      "write_plan",
      [](const std::string& directory, const scenario::Scenario& s, const std::string& plan) {
        const nlohmann::json summary = nlohmann::json::parse(plan);
        py::gil_scoped_release release;
        return run::writePlanDirectory(directory, s, summary);
      },
      py::arg("directory"), py::arg("scenario"), py::arg("plan_json"),
      "`cmpcc plan`'s files; returns the report's path.");
}

void bindStudy(py::module_& m) {
  py::class_<Study>(m, "Study", "A Monte Carlo study's result (wrapped by cmpcc.Study).")
      .def_property_readonly("complete", [](const Study& s) { return s.result.complete; })
      .def_property_readonly("wall_time_s", [](const Study& s) { return s.result.wall_time_s; })
      .def_property_readonly("jobs", [](const Study& s) { return s.result.jobs; })
      .def("runs_jsonl", [](const Study& s) { return jsonLines(s.result.runs, run::runLine); })
      .def("timings_jsonl",
           [](const Study& s) { return jsonLines(s.result.runs, run::timingLine); })
      .def("summary_json", [](const Study& s) { return run::studySummary(s.result).dump(); })
      .def("timing_json", [](const Study& s) { return run::studyTiming(s.result).dump(); })
      .def("write", [](const Study& s, const std::string& directory) {
        py::gil_scoped_release release;
        return run::writeStudyDirectory(directory, s.result);
      });
  m.def(
      "run_study",
      [](const scenario::Scenario& scenario, const std::string& scenario_argument,
         std::uint64_t seed, std::uint64_t runs, const std::string& sweep, double laps,
         double duration, const std::string& controller_json, std::uint64_t shard_index,
         std::uint64_t shard_count, unsigned jobs, const py::object& progress) {
        const run::StudySpec spec = studySpec(scenario, scenario_argument, seed, runs, sweep, laps,
                                              duration, controller_json, shard_index, shard_count);
        return runStudyInterruptibly(scenario, spec, jobs, progress);
      },
      py::arg("scenario"), py::arg("scenario_argument"), py::arg("seed"), py::arg("runs"),
      py::arg("sweep"), py::arg("laps"), py::arg("duration"), py::arg("controller_json"),
      py::arg("shard_index"), py::arg("shard_count"), py::arg("jobs"), py::arg("progress"),
      "run::runStudy on worker threads (the shard's indices i % count == index).");
  m.def(
      "study_total_runs",
      [](const scenario::Scenario& scenario, const std::string& scenario_argument,
         std::uint64_t seed, std::uint64_t runs, const std::string& sweep, double laps,
         double duration, const std::string& controller_json) {
        return studySpec(scenario, scenario_argument, seed, runs, sweep, laps, duration,
                         controller_json, 0, 1)
            .totalRuns();
      },
      py::arg("scenario"), py::arg("scenario_argument"), py::arg("seed"), py::arg("runs"),
      py::arg("sweep"), py::arg("laps"), py::arg("duration"), py::arg("controller_json"),
      "Validates a study's spec (ValueError naming the field) and returns its number of runs.");
  m.def(
      "assemble_study",
      [](const scenario::Scenario& scenario, const std::string& scenario_argument,
         std::uint64_t seed, std::uint64_t runs, const std::string& sweep, double laps,
         double duration, const std::string& controller_json,
         const std::vector<std::string>& run_lines, const std::vector<std::string>& timing_lines,
         double wall_time_s, unsigned jobs) {
        const run::StudySpec spec = studySpec(scenario, scenario_argument, seed, runs, sweep, laps,
                                              duration, controller_json, 0, 1);
        return Study{run::assembleStudy(spec, run::parseRunsAndTimings(run_lines, timing_lines),
                                        wall_time_s, jobs)};
      },
      py::arg("scenario"), py::arg("scenario_argument"), py::arg("seed"), py::arg("runs"),
      py::arg("sweep"), py::arg("laps"), py::arg("duration"), py::arg("controller_json"),
      py::arg("run_lines"), py::arg("timing_lines"), py::arg("wall_time_s"), py::arg("jobs"),
      "The whole study from runs flown by shards elsewhere (run::assembleStudy).");
}

}  // namespace

void bindRun(py::module_& m) {
  bindScenario(m);
  bindFlight(m);
  bindPlan(m);
  bindStudy(m);
}

}  // namespace cmpcc::python
