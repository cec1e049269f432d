#include "cmpcc/run/run_output.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <filesystem>
#include <fstream>
#include <iomanip>
#include <sstream>
#include <stdexcept>

#include <Eigen/Geometry>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/geometry/polyhedron_vertices.hpp"
#include "cmpcc/io/atomic_file.hpp"
#include "cmpcc/io/corridor_file.hpp"
#include "cmpcc/io/output_directory.hpp"
#include "cmpcc/io/trajectory_yaml.hpp"
#include "cmpcc/report/fields_json.hpp"
#include "cmpcc/report/report_writer.hpp"
#include "cmpcc/sim/disturbance_fields.hpp"
#include "cmpcc/sim/metric_description.hpp"

namespace cmpcc::run {

using report::fieldsJson;
namespace {

// The logs' round-trip text of a double (core logNumberText): the same value gives the same
// characters everywhere, and a negative zero is 0.
std::string number(double value) { return logNumberText(value); }

nlohmann::json flatPoints(const std::vector<Eigen::Vector3d>& points) {
  nlohmann::json flat = nlohmann::json::array();
  for (const Eigen::Vector3d& point : points) {
    flat.push_back(point.x());
    flat.push_back(point.y());
    flat.push_back(point.z());
  }
  return flat;
}

nlohmann::json seriesJson(const std::vector<sim::FlightTick>& ticks,
                          const std::vector<sim::PlannerTiming>& timings, double vehicle_mass) {
  nlohmann::json series;
  const char* keys[] = {
      "time",      "x",       "y",         "z",  "qw",    "qx",    "qy",
      "qz",        "vx",      "vy",        "vz", "speed", "ref_t", "tracking_error",
      "clearance", "outside", "iterations"};
  for (const char* key : keys) series[key] = nlohmann::json::array();
  const bool planned = !timings.empty();
  if (planned) {
    series["solve_us"] = nlohmann::json::array();
    series["tube_binding"] = nlohmann::json::array();
  }
  series["push"] = nlohmann::json::array();
  series["push_estimate"] = nlohmann::json::array();
  std::size_t timing = 0;
  for (const sim::FlightTick& tick : ticks) {
    series["time"].push_back(tick.time);
    series["x"].push_back(tick.position.x());
    series["y"].push_back(tick.position.y());
    series["z"].push_back(tick.position.z());
    series["qw"].push_back(tick.attitude.w());
    series["qx"].push_back(tick.attitude.x());
    series["qy"].push_back(tick.attitude.y());
    series["qz"].push_back(tick.attitude.z());
    series["vx"].push_back(tick.velocity.x());
    series["vy"].push_back(tick.velocity.y());
    series["vz"].push_back(tick.velocity.z());
    series["speed"].push_back(tick.velocity.norm());
    series["ref_t"].push_back(tick.reference_time);
    series["tracking_error"].push_back(tick.tracking_error);
    series["clearance"].push_back(tick.clearance);
    series["outside"].push_back(tick.clearance < 0.0 ? 1 : 0);
    series["iterations"].push_back(tick.iterations);
    series["push"].push_back(tick.disturbance_force.norm() / vehicle_mass);
    series["push_estimate"].push_back(tick.disturbance_estimate.norm());
    if (planned) {
      while (timing + 1 < timings.size() && timings[timing + 1].time <= tick.time + 1e-9) {
        ++timing;
      }
      series["solve_us"].push_back(timings[timing].solve_us);
      series["tube_binding"].push_back(tick.binding_tube_stages);
    }
  }
  if (!planned) {
    series.erase("iterations");
    series.erase("push_estimate");
  }
  return series;
}

nlohmann::json vectorJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

nlohmann::json worldJson(const planning::World& world) {
  nlohmann::json out;
  out["bounds"] = {{"min", vectorJson(world.bounds_min)}, {"max", vectorJson(world.bounds_max)}};
  nlohmann::json boxes = nlohmann::json::array();
  for (const planning::OrientedBox& box : world.boxes) {
    const Eigen::Quaterniond q(box.rotation);
    boxes.push_back({{"center", vectorJson(box.center)},
                     {"half_extent", vectorJson(box.half_extent)},
                     {"rotation", {q.w(), q.x(), q.y(), q.z()}}});
  }
  out["boxes"] = boxes;
  nlohmann::json cylinders = nlohmann::json::array();
  for (const planning::Cylinder& cylinder : world.cylinders) {
    cylinders.push_back({{"center", {cylinder.center.x(), cylinder.center.y()}},
                         {"radius", cylinder.radius},
                         {"z", {cylinder.z_min, cylinder.z_max}}});
  }
  out["cylinders"] = cylinders;
  out["points"] = flatPoints(world.points);
  // Only a world with unmapped obstacles has the key: the data of other worlds is unchanged.
  if (!world.unmapped.empty()) {
    nlohmann::json unmapped = nlohmann::json::array();
    for (const planning::UnmappedObstacle& obstacle : world.unmapped) {
      nlohmann::json entry;
      switch (obstacle.shape) {
        case planning::UnmappedObstacle::Shape::box: {
          const Eigen::Quaterniond q(obstacle.box.rotation);
          entry = {{"shape", "box"},
                   {"center", vectorJson(obstacle.box.center)},
                   {"half_extent", vectorJson(obstacle.box.half_extent)},
                   {"rotation", {q.w(), q.x(), q.y(), q.z()}}};
          break;
        }
        case planning::UnmappedObstacle::Shape::cylinder: {
          const planning::Cylinder& c = obstacle.cylinder;
          entry = {{"shape", "cylinder"},
                   {"center", {c.center.x(), c.center.y()}},
                   {"radius", c.radius},
                   {"z", {c.z_min, c.z_max}}};
          break;
        }
        case planning::UnmappedObstacle::Shape::sphere:
          entry = {{"shape", "sphere"},
                   {"center", vectorJson(obstacle.sphere.center)},
                   {"radius", obstacle.sphere.radius}};
          break;
      }
      const planning::ObstacleMotion& motion = obstacle.motion;
      nlohmann::json moving = {{"kind", "fixed"}};
      if (motion.kind == planning::ObstacleMotion::Kind::constant_velocity) {
        moving = {{"kind", "constant_velocity"}, {"velocity", vectorJson(motion.velocity)}};
      } else if (motion.kind == planning::ObstacleMotion::Kind::waypoints) {
        moving = {{"kind", "waypoints"},
                  {"times", motion.times},
                  {"offsets", flatPoints(motion.offsets)}};
      }
      entry["motion"] = moving;
      unmapped.push_back(entry);
    }
    out["unmapped"] = unmapped;
  }
  return out;
}

nlohmann::json taughtPathJson(const planning::TaughtPath& path) {
  return {{"waypoints", flatPoints(path.waypoints)}, {"closed", path.closed}};
}

const std::vector<FlightLogColumn>& flightLogColumns() {
  using Tick = sim::FlightTick;
  static const std::vector<FlightLogColumn> columns = {
      {"time", [](const Tick& t) { return t.time; }, false},
      {"x", [](const Tick& t) { return t.position.x(); }, false},
      {"y", [](const Tick& t) { return t.position.y(); }, false},
      {"z", [](const Tick& t) { return t.position.z(); }, false},
      {"vx", [](const Tick& t) { return t.velocity.x(); }, false},
      {"vy", [](const Tick& t) { return t.velocity.y(); }, false},
      {"vz", [](const Tick& t) { return t.velocity.z(); }, false},
      {"qw", [](const Tick& t) { return t.attitude.w(); }, false},
      {"qx", [](const Tick& t) { return t.attitude.x(); }, false},
      {"qy", [](const Tick& t) { return t.attitude.y(); }, false},
      {"qz", [](const Tick& t) { return t.attitude.z(); }, false},
      {"cmd_x", [](const Tick& t) { return t.command_position.x(); }, false},
      {"cmd_y", [](const Tick& t) { return t.command_position.y(); }, false},
      {"cmd_z", [](const Tick& t) { return t.command_position.z(); }, false},
      {"cmd_vx", [](const Tick& t) { return t.command_velocity.x(); }, false},
      {"cmd_vy", [](const Tick& t) { return t.command_velocity.y(); }, false},
      {"cmd_vz", [](const Tick& t) { return t.command_velocity.z(); }, false},
      {"cmd_ax", [](const Tick& t) { return t.command_acceleration.x(); }, false},
      {"cmd_ay", [](const Tick& t) { return t.command_acceleration.y(); }, false},
      {"cmd_az", [](const Tick& t) { return t.command_acceleration.z(); }, false},
      {"reference_t", [](const Tick& t) { return t.reference_time; }, false},
      {"progress_rate", [](const Tick& t) { return t.progress_rate; }, false},
      {"closest_t", [](const Tick& t) { return t.closest_time; }, false},
      {"tracking_error", [](const Tick& t) { return t.tracking_error; }, false},
      {"clearance", [](const Tick& t) { return t.clearance; }, false},
      {"polyhedron", [](const Tick& t) { return static_cast<double>(t.polyhedron); }, true},
      {"solve_status", [](const Tick& t) { return static_cast<double>(t.solve_status); }, true},
      {"plan_source", [](const Tick& t) { return static_cast<double>(t.plan_source); }, true},
      {"iterations", [](const Tick& t) { return static_cast<double>(t.iterations); }, true},
      {"tube_slack", [](const Tick& t) { return t.tube_slack; }, false},
      {"binding_tube_stages",
       [](const Tick& t) { return static_cast<double>(t.binding_tube_stages); }, true},
      {"disturbance_fx", [](const Tick& t) { return t.disturbance_force.x(); }, false},
      {"disturbance_fy", [](const Tick& t) { return t.disturbance_force.y(); }, false},
      {"disturbance_fz", [](const Tick& t) { return t.disturbance_force.z(); }, false},
      {"wind_x", [](const Tick& t) { return t.wind.x(); }, false},
      {"wind_y", [](const Tick& t) { return t.wind.y(); }, false},
      {"wind_z", [](const Tick& t) { return t.wind.z(); }, false},
      {"disturbance_estimate_x", [](const Tick& t) { return t.disturbance_estimate.x(); }, false},
      {"disturbance_estimate_y", [](const Tick& t) { return t.disturbance_estimate.y(); }, false},
      {"disturbance_estimate_z", [](const Tick& t) { return t.disturbance_estimate.z(); }, false},
      {"failure", [](const Tick& t) { return static_cast<double>(t.failure); }, true},
      {"obstacle_distance", [](const Tick& t) { return t.obstacle_distance; }, false},
  };
  return columns;
}

void writeFlightLog(std::ostream& out, const sim::FlightLog& log) {
  const std::vector<FlightLogColumn>& columns = flightLogColumns();
  std::string header;
  for (const FlightLogColumn& column : columns) {
    header += (header.empty() ? "" : ",") + std::string(column.name);
  }
  // A local-corridor flight says why it slowed or stopped; the other logs keep their columns.
  if (log.local_corridor) header += ",local_status,local_cause";
  out << header << '\n';
  std::string row;
  for (const sim::FlightTick& tick : log.ticks) {
    row.clear();
    for (std::size_t c = 0; c < columns.size(); ++c) {
      if (c > 0) row += ',';
      const double value = columns[c].value(tick);
      row += columns[c].integer ? std::to_string(static_cast<long long>(value)) : number(value);
    }
    if (log.local_corridor) {
      row += ',' + std::to_string(tick.local_status) + ',' + std::to_string(tick.local_cause);
    }
    out << row << '\n';
  }
}

void writeTimingLog(std::ostream& out, const sim::FlightLog& log) {
  out << "time,solve_us,step_us,iterations,step_cpu_us\n";
  for (const sim::PlannerTiming& timing : log.timings) {
    out << number(timing.time) << ',' << number(timing.solve_us) << ',' << number(timing.step_us)
        << ',' << timing.iterations << ',' << number(timing.step_cpu_us) << '\n';
  }
}

nlohmann::json metricsToJson(const sim::FlightMetrics& m) {
  nlohmann::json json = nlohmann::json::object();
  for (const sim::MetricDescription& metric : sim::flightMetricDescription()) {
    const bool has = sim::hasMetric(metric, m);
    // A figure that needs obstacles keeps its key (null) in a flight without them.
    if (!has && !metric.needs_obstacles) continue;
    std::string pointer = "/" + metric.key;
    std::replace(pointer.begin(), pointer.end(), '.', '/');
    nlohmann::json& slot = json[nlohmann::json::json_pointer(pointer)];
    if (!has) {
      slot = nullptr;
      continue;
    }
    const double value = metric.value(m);
    switch (metric.kind) {
      case sim::MetricKind::flag:
        slot = value != 0.0;
        break;
      case sim::MetricKind::count:
        slot = static_cast<long>(value);
        break;
      case sim::MetricKind::real:
        slot = value;
        break;
    }
  }
  return json;
}

nlohmann::json metricDescriptionJson() {
  nlohmann::json out = nlohmann::json::array();
  for (const sim::MetricDescription& metric : sim::flightMetricDescription()) {
    nlohmann::json controllers = nlohmann::json::array();
    for (const sim::ControllerKind kind :
         {sim::ControllerKind::cmpcc, sim::ControllerKind::tracking}) {
      if (sim::controllerHasMetric(metric, kind)) controllers.push_back(sim::toString(kind));
    }
    out.push_back({{"key", metric.key},
                   {"label", metric.label},
                   {"unit", metric.unit},
                   {"group", sim::toString(metric.group)},
                   {"controllers", controllers},
                   {"kind", sim::toString(metric.kind)},
                   {"decimals", metric.decimals}});
  }
  return out;
}

nlohmann::json reportData(const scenario::Scenario& scenario, const RunResult& result) {
  nlohmann::json data;
  data["format"] = "cmpcc-report-data";
  data["version"] = 2;
  data["title"] = scenario.name + (scenario.description.empty() ? "" : ": " + scenario.description);

  const Trajectory& reference = scenario.reference;
  nlohmann::json ref{{"t", nlohmann::json::array()},
                     {"x", nlohmann::json::array()},
                     {"y", nlohmann::json::array()},
                     {"z", nlohmann::json::array()}};
  const int samples = 1000;
  for (int i = 0; i <= samples; ++i) {
    const double t = reference.startTime() + reference.duration() * i / samples;
    const Eigen::Vector3d p = reference.position(t);
    ref["t"].push_back(t);
    ref["x"].push_back(p.x());
    ref["y"].push_back(p.y());
    ref["z"].push_back(p.z());
  }
  data["reference"] = ref;

  nlohmann::json corridor = nlohmann::json::array();
  for (const Polyhedron& polyhedron : scenario.corridor.polyhedra()) {
    nlohmann::json faces = nlohmann::json::array();
    for (const FacePolygon& face : polyhedronFacePolygons(polyhedron)) {
      faces.push_back(flatPoints(face.vertices));
    }
    corridor.push_back(faces);
  }
  data["corridor"] = corridor;
  if (scenario.world || result.obstacles) {
    // The obstacles as flown: a study run's drawn ball is not in the scenario's world.
    planning::World shown = scenario.world ? *scenario.world : result.obstacles->world();
    if (result.obstacles) shown.unmapped = result.obstacles->world().unmapped;
    data["world"] = worldJson(shown);
  }
  if (scenario.path) data["taught_path"] = taughtPathJson(*scenario.path);

  nlohmann::json disturbances = nlohmann::json::object();
  const sim::DisturbanceSpec& spec = scenario.disturbances;
  // Spelt as the scenario file spells them (the tables of disturbance_fields.hpp), each hit with
  // the point where it landed.
  for (const sim::ImpulseDisturbance& impulse : spec.impulses) {
    // Where the hit landed: the CMPCC vehicle's position at the hit's start.
    Eigen::Vector3d point = reference.position(reference.normalizeTime(impulse.start_time));
    for (const FlownController& flight : result.flights) {
      if (flight.log.controller != sim::ControllerKind::cmpcc) continue;
      for (const sim::FlightTick& tick : flight.log.ticks) {
        if (tick.time >= impulse.start_time) {
          point = tick.position;
          break;
        }
      }
    }
    nlohmann::json entry = fieldsJson(sim::impulseFields(), impulse);
    entry["point"] = {point.x(), point.y(), point.z()};
    disturbances["impulses"].push_back(entry);
  }
  for (const sim::FanDisturbance& fan : spec.fans) {
    nlohmann::json entry = fieldsJson(sim::fanFields(), fan);
    if (fan.region.shape == sim::RegionShape::box) {
      entry["box"] = fieldsJson(sim::boxRegionFields(), fan.region);
    } else {
      entry["cylinder"] = fieldsJson(sim::cylinderRegionFields(), fan.region);
    }
    disturbances["fans"].push_back(entry);
  }
  if (spec.constant_wind.norm() > 0.0)
    disturbances.update(fieldsJson(sim::disturbanceSpecFields(), spec));
  for (const sim::GustDisturbance& gust : spec.gusts) {
    disturbances["gusts"].push_back(fieldsJson(sim::gustFields(), gust));
  }
  if (spec.mismatch.mass_factor != 1.0 || spec.mismatch.drag_factor != 1.0 ||
      spec.mismatch.motor_factor != 1.0) {
    disturbances["mismatch"] = fieldsJson(sim::mismatchFields(), spec.mismatch);
  }
  data["disturbances"] = disturbances;

  nlohmann::json controllers = nlohmann::json::object();
  for (const FlownController& flight : result.flights) {
    const bool is_cmpcc = flight.log.controller == sim::ControllerKind::cmpcc;
    nlohmann::json entry;
    entry["label"] = is_cmpcc ? "CMPCC" : "Tracking baseline";
    entry["series"] = seriesJson(flight.log.ticks, flight.log.timings, flight.log.vehicle_mass);
    if (is_cmpcc) {
      nlohmann::json plans{{"time", nlohmann::json::array()},
                           {"horizon", nlohmann::json::array()},
                           {"tubes", nlohmann::json::array()}};
      for (const sim::PlanSnapshot& plan : flight.log.plans) {
        plans["time"].push_back(plan.time);
        plans["horizon"].push_back(flatPoints(plan.positions));
        nlohmann::json tubes = nlohmann::json::array();
        for (const std::vector<Eigen::Vector3d>& polygon : plan.tube_polygons) {
          tubes.push_back(flatPoints(polygon));
        }
        plans["tubes"].push_back(tubes);
      }
      entry["plans"] = plans;
    }
    controllers[sim::toString(flight.log.controller)] = entry;
  }
  data["controllers"] = controllers;
  // The report's metrics table is built from the description, not from the summary's keys.
  data["metrics"] = metricDescriptionJson();

  if (!result.undisturbed_cmpcc.empty()) {
    nlohmann::json undisturbed{{"time", nlohmann::json::array()},
                               {"ref_t", nlohmann::json::array()}};
    for (const sim::FlightTick& tick : result.undisturbed_cmpcc) {
      undisturbed["time"].push_back(tick.time);
      undisturbed["ref_t"].push_back(tick.reference_time);
    }
    data["undisturbed"] = undisturbed;
  }
  return data;
}

nlohmann::json runSummary(const RunResult& result) {
  nlohmann::json summary = nlohmann::json::object();
  for (const FlownController& flight : result.flights) {
    summary[sim::toString(flight.log.controller)] = metricsToJson(flight.metrics);
  }
  return summary;
}

namespace {

void writeRunFiles(const std::filesystem::path& root, const scenario::Scenario& scenario,
                   const RunResult& result) {
  for (const FlownController& flight : result.flights) {
    const std::string name = sim::toString(flight.log.controller);
    std::ostringstream log;
    writeFlightLog(log, flight.log);
    io::writeFileAtomically(root / ("log_" + name + ".csv"), log.str());
    if (!flight.log.timings.empty()) {
      std::ostringstream timing;
      writeTimingLog(timing, flight.log);
      io::writeFileAtomically(root / ("timing_" + name + ".csv"), timing.str());
    }
  }
  io::writeFileAtomically(root / "summary.json", runSummary(result).dump(2) + "\n");
  io::writeFileAtomically(root / "report_data.json", reportData(scenario, result).dump() + "\n");
}

}  // namespace

std::string writeRunDirectory(const std::string& directory, const scenario::Scenario& scenario,
                              const RunResult& result, const ExtraRunFiles& extra) {
  std::string report;
  io::writeDirectory(directory, [&](const std::filesystem::path& root) {
    writeRunFiles(root, scenario, result);
    report = report::writeReport(root.string());
    if (extra) extra(root);
  });
  return (std::filesystem::path(directory) / std::filesystem::path(report).filename()).string();
}

std::string timeProfileCsv(const planning::TimeProfile& profile) {
  std::ostringstream out;
  out << "time_s,parameter_s,rate,d2s_dt2\n";
  for (std::size_t k = 0; k < profile.time.size(); ++k) {
    out << fullPrecisionNumberText(profile.time[k]) << ','
        << fullPrecisionNumberText(profile.parameter[k]) << ','
        << fullPrecisionNumberText(profile.rate[k]) << ','
        << fullPrecisionNumberText(k < profile.acceleration.size() ? profile.acceleration[k] : 0.0)
        << '\n';
  }
  return out.str();
}

nlohmann::json planSummary(const scenario::Scenario& scenario, double planning_time_s) {
  const Trajectory& reference = scenario.reference;
  // Sampled every millisecond, as the planner's own checks are.
  const double step = 1e-3;
  const int samples = std::max(1, static_cast<int>(std::ceil(reference.duration() / step)));
  double length = 0.0;
  double max_speed = 0.0;
  double max_acceleration = 0.0;
  Eigen::Vector3d previous = reference.position(reference.startTime());
  for (int i = 0; i <= samples; ++i) {
    const double t = reference.startTime() + reference.duration() * i / samples;
    const Eigen::Vector3d p = reference.position(t);
    length += (p - previous).norm();
    previous = p;
    max_speed = std::max(max_speed, reference.velocity(t).norm());
    max_acceleration = std::max(max_acceleration, reference.acceleration(t).norm());
  }
  nlohmann::json plan;
  plan["polyhedra"] = scenario.corridor.size();
  if (scenario.path) {
    plan["waypoints"] = scenario.path->waypoints.size();
    plan["closed"] = scenario.path->closed;
  }
  plan["reference_duration_s"] = reference.duration();
  plan["reference_length_m"] = length;
  plan["max_speed_mps"] = max_speed;
  plan["max_acceleration_mps2"] = max_acceleration;
  if (scenario.planner) {
    plan["vehicle_radius_m"] = scenario.planner->vehicle_radius;
    plan["max_speed_limit_mps"] = scenario.planner->max_speed;
    plan["max_acceleration_limit_mps2"] = scenario.planner->max_acceleration;
  }
  if (scenario.world) {
    plan["boxes"] = scenario.world->boxes.size();
    plan["cylinders"] = scenario.world->cylinders.size();
    plan["points"] = scenario.world->points.size();
  }
  plan["time_profile"] = scenario.time_profile.has_value();
  if (scenario.path_reference) plan["path_duration_s"] = scenario.path_reference->duration();
  plan["planning_time_s"] = planning_time_s;
  return plan;
}

namespace {

void writePlanFiles(const std::filesystem::path& root, const scenario::Scenario& scenario,
                    const nlohmann::json& plan) {
  std::ostringstream corridor;
  io::writeCorridor(corridor, scenario.corridor,
                    "planned for scenario " + scenario.name + " by cmpcc plan");
  io::writeFileAtomically(root / "corridor.yaml", corridor.str());
  std::ostringstream reference;
  io::saveTrajectoryYaml(reference, scenario.reference);
  io::writeFileAtomically(root / "reference.yaml", reference.str());
  if (scenario.path_reference && scenario.time_profile) {
    std::ostringstream path;
    io::saveTrajectoryYaml(path, *scenario.path_reference);
    io::writeFileAtomically(root / "path_reference.yaml", path.str());
    io::writeFileAtomically(root / "time_profile.csv", timeProfileCsv(*scenario.time_profile));
  }
  nlohmann::json data = reportData(scenario, RunResult{});
  data["plan"] = plan;
  io::writeFileAtomically(root / "plan.json", plan.dump(2) + "\n");
  io::writeFileAtomically(root / "summary.json", "{}\n");
  io::writeFileAtomically(root / "report_data.json", data.dump() + "\n");
}

}  // namespace

std::string writePlanDirectory(const std::string& directory, const scenario::Scenario& scenario,
                               const nlohmann::json& plan) {
  std::string report;
  io::writeDirectory(directory, [&](const std::filesystem::path& root) {
    writePlanFiles(root, scenario, plan);
    report = report::writeReport(root.string());
  });
  return (std::filesystem::path(directory) / std::filesystem::path(report).filename()).string();
}

}  // namespace cmpcc::run
