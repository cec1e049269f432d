// cmpcc._cmpcc: the core types (trajectories, corridors, settings, the controller) with numpy
// arrays in and out, and the loaders' errors as Python exceptions.

#include <pybind11/eigen.h>
#include <pybind11/numpy.h>
#include <pybind11/pybind11.h>
#include <pybind11/stl.h>
#include <pybind11/stl/filesystem.h>

#include <cmath>
#include <filesystem>
#include <limits>
#include <sstream>
#include <string>
#include <vector>

#include "bindings.hpp"
#include "cmpcc/core/number_text.hpp"
#include "cmpcc/geometry/corridor.hpp"
#include "cmpcc/geometry/union_clearance.hpp"
#include "cmpcc/io/corridor_file.hpp"
#include "cmpcc/io/load_error.hpp"
#include "cmpcc/io/trajectory_file.hpp"
#include "cmpcc/mpc/controller.hpp"
#include "cmpcc/mpc/controller_settings.hpp"
#include "cmpcc/mpc/mpc_settings.hpp"
#include "cmpcc/mpc/settings_description.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace py = pybind11;

namespace cmpcc::python {
namespace {

using Points = Eigen::Matrix<double, Eigen::Dynamic, 3, Eigen::RowMajor>;
using Times = py::array_t<double, py::array::c_style | py::array::forcecast>;

// Times as a flat vector (a scalar is one time, any array is read in C order).
std::vector<double> flatTimes(const Times& times) {
  const double* data = times.data();
  return std::vector<double>(data, data + times.size());
}

Points pointsFrom(const py::array_t<double, py::array::c_style | py::array::forcecast>& points,
                  const char* name) {
  if (points.ndim() == 1 && points.shape(0) == 3) {
    Points one(1, 3);
    for (int j = 0; j < 3; ++j) one(0, j) = points.data()[j];
    return one;
  }
  if (points.ndim() != 2 || points.shape(1) != 3) {
    throw std::invalid_argument(std::string(name) + ": expected an (n, 3) array of points, got " +
                                std::to_string(points.ndim()) + " dimensions");
  }
  Points out(points.shape(0), 3);
  std::copy(points.data(), points.data() + points.size(), out.data());
  return out;
}

template <class Evaluate>
Points evaluateAt(const Trajectory& trajectory, const Times& times, Evaluate evaluate) {
  const std::vector<double> flat = flatTimes(times);
  Points out(static_cast<Eigen::Index>(flat.size()), 3);
  for (std::size_t i = 0; i < flat.size(); ++i) {
    out.row(static_cast<Eigen::Index>(i)) = evaluate(trajectory, flat[i]).transpose();
  }
  return out;
}

Eigen::Vector3d vector3(const py::array_t<double, py::array::c_style | py::array::forcecast>& v,
                        const char* name) {
  if (v.size() != 3) {
    throw std::invalid_argument(std::string(name) + ": expected 3 numbers, got " +
                                std::to_string(v.size()));
  }
  return Eigen::Vector3d(v.data()[0], v.data()[1], v.data()[2]);
}

// A snapshot of one controller step: the plan, the tubes it was solved in and the report.
struct StepResult {
  TrajectoryPlan plan;
  std::vector<Points> tubes;
  StepReport report;
  bool initialized = false;
};

const char* statusName(IpmStatus status) {
  switch (status) {
    case IpmStatus::solved:
      return "solved";
    case IpmStatus::max_iterations:
      return "max_iterations";
    case IpmStatus::primal_infeasible:
      return "primal_infeasible";
    case IpmStatus::dual_infeasible:
      return "dual_infeasible";
    case IpmStatus::numerical_failure:
      return "numerical_failure";
    case IpmStatus::solved_inaccurate:
      return "solved_inaccurate";
  }
  return "unknown";
}

const char* sourceName(PlanSource source) {
  switch (source) {
    case PlanSource::solved:
      return "solved";
    case PlanSource::previous_plan:
      return "previous_plan";
    case PlanSource::reinitialized:
      return "reinitialized";
    case PlanSource::stop:
      return "stop";
    case PlanSource::escape:
      return "escape";
  }
  return "unknown";
}

const char* failureName(FailureReason reason) {
  switch (reason) {
    case FailureReason::none:
      return "none";
    case FailureReason::solver_status:
      return "solver_status";
    case FailureReason::non_finite:
      return "non_finite";
    case FailureReason::invalid_estimate:
      return "invalid_estimate";
    case FailureReason::stale_estimate:
      return "stale_estimate";
    case FailureReason::frozen_estimate:
      return "frozen_estimate";
    case FailureReason::no_local_corridor:
      return "no_local_corridor";
  }
  return "unknown";
}

py::dict solveInfo(const IpmInfo& info) {
  py::dict out;
  out["status"] = statusName(info.status);
  out["status_text"] = toString(info.status);
  out["iterations"] = info.iterations;
  out["res_stationarity"] = info.res_stationarity;
  out["res_equality"] = info.res_equality;
  out["res_inequality"] = info.res_inequality;
  out["res_complementarity"] = info.res_complementarity;
  out["objective"] = info.objective;
  out["solve_time_us"] = info.solve_time_us;
  out["integrator_chain"] = info.integrator_chain;
  out["cold_retried"] = info.cold_retried;
  return out;
}

py::dict stepReport(const StepReport& report) {
  py::dict out;
  // The C++ enumerators' names as keys; toString's sentences as *_text.
  out["source"] = sourceName(report.source);
  out["source_text"] = toString(report.source);
  out["failure"] = failureName(report.failure);
  out["failure_text"] = toString(report.failure);
  out["solver"] = solveInfo(report.solver);
  out["reference_time"] = report.reference_time;
  out["contouring_distance"] = report.contouring_distance;
  out["max_tube_slack"] = report.max_tube_slack;
  out["stages_without_tube"] = report.stages_without_tube;
  out["binding_tube_stages"] = report.binding_tube_stages;
  out["polyhedron"] = report.polyhedron;
  out["consecutive_failures"] = report.consecutive_failures;
  out["disturbance_estimate"] = report.disturbance_estimate;
  out["disturbance_updated"] = report.disturbance_updated;
  out["step_time_us"] = report.step_time_us;
  py::dict local;
  local["used"] = report.local.used;
  local["status"] = toString(report.local.status);
  local["cause"] = toString(report.local.cause);
  local["no_cloud"] = report.local.no_cloud;
  local["polyhedra"] = report.local.polyhedra;
  local["blocked_arc"] = report.local.blocked_arc;
  local["stop_time"] = report.local.stop_time;
  local["reference_seed"] = report.local.reference_seed;
  out["local"] = local;
  return out;
}

py::dict samplePlan(const TrajectoryPlan& plan, const Times& times) {
  const std::vector<double> flat = flatTimes(times);
  const auto n = static_cast<Eigen::Index>(flat.size());
  Points position(n, 3), velocity(n, 3), acceleration(n, 3), jerk(n, 3), feedforward(n, 3);
  Eigen::VectorXd reference_time(n), progress_rate(n), progress_acceleration(n);
  for (Eigen::Index i = 0; i < n; ++i) {
    const PlanSample s = plan.sample(flat[static_cast<std::size_t>(i)]);
    position.row(i) = s.position.transpose();
    velocity.row(i) = s.velocity.transpose();
    acceleration.row(i) = s.acceleration.transpose();
    jerk.row(i) = s.jerk.transpose();
    feedforward.row(i) = s.feedforward_acceleration.transpose();
    reference_time(i) = s.reference_time;
    progress_rate(i) = s.progress_rate;
    progress_acceleration(i) = s.progress_acceleration;
  }
  py::dict out;
  out["position"] = position;
  out["velocity"] = velocity;
  out["acceleration"] = acceleration;
  out["jerk"] = jerk;
  out["feedforward_acceleration"] = feedforward;
  out["reference_time"] = reference_time;
  out["progress_rate"] = progress_rate;
  out["progress_acceleration"] = progress_acceleration;
  return out;
}

template <class Settings>
void setFields(py::class_<Settings>& cls, std::vector<const char*> fields) {
  py::tuple names(fields.size());
  for (std::size_t i = 0; i < fields.size(); ++i) names[i] = fields[i];
  cls.attr("_fields") = names;
}

// A value of a settings field as Python writes it: 0.05, 20, True, (8, 8, 8).
std::string pythonValueText(SettingKind kind, const double* values) {
  if (kind == SettingKind::flag) return values[0] != 0.0 ? "True" : "False";
  if (kind != SettingKind::vector3) return shortestNumberText(values[0]);
  return "(" + shortestNumberText(values[0]) + ", " + shortestNumberText(values[1]) + ", " +
         shortestNumberText(values[2]) + ")";
}

// Every field of `Settings` bound from its description (SettingFields): the attribute, its
// docstring (the help, the range and the default; `other` adds a second default, e.g. a
// controller's), and `_fields` for repr.
template <class Settings>
void bindFields(py::class_<Settings>& cls, const SettingFields<Settings>& fields,
                const Settings* other = nullptr, const char* other_name = nullptr) {
  static const Settings defaults;  // static: zero-filled padding (gcc -Wmaybe-uninitialized)
  std::vector<const char*> names;
  for (const SettingField<Settings>& field : fields) {
    const SettingDescription& description = field.description;
    double values[3];
    readSettingField(field, defaults, values);
    std::string doc = std::string(description.help) + " Range " + settingRuleText(description) +
                      (description.unit[0] != '\0' ? std::string(" ") + description.unit : "") +
                      "; default " + pythonValueText(description.kind, values);
    if (other != nullptr) {
      readSettingField(field, *other, values);
      doc += std::string(", ") + other_name + ": " + pythonValueText(description.kind, values);
    }
    doc += ".";
    switch (description.kind) {
      case SettingKind::real:
        cls.def_readwrite(description.key, field.real, doc.c_str());
        break;
      case SettingKind::integer:
        cls.def_readwrite(description.key, field.integer, doc.c_str());
        break;
      case SettingKind::flag:
        cls.def_readwrite(description.key, field.flag, doc.c_str());
        break;
      case SettingKind::vector3:
        cls.def_readwrite(description.key, field.vector3, doc.c_str());
        break;
    }
    names.push_back(description.key);
  }
  setFields(cls, names);
}

void bindSettings(py::module_& m) {
  py::class_<MpcSettings> mpc(m, "MpcSettings",
                              "Settings of the CMPCC QP (C++ cmpcc::MpcSettings); every field "
                              "starts at its documented default. validate() raises ValueError "
                              "naming the field.");
  mpc.def(py::init<>())
      .def("validate", &MpcSettings::validate, "Raises ValueError naming an invalid field.");
  bindFields(mpc, mpcSettingFields());

  py::class_<DisturbanceObserverSettings> observer(
      m, "DisturbanceObserverSettings",
      "The disturbance observer (C++ cmpcc::DisturbanceObserverSettings), documented defaults.");
  observer.def(py::init<>())
      .def("validate", &DisturbanceObserverSettings::validate,
           "Raises ValueError naming an invalid field.");
  bindFields(observer, disturbanceObserverSettingFields());

  py::class_<IpmSettings> solver(
      m, "IpmSettings",
      "The interior-point solver (C++ cmpcc::IpmSettings). IpmSettings() is the robust preset "
      "(1e-8 tolerances, 50 iterations, no warm start); a controller's solver is "
      "cmpcc::controllerSolverSettings() (1e-6, 25, warm start and cold retry; docs/solver.md): "
      "each field documents both defaults.");
  solver.def(py::init<>())
      .def("validate", &IpmSettings::validate, "Raises ValueError naming an invalid field.");
  const IpmSettings controller_solver = controllerSolverSettings();
  bindFields(solver, ipmSettingFields(), &controller_solver, "a controller's");

  py::class_<ProjectionSettings> projection(
      m, "ProjectionSettings",
      "The closest-point projection onto the reference (C++ cmpcc::ProjectionSettings), "
      "documented defaults.");
  projection.def(py::init<>())
      .def("validate", &ProjectionSettings::validate, "Raises ValueError naming an invalid field.");
  bindFields(projection, projectionSettingFields());

  py::class_<TubeSettings> tube(
      m, "TubeSettings",
      "The polygon tube's tolerances and corridor search (C++ cmpcc::TubeSettings), documented "
      "defaults.");
  tube.def(py::init<>())
      .def("validate", &TubeSettings::validate, "Raises ValueError naming an invalid field.");
  bindFields(tube, tubeSettingFields());

  py::class_<VehicleEnvelope> envelope(
      m, "VehicleEnvelope",
      "The vehicle's tilt and thrust envelope (C++ cmpcc::VehicleEnvelope), off by default; "
      "documented defaults (docs/decisions.md, \"Vehicle envelope\").");
  envelope.def(py::init<>())
      .def("validate", &VehicleEnvelope::validate, "Raises ValueError naming an invalid field.");
  bindFields(envelope, vehicleEnvelopeSettingFields());

  py::class_<local::LocalCorridorSettings> local_corridor(
      m, "LocalCorridorSettings",
      "Settings of the local corridor cutter (C++ cmpcc::local::LocalCorridorSettings), used by "
      "the controller when corridor_source is 1 or 2; documented defaults.");
  local_corridor.def(py::init<>())
      .def("validate", &local::LocalCorridorSettings::validate,
           "Raises ValueError naming an invalid field.");
  bindFields(local_corridor, local::localCorridorSettingFields());

  py::class_<ControllerSettings> controller(
      m, "ControllerSettings",
      "Settings of the CMPCC controller (C++ cmpcc::ControllerSettings): the QP's `mpc`, the "
      "`disturbance_observer`, the inner-loop `acceleration_lag` and the fallback rules; "
      "documented defaults. Nested settings are edited in place: s.mpc.horizon = 30.");
  controller.def(py::init<>())
      .def_readwrite("mpc", &ControllerSettings::mpc, "MpcSettings")
      .def_readwrite("disturbance_observer", &ControllerSettings::disturbance_observer,
                     "DisturbanceObserverSettings")
      .def_readwrite("acceleration_lag", &ControllerSettings::acceleration_lag,
                     "per-axis lag of the vehicle's acceleration the command leads (s), 0")
      .def_readwrite("max_consecutive_failures", &ControllerSettings::max_consecutive_failures,
                     "failed solves in a row before re-initialising, 3")
      .def_readwrite("solver", &ControllerSettings::solver, "IpmSettings")
      .def_readwrite("projection", &ControllerSettings::projection, "ProjectionSettings")
      .def_readwrite("tube", &ControllerSettings::tube, "TubeSettings")
      .def_readwrite("envelope", &ControllerSettings::envelope, "VehicleEnvelope")
      .def_readwrite("max_estimate_age", &ControllerSettings::max_estimate_age,
                     "older stamped estimates are rejected, 0.1 s")
      .def_readwrite("corridor_source", &ControllerSettings::corridor_source,
                     "tubes from 0 the global corridor, 1 the local corridor, 2 both, 0")
      .def_readwrite("local_stop_distance", &ControllerSettings::local_stop_distance,
                     "a blocked reference is stopped this far short, 0.3 m")
      .def_readwrite("local_seed_length", &ControllerSettings::local_seed_length,
                     "a seed from the reference spans at least this far, 3 m")
      .def_readwrite("local_lead_faces", &ControllerSettings::local_lead_faces,
                     "local tubes also hold their polyhedron's forward faces, False")
      .def_readwrite("local_slice_at_plan", &ControllerSettings::local_slice_at_plan,
                     "local tubes are sliced where the previous plan is, False")
      .def_readwrite("local_escape_speed", &ControllerSettings::local_escape_speed,
                     "inside the clearance of points, move away at this speed, 0 m/s")
      .def_readwrite("local_corridor", &ControllerSettings::local_corridor, "LocalCorridorSettings")
      .def("validate", &ControllerSettings::validate, "Raises ValueError naming an invalid field.");
  setFields(controller,
            {"mpc", "solver", "projection", "tube", "disturbance_observer", "envelope",
             "acceleration_lag", "max_consecutive_failures", "max_estimate_age", "corridor_source",
             "local_stop_distance", "local_seed_length", "local_lead_faces", "local_slice_at_plan",
             "local_escape_speed", "local_corridor"});
}

void bindStepResult(py::module_& m) {
  py::class_<StepResult>(m, "Plan",
                         "The plan of one Controller.step: stage arrays, the re-timing, the tubes "
                         "as vertex arrays, the solve's info and the step's report. A copy: later "
                         "steps do not change it.")
      .def_property_readonly(
          "start_time", [](const StepResult& r) { return r.plan.startTime(); }, "s")
      .def_property_readonly(
          "dt", [](const StepResult& r) { return r.plan.dt(); }, "stage length (s)")
      .def_property_readonly(
          "horizon", [](const StepResult& r) { return r.plan.horizon(); }, "stages N")
      .def_property_readonly(
          "times",
          [](const StepResult& r) {
            Eigen::VectorXd t(r.plan.horizon() + 1);
            for (int k = 0; k <= r.plan.horizon(); ++k) t(k) = r.plan.startTime() + k * r.plan.dt();
            return t;
          },
          "(N+1,) flight times of the stages (s)")
      .def_property_readonly(
          "states",
          [](const StepResult& r) {
            Eigen::Matrix<double, Eigen::Dynamic, 12, Eigen::RowMajor> s(r.plan.horizon() + 1, 12);
            for (int k = 0; k <= r.plan.horizon(); ++k) s.row(k) = r.plan.state(k).transpose();
            return s;
          },
          "(N+1, 12) states [x, vx, ax, y, vy, ay, z, vz, az, t, vt, at]")
      .def_property_readonly(
          "inputs",
          [](const StepResult& r) {
            Eigen::Matrix<double, Eigen::Dynamic, 4, Eigen::RowMajor> u(r.plan.horizon(), 4);
            for (int k = 0; k < r.plan.horizon(); ++k) u.row(k) = r.plan.input(k).transpose();
            return u;
          },
          "(N, 4) jerk inputs [jx, jy, jz, jt]")
      .def_property_readonly(
          "positions",
          [](const StepResult& r) {
            Points p(r.plan.horizon() + 1, 3);
            for (int k = 0; k <= r.plan.horizon(); ++k) {
              const MpcState& s = r.plan.state(k);
              p.row(k) << s(kAxisX), s(kAxisY), s(kAxisZ);
            }
            return p;
          },
          "(N+1, 3) planned positions (m)")
      .def_property_readonly(
          "reference_times",
          [](const StepResult& r) {
            Eigen::VectorXd t(r.plan.horizon() + 1);
            for (int k = 0; k <= r.plan.horizon(); ++k) t(k) = r.plan.state(k)(kAxisT);
            return t;
          },
          "(N+1,) re-timing t of the stages (reference time, s)")
      .def_property_readonly(
          "progress_rates",
          [](const StepResult& r) {
            Eigen::VectorXd v(r.plan.horizon() + 1);
            for (int k = 0; k <= r.plan.horizon(); ++k) v(k) = r.plan.state(k)(kAxisT + 1);
            return v;
          },
          "(N+1,) vt = dt/dtau of the stages")
      .def_readonly("tubes", &StepResult::tubes,
                    "per stage 1..N the tube slice's vertices, a (k, 3) array (k = 0: no tube)")
      .def_property_readonly(
          "solve", [](const StepResult& r) { return solveInfo(r.report.solver); },
          "the solver's status, iterations, residuals, objective and time")
      .def_property_readonly(
          "report", [](const StepResult& r) { return stepReport(r.report); },
          "the step's report: plan source, failure reason, reference time, tube slack, ...")
      .def_readonly("initialized", &StepResult::initialized,
                    "False when no estimate has been used yet: the plan must not be flown")
      .def(
          "sample",
          [](const StepResult& r, const Times& times) { return samplePlan(r.plan, times); },
          py::arg("times"),
          "The planned motion at flight times (s): dict of (n, 3) arrays position, velocity, "
          "acceleration, jerk, feedforward_acceleration and (n,) reference_time, progress_rate, "
          "progress_acceleration.");
}

void bindController(py::module_& m) {
  py::class_<CmpccController>(
      m, "Controller",
      "The receding-horizon CMPCC controller (C++ cmpcc::CmpccController). Call step() every "
      "settings.mpc.dt with the state estimate and sample the returned Plan at command rate.")
      .def(py::init<const Trajectory&, const Corridor&, const ControllerSettings&>(),
           py::arg("reference"), py::arg("corridor"),
           py::arg_v("settings", ControllerSettings(), "ControllerSettings()"),
           "Copies the reference and the corridor. Raises ValueError on invalid settings or an "
           "empty corridor.")
      .def(
          "step",
          [](CmpccController& controller, double time,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& position,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& velocity,
             double stamp) {
            StateEstimate estimate;
            estimate.position = vector3(position, "position");
            estimate.velocity = vector3(velocity, "velocity");
            estimate.stamp = stamp;
            StepResult result;
            result.plan = controller.step(time, estimate);
            result.report = controller.lastStep();
            result.initialized = controller.initialized();
            result.tubes.reserve(static_cast<std::size_t>(result.plan.horizon()));
            for (int k = 1; k <= result.plan.horizon(); ++k) {
              result.tubes.emplace_back(controller.tube(k).vertices);
            }
            return result;
          },
          py::arg("time"), py::arg("position"), py::arg("velocity"),
          py::arg("stamp") = std::numeric_limits<double>::quiet_NaN(),
          "One step at flight time `time` (s) from the estimate (position, velocity: 3 numbers "
          "each, m and m/s; stamp: when it was measured, NaN unknown). Returns the Plan. Never "
          "raises for a failed solve: the plan falls back and report['source'] says how.")
      .def(
          "observe",
          [](CmpccController& controller, double time,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& position,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& velocity,
             double stamp) {
            StateEstimate sample;
            sample.position = vector3(position, "position");
            sample.velocity = vector3(velocity, "velocity");
            sample.stamp = stamp;
            return controller.observe(time, sample);
          },
          py::arg("time"), py::arg("position"), py::arg("velocity"),
          py::arg("stamp") = std::numeric_limits<double>::quiet_NaN(),
          "With settings.disturbance_observer.odometry_rate: one odometry sample between steps "
          "(arguments as for step). Returns True when it updated the disturbance estimate, "
          "which the current plan's feed-forward then subtracts; False otherwise (the setting "
          "off, no solved plan yet, or a sample not finite, not newer or frozen).")
      .def(
          "sample",
          [](const CmpccController& controller, const Times& times) {
            return samplePlan(controller.plan(), times);
          },
          py::arg("times"), "The current plan at flight times (s); see Plan.sample.")
      .def("reset", &CmpccController::reset,
           "Forget the plan and the disturbance estimate (the next step initialises).")
      .def_property_readonly(
          "statistics",
          [](const CmpccController& controller) {
            const ControllerStatistics& s = controller.statistics();
            py::dict out;
            out["steps"] = s.steps;
            out["failed_solves"] = s.failed_solves;
            out["rejected_estimates"] = s.rejected_estimates;
            out["fallbacks"] = s.fallbacks;
            out["resets"] = s.resets;
            out["stops"] = s.stops;
            out["cold_retries"] = s.cold_retries;
            out["iterations"] = s.iterations;
            return out;
          },
          "counts over the controller's life")
      .def_property_readonly("settings", &CmpccController::settings, "the ControllerSettings");
}

}  // namespace

void throwIfInterrupted() {
  if (PyErr_CheckSignals() != 0) throw py::error_already_set();
}

void bindCore(py::module_& m) {
  // A loader's error names the file, the place and the value; ValueError for `except ValueError`.
  py::register_exception<io::LoadError>(m, "LoadError", PyExc_ValueError).attr("__doc__") =
      "A file could not be loaded: the message names the file, the place in it and the value "
      "(the same text as the cmpcc command prints). A ValueError.";

  py::class_<Trajectory>(m, "Trajectory",
                         "A piecewise polynomial reference p(t) (C++ cmpcc::Trajectory). "
                         "Evaluate at arrays of times: position(times) -> (n, 3).")
      .def_property_readonly("start_time", &Trajectory::startTime, "s")
      .def_property_readonly("end_time", &Trajectory::endTime, "s")
      .def_property_readonly("duration", &Trajectory::duration, "s")
      .def_property_readonly("closed", &Trajectory::isClosed, "a lap (evaluation wraps)")
      .def_property_readonly("breakpoints", &Trajectory::breakpoints,
                             "start time of each segment and the end time (s)")
      .def(
          "position",
          [](const Trajectory& t, const Times& times) {
            return evaluateAt(t, times,
                              [](const Trajectory& r, double s) { return r.position(s); });
          },
          py::arg("times"), "(n, 3) positions (m) at the times (s)")
      .def(
          "velocity",
          [](const Trajectory& t, const Times& times) {
            return evaluateAt(t, times,
                              [](const Trajectory& r, double s) { return r.velocity(s); });
          },
          py::arg("times"), "(n, 3) velocities (m/s)")
      .def(
          "acceleration",
          [](const Trajectory& t, const Times& times) {
            return evaluateAt(t, times,
                              [](const Trajectory& r, double s) { return r.acceleration(s); });
          },
          py::arg("times"), "(n, 3) accelerations (m/s^2)")
      .def(
          "jerk",
          [](const Trajectory& t, const Times& times) {
            return evaluateAt(t, times, [](const Trajectory& r, double s) { return r.jerk(s); });
          },
          py::arg("times"), "(n, 3) jerks (m/s^3)")
      .def("__repr__", [](const Trajectory& t) {
        std::ostringstream out;
        out << "Trajectory(" << (t.isClosed() ? "closed" : "open") << ", " << t.segmentCount()
            << " segments, t in [" << t.startTime() << ", " << t.endTime() << "] s)";
        return out.str();
      });

  py::class_<Corridor>(m, "Corridor",
                       "A chain of convex polyhedra (C++ cmpcc::Corridor). Containment and "
                       "clearance for (n, 3) arrays of points.")
      .def("__len__", &Corridor::size)
      .def(
          "polyhedron",
          [](const Corridor& c, std::size_t index) {
            if (index >= c.size()) throw py::index_error("polyhedron " + std::to_string(index));
            const Polyhedron& p = c.polyhedron(index);
            return py::make_tuple(Eigen::MatrixXd(p.normals()), Eigen::VectorXd(p.offsets()));
          },
          py::arg("index"), "(normals (m, 3), offsets (m,)): n_i . x <= d_i inside")
      .def(
          "contains",
          [](const Corridor& c,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& points,
             double tolerance) {
            const Points p = pointsFrom(points, "points");
            py::array_t<bool> out(p.rows());
            auto view = out.mutable_unchecked<1>();
            for (Eigen::Index i = 0; i < p.rows(); ++i) {
              bool inside = false;
              for (const Polyhedron& polyhedron : c.polyhedra()) {
                if (polyhedron.contains(p.row(i).transpose(), tolerance)) {
                  inside = true;
                  break;
                }
              }
              view(i) = inside;
            }
            return out;
          },
          py::arg("points"), py::arg("tolerance") = 0.0,
          "(n,) bool: each point lies in some polyhedron (within tolerance, m)")
      .def(
          "clearance",
          [](const Corridor& c,
             const py::array_t<double, py::array::c_style | py::array::forcecast>& points) {
            const Points p = pointsFrom(points, "points");
            Eigen::VectorXd out(p.rows());
            for (Eigen::Index i = 0; i < p.rows(); ++i) {
              out(i) = unionClearance(c, p.row(i).transpose()).clearance;
            }
            return out;
          },
          py::arg("points"),
          "(n,) signed distance (m) to the boundary of the union of the polyhedra: > 0 inside")
      .def("__repr__", [](const Corridor& c) {
        return "Corridor(" + std::to_string(c.size()) + " polyhedra)";
      });

  m.def(
      "load_reference",
      [](const std::filesystem::path& path) { return io::loadTrajectory(path.string()); },
      py::arg("path"),
      "A reference trajectory file (cmpcc-trajectory YAML or CSV, as the CLI reads them). "
      "Raises cmpcc.LoadError naming the file, the place and the value.");
  m.def(
      "load_corridor",
      [](const std::filesystem::path& path) { return io::loadCorridor(path.string()); },
      py::arg("path"),
      "A corridor file (cmpcc YAML or the authors' corridor.yaml). Raises cmpcc.LoadError.");

  bindSettings(m);
  m.def(
      "settings_description",
      [] {
        py::list out;
        const ControllerSettings defaults;
        for (const SettingDescription& setting : controllerSettingsDescription()) {
          const std::vector<double> values = settingValue(defaults, setting);
          py::object value;
          switch (setting.kind) {
            case SettingKind::real:
              value = py::float_(values[0]);
              break;
            case SettingKind::integer:
              value = py::int_(static_cast<long long>(values[0]));
              break;
            case SettingKind::flag:
              value = py::bool_(values[0] != 0.0);
              break;
            case SettingKind::vector3:
              value = py::make_tuple(values[0], values[1], values[2]);
              break;
          }
          static const char* const kKinds[] = {"real", "integer", "flag", "vector3"};
          py::dict entry;
          entry["key"] = setting.key;
          entry["kind"] = kKinds[static_cast<int>(setting.kind)];
          entry["unit"] = setting.unit;
          entry["default"] = value;
          entry["rule"] = setting.rule;
          entry["lower"] = setting.lower;
          entry["upper"] = setting.upper;
          entry["lower_open"] = setting.lower_open;
          entry["upper_open"] = setting.upper_open;
          entry["help"] = setting.help;
          entry["option"] = setting.option == nullptr ? py::object(py::none())
                                                      : py::object(py::str(setting.option));
          entry["option_is_switch"] = setting.option_is_switch;
          entry["switch_value"] = setting.switch_value;
          out.append(entry);
        }
        return out;
      },
      "Every controller setting (C++ cmpcc::controllerSettingsDescription(), `cmpcc settings`, "
      "docs/settings.md), in its fixed order: a list of dicts with key (the dotted path, the key "
      "of fly's and montecarlo's settings={key: value}), kind ('real', 'integer', 'flag', "
      "'vector3'), unit, default (of ControllerSettings()), rule (the range as text), lower, "
      "upper, lower_open, upper_open (the range as numbers, infinite where unbounded), help, "
      "option (the name of its own option of `cmpcc fly`, as a keyword of fly and montecarlo "
      "with '_' for '-'; None), option_is_switch (the option takes no value and writes "
      "switch_value, every component of a vector3).");
  bindStepResult(m);
  bindController(m);
}

}  // namespace cmpcc::python

PYBIND11_MODULE(_cmpcc, m) {
  m.doc() = "C++ core of the cmpcc package (use the package `cmpcc`, not this module).";
  cmpcc::python::bindCore(m);
  cmpcc::python::bindRun(m);
}
