#include "cmpcc/report/report_data.hpp"

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <cstdlib>
#include <initializer_list>
#include <stdexcept>
#include <vector>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/core/setting_fields.hpp"
#include "cmpcc/io/load_error.hpp"
#include "cmpcc/sim/disturbance_fields.hpp"

namespace cmpcc::report {

using nlohmann::json;

void ReportLimits::validate() const {
  if (max_series_samples < 2)
    throw std::invalid_argument("ReportLimits.max_series_samples must be >= 2");
  if (max_reference_samples < 2)
    throw std::invalid_argument("ReportLimits.max_reference_samples must be >= 2");
  if (max_plan_numbers == 0)
    throw std::invalid_argument("ReportLimits.max_plan_numbers must be > 0");
  if (max_world_points == 0)
    throw std::invalid_argument("ReportLimits.max_world_points must be > 0");
  if (significant_digits < 1 || significant_digits > 17) {
    throw std::invalid_argument("ReportLimits.significant_digits must be in 1..17 (value: " +
                                std::to_string(significant_digits) + ")");
  }
}

namespace {

// Field names of a controller's series (docs/report.md). Groups are all-or-none.
const char* const kRequiredSeries[] = {"time",           "x",         "y",      "z",
                                       "tracking_error", "clearance", "outside"};
const std::vector<std::vector<const char*>> kOptionalSeriesGroups = {
    {"qw", "qx", "qy", "qz"}, {"vx", "vy", "vz"}, {"speed"},        {"ref_t"}, {"solve_us"},
    {"iterations"},           {"push"},           {"push_estimate"}};

std::string groupName(const std::vector<const char*>& group) {
  std::string name;
  for (const char* key : group) name += std::string(name.empty() ? "" : ", ") + key;
  return name;
}

std::string shortDump(const json& value) {
  std::string text = value.dump();
  if (text.size() > 60) text = text.substr(0, 57) + "...";
  return text;
}

std::string index(const std::string& path, std::size_t i) {
  return path + "[" + std::to_string(i) + "]";
}
std::string dot(const std::string& path, const std::string& key) {
  return path.empty() ? key : path + "." + key;
}

// Throws LoadError for one file; every check names the field path it looked at.
class Checker {
 public:
  explicit Checker(std::string file) : file_(std::move(file)) {}

  [[noreturn]] void fail(const std::string& path, const std::string& message,
                         const json* value = nullptr) const {
    throw io::LoadError(file_, path, message, value ? shortDump(*value) : std::string());
  }

  const json& object(const json& value, const std::string& path) const {
    if (!value.is_object()) fail(path, "expected an object", &value);
    return value;
  }
  const json& member(const json& parent, const std::string& path, const std::string& key) const {
    const auto it = parent.find(key);
    if (it == parent.end()) fail(dot(path, key), "missing field");
    return *it;
  }
  const json* optional(const json& parent, const std::string& key) const {
    const auto it = parent.find(key);
    return it == parent.end() ? nullptr : &*it;
  }
  double number(const json& value, const std::string& path) const {
    if (!value.is_number()) fail(path, "expected a number", &value);
    return value.get<double>();
  }
  void string(const json& value, const std::string& path) const {
    if (!value.is_string()) fail(path, "expected a string", &value);
  }
  // An array of numbers with at least `min_size` elements; returns its size.
  std::size_t numbers(const json& value, const std::string& path, std::size_t min_size = 0) const {
    if (!value.is_array()) fail(path, "expected an array of numbers", &value);
    for (std::size_t i = 0; i < value.size(); ++i) number(value[i], index(path, i));
    if (value.size() < min_size) {
      fail(path, "expected at least " + std::to_string(min_size) + " numbers, got " +
                     std::to_string(value.size()));
    }
    return value.size();
  }
  void vec3(const json& value, const std::string& path) const {
    if (!value.is_array() || value.size() != 3) fail(path, "expected [x, y, z]", &value);
    numbers(value, path);
  }
  // Flat vertex list x0, y0, z0, x1, ... of at least `min_vertices` vertices.
  void vertices(const json& value, const std::string& path, std::size_t min_vertices) const {
    const std::size_t n = numbers(value, path);
    if (n % 3 != 0 || n < 3 * min_vertices) {
      fail(path, "expected a flat list of at least " + std::to_string(min_vertices) +
                     " vertices (3 numbers each), got " + std::to_string(n) + " numbers");
    }
  }
  void nonDecreasing(const json& values, const std::string& path) const {
    for (std::size_t i = 1; i < values.size(); ++i) {
      if (values[i].get<double>() < values[i - 1].get<double>())
        fail(index(path, i), "times must not decrease", &values[i]);
    }
  }
  void sameLength(const json& values, const std::string& path, std::size_t n,
                  const std::string& reference) const {
    if (values.size() != n) {
      fail(path, "has " + std::to_string(values.size()) + " entries but " + reference + " has " +
                     std::to_string(n));
    }
  }

 private:
  std::string file_;
};

void checkSeries(const Checker& c, const json& series, const std::string& path) {
  c.object(series, path);
  const std::size_t n = c.numbers(c.member(series, path, "time"), dot(path, "time"), 1);
  c.nonDecreasing(series["time"], dot(path, "time"));
  for (const char* key : kRequiredSeries) {
    const std::string field = dot(path, key);
    c.numbers(c.member(series, path, key), field);
    c.sameLength(series[key], field, n, dot(path, "time"));
  }
  for (const auto& group : kOptionalSeriesGroups) {
    const bool any =
        std::any_of(group.begin(), group.end(), [&](const char* k) { return series.contains(k); });
    if (!any) continue;
    for (const char* key : group) {
      if (!series.contains(key)) {
        c.fail(dot(path, key), "missing field (" + groupName(group) + " come all or none)");
      }
    }
  }
  const json& outside = series["outside"];
  for (std::size_t i = 0; i < n; ++i) {
    const double flag = outside[i].get<double>();
    if (flag != 0.0 && flag != 1.0)
      c.fail(index(dot(path, "outside"), i), "expected 0 or 1", &outside[i]);
  }
  // Every array, optional or extra, is decimated with the series, so each must be samples too.
  for (const auto& [key, value] : series.items()) {
    c.numbers(value, dot(path, key));
    c.sameLength(value, dot(path, key), n, dot(path, "time"));
  }
}

void checkPlans(const Checker& c, const json& plans, const std::string& path) {
  c.object(plans, path);
  const std::size_t p = c.numbers(c.member(plans, path, "time"), dot(path, "time"));
  c.nonDecreasing(plans["time"], dot(path, "time"));
  const json& horizon = c.member(plans, path, "horizon");
  const json& tubes = c.member(plans, path, "tubes");
  if (!horizon.is_array()) c.fail(dot(path, "horizon"), "expected an array of plans", &horizon);
  if (!tubes.is_array()) c.fail(dot(path, "tubes"), "expected an array of plans", &tubes);
  c.sameLength(horizon, dot(path, "horizon"), p, dot(path, "time"));
  c.sameLength(tubes, dot(path, "tubes"), p, dot(path, "time"));
  for (std::size_t i = 0; i < p; ++i) {
    c.vertices(horizon[i], index(dot(path, "horizon"), i), 1);
    const std::string stages = index(dot(path, "tubes"), i);
    if (!tubes[i].is_array()) c.fail(stages, "expected an array of stage polygons", &tubes[i]);
    // A stage without a tube (a local corridor's step before its first cloud, or a stop) has
    // an empty polygon, as PlanSnapshot keeps it.
    for (std::size_t k = 0; k < tubes[i].size(); ++k) {
      const bool empty = tubes[i][k].is_array() && tubes[i][k].empty();
      if (!empty) c.vertices(tubes[i][k], index(stages, k), 3);
    }
  }
}

// The entry `value` at `path` spelt by the table `fields` (disturbance_fields.hpp): each field
// of the right type and in its range, the required ones present, no key outside the table and
// `other_keys`.
template <class Spec>
void checkFields(const Checker& c, const json& value, const std::string& path,
                 const SettingFields<Spec>& fields,
                 std::initializer_list<const char*> other_keys = {}) {
  c.object(value, path);
  for (const auto& item : value.items()) {
    // A named copy: C++17 lambdas cannot capture a structured binding.
    const std::string key = item.key();
    bool known = std::find_if(fields.begin(), fields.end(), [&key](const SettingField<Spec>& f) {
                   return key == f.description.key;
                 }) != fields.end();
    for (const char* other : other_keys) known = known || key == other;
    if (!known) c.fail(dot(path, key), "unknown field", &item.value());
  }
  for (const SettingField<Spec>& field : fields) {
    const SettingDescription& setting = field.description;
    const std::string at = dot(path, setting.key);
    const json* member = c.optional(value, setting.key);
    if (member == nullptr) {
      if (setting.required) c.fail(at, "missing field");
      continue;
    }
    double values[3] = {0.0, 0.0, 0.0};
    const int count = settingValueCount(setting.kind);
    if (setting.kind == SettingKind::flag) {
      if (!member->is_boolean()) c.fail(at, "expected true or false", member);
      values[0] = member->get<bool>() ? 1.0 : 0.0;
    } else if (setting.kind == SettingKind::vector3) {
      c.vec3(*member, at);
      for (int i = 0; i < 3; ++i) values[i] = (*member)[i].get<double>();
    } else {
      values[0] = c.number(*member, at);
    }
    const std::string problem = settingValueProblem("", setting, values, count);
    if (!problem.empty()) c.fail(at, problem.substr(2), member);
  }
}

void checkDisturbances(const Checker& c, const json& d) {
  const std::string path = "disturbances";
  checkFields(c, d, path, sim::disturbanceSpecFields(), {"impulses", "fans", "gusts", "mismatch"});
  // Each entry of the list `key` checked by `check`.
  const auto list = [&](const char* key, const auto& check) {
    const json* entries = c.optional(d, key);
    if (entries == nullptr) return;
    if (!entries->is_array()) c.fail(dot(path, key), "expected an array", entries);
    for (std::size_t i = 0; i < entries->size(); ++i)
      check((*entries)[i], index(dot(path, key), i));
  };
  list("impulses", [&](const json& hit, const std::string& at) {
    checkFields(c, hit, at, sim::impulseFields(), {"point"});
    c.vec3(c.member(hit, at, "point"), dot(at, "point"));
  });
  list("fans", [&](const json& fan, const std::string& at) {
    checkFields(c, fan, at, sim::fanFields(), {"box", "cylinder"});
    const json* box = c.optional(fan, "box");
    const json* cylinder = c.optional(fan, "cylinder");
    if ((box == nullptr) == (cylinder == nullptr)) {
      c.fail(at, "expected one region: \"box\" or \"cylinder\"", &fan);
    }
    if (box != nullptr) {
      checkFields(c, *box, dot(at, "box"), sim::boxRegionFields());
      for (int a = 0; a < 3; ++a) {
        if ((*box)["min"][a].get<double>() > (*box)["max"][a].get<double>()) {
          c.fail(dot(dot(at, "box"), "max"), "must not be below min on any axis", &(*box)["max"]);
        }
      }
    } else {
      checkFields(c, *cylinder, dot(at, "cylinder"), sim::cylinderRegionFields());
      const json& direction = (*cylinder)["direction"];
      if (std::hypot(direction[0].get<double>(), direction[1].get<double>(),
                     direction[2].get<double>()) <= 0.0) {
        c.fail(dot(dot(at, "cylinder"), "direction"), "must not be zero", &direction);
      }
    }
  });
  list("gusts", [&](const json& gust, const std::string& at) {
    checkFields(c, gust, at, sim::gustFields());
  });
  if (const json* mismatch = c.optional(d, "mismatch")) {
    checkFields(c, *mismatch, dot(path, "mismatch"), sim::mismatchFields());
  }
}

void checkWorld(const Checker& c, const json& world) {
  const std::string path = "world";
  c.object(world, path);
  const json& bounds = c.object(c.member(world, path, "bounds"), "world.bounds");
  c.vec3(c.member(bounds, "world.bounds", "min"), "world.bounds.min");
  c.vec3(c.member(bounds, "world.bounds", "max"), "world.bounds.max");
  for (int a = 0; a < 3; ++a) {
    if (!(bounds["min"][a].get<double>() < bounds["max"][a].get<double>()))
      c.fail("world.bounds.max", "must exceed min on every axis", &bounds["max"]);
  }
  if (const json* boxes = c.optional(world, "boxes")) {
    if (!boxes->is_array()) c.fail("world.boxes", "expected an array", boxes);
    for (std::size_t i = 0; i < boxes->size(); ++i) {
      const std::string at = index("world.boxes", i);
      const json& box = c.object((*boxes)[i], at);
      c.vec3(c.member(box, at, "center"), dot(at, "center"));
      c.vec3(c.member(box, at, "half_extent"), dot(at, "half_extent"));
      for (int a = 0; a < 3; ++a) {
        if (!(box["half_extent"][a].get<double>() > 0.0))
          c.fail(dot(at, "half_extent"), "must be positive", &box["half_extent"]);
      }
      if (const json* rotation = c.optional(box, "rotation")) {
        if (!rotation->is_array() || rotation->size() != 4)
          c.fail(dot(at, "rotation"), "expected a quaternion [w, x, y, z]", rotation);
        c.numbers(*rotation, dot(at, "rotation"));
      }
    }
  }
  if (const json* cylinders = c.optional(world, "cylinders")) {
    if (!cylinders->is_array()) c.fail("world.cylinders", "expected an array", cylinders);
    for (std::size_t i = 0; i < cylinders->size(); ++i) {
      const std::string at = index("world.cylinders", i);
      const json& cylinder = c.object((*cylinders)[i], at);
      const json& center = c.member(cylinder, at, "center");
      if (!center.is_array() || center.size() != 2)
        c.fail(dot(at, "center"), "expected [x, y]", &center);
      c.numbers(center, dot(at, "center"));
      if (!(c.number(c.member(cylinder, at, "radius"), dot(at, "radius")) > 0.0))
        c.fail(dot(at, "radius"), "must be positive", &cylinder["radius"]);
      const json& z = c.member(cylinder, at, "z");
      if (!z.is_array() || z.size() != 2) c.fail(dot(at, "z"), "expected [z_min, z_max]", &z);
      c.numbers(z, dot(at, "z"));
      if (!(z[0].get<double>() < z[1].get<double>()))
        c.fail(dot(at, "z"), "z_min must be below z_max", &z);
    }
  }
  if (const json* points = c.optional(world, "points")) c.vertices(*points, "world.points", 0);
  if (const json* total = c.optional(world, "points_total")) {
    if (!total->is_number_integer() || total->get<long long>() < 0)
      c.fail("world.points_total", "expected a non-negative integer", total);
  }
}

// Indices 0, s, 2s, ... and the last; plus every index in `keep`. Sorted, unique.
std::vector<std::size_t> strided(std::size_t n, std::size_t max_count,
                                 std::vector<std::size_t> keep = {}) {
  const std::size_t stride = n <= max_count ? 1 : (n + max_count - 1) / max_count;
  for (std::size_t i = 0; i < n; i += stride) keep.push_back(i);
  if (n > 0) keep.push_back(n - 1);
  std::sort(keep.begin(), keep.end());
  keep.erase(std::unique(keep.begin(), keep.end()), keep.end());
  return keep;
}

json pick(const json& values, const std::vector<std::size_t>& indices) {
  json out = json::array();
  for (const std::size_t i : indices) out.push_back(values[i]);
  return out;
}

std::size_t argExtreme(const json& values, bool largest) {
  std::size_t best = 0;
  for (std::size_t i = 1; i < values.size(); ++i) {
    const double v = values[i].get<double>();
    const double b = values[best].get<double>();
    if (largest ? v > b : v < b) best = i;
  }
  return best;
}

json shrinkSeries(const json& series, std::size_t max_samples) {
  const std::size_t n = series["time"].size();
  if (n <= max_samples) return series;
  // Strided samples alone would hide short corridor exits and the extremes that summary.json
  // reports; keep those samples.
  std::vector<std::size_t> keep;
  const json& outside = series["outside"];
  for (std::size_t i = 1; i < n; ++i) {
    if (outside[i] != outside[i - 1]) {
      keep.push_back(i - 1);
      keep.push_back(i);
    }
  }
  keep.push_back(argExtreme(series["tracking_error"], true));
  keep.push_back(argExtreme(series["clearance"], false));
  if (series.contains("solve_us")) keep.push_back(argExtreme(series["solve_us"], true));
  const std::vector<std::size_t> indices = strided(n, max_samples, keep);
  json out = json::object();
  for (const auto& [key, values] : series.items()) out[key] = pick(values, indices);
  return out;
}

json shrinkPlans(const json& plans, std::size_t max_numbers) {
  const std::size_t p = plans["time"].size();
  std::size_t total = 0;
  for (std::size_t i = 0; i < p; ++i) {
    total += plans["horizon"][i].size();
    for (const json& loop : plans["tubes"][i]) total += loop.size();
  }
  if (total <= max_numbers || p == 0) return plans;
  const std::size_t stride = (total + max_numbers - 1) / max_numbers;
  std::vector<std::size_t> indices;
  for (std::size_t i = 0; i < p; i += stride) indices.push_back(i);
  json out = plans;
  out["time"] = pick(plans["time"], indices);
  out["horizon"] = pick(plans["horizon"], indices);
  out["tubes"] = pick(plans["tubes"], indices);
  return out;
}

double roundSignificant(double value, int digits) {
  // The value read back from its %.*g text: the nearest double with that many digits.
  double rounded = value;
  parseNumber(generalNumberText(value, digits), rounded, {true, true});
  return rounded;
}

void roundAll(json& value, int digits) {
  if (value.is_number_float()) {
    value = roundSignificant(value.get<double>(), digits);
  } else if (value.is_structured()) {
    for (auto& element : value) roundAll(element, digits);
  }
}

}  // namespace

void validateReportData(const json& data, const std::string& file) {
  const Checker c(file);
  c.object(data, "");
  const json& format = c.member(data, "", "format");
  if (format != "cmpcc-report-data") c.fail("format", "expected \"cmpcc-report-data\"", &format);
  const json& version = c.member(data, "", "version");
  if (version != 2) c.fail("version", "unsupported version (this cmpcc reads version 2)", &version);
  if (const json* title = c.optional(data, "title")) c.string(*title, "title");
  // The description of the metrics the page builds its table from (cmpcc's own, written by the
  // run layer): what the JavaScript reads of each entry.
  if (const json* metrics = c.optional(data, "metrics")) {
    if (!metrics->is_array())
      c.fail("metrics", "expected an array of metric descriptions", metrics);
    for (std::size_t i = 0; i < metrics->size(); ++i) {
      const std::string at = index("metrics", i);
      const json& metric = c.object((*metrics)[i], at);
      for (const char* key : {"key", "label", "unit", "group", "kind"})
        c.string(c.member(metric, at, key), dot(at, key));
      const json& controllers = c.member(metric, at, "controllers");
      if (!controllers.is_array())
        c.fail(dot(at, "controllers"), "expected an array", &controllers);
      for (std::size_t k = 0; k < controllers.size(); ++k)
        c.string(controllers[k], index(dot(at, "controllers"), k));
      const json& decimals = c.member(metric, at, "decimals");
      // toFixed takes 0 to 100 digits; a table never needs more than a double's 17.
      if (!decimals.is_number_integer() || decimals.get<long long>() < 0 ||
          decimals.get<long long>() > 17) {
        c.fail(dot(at, "decimals"), "expected an integer in [0, 17]", &decimals);
      }
    }
  }

  const json& reference = c.object(c.member(data, "", "reference"), "reference");
  const std::size_t m = c.numbers(c.member(reference, "reference", "t"), "reference.t", 2);
  c.nonDecreasing(reference["t"], "reference.t");
  for (const char* key : {"x", "y", "z"}) {
    const std::string field = dot("reference", key);
    c.numbers(c.member(reference, "reference", key), field);
    c.sameLength(reference[key], field, m, "reference.t");
  }

  const json& corridor = c.member(data, "", "corridor");
  if (!corridor.is_array()) c.fail("corridor", "expected an array of polyhedra", &corridor);
  for (std::size_t i = 0; i < corridor.size(); ++i) {
    const std::string at = index("corridor", i);
    if (!corridor[i].is_array() || corridor[i].empty())
      c.fail(at, "expected a non-empty array of faces", &corridor[i]);
    for (std::size_t f = 0; f < corridor[i].size(); ++f)
      c.vertices(corridor[i][f], index(at, f), 3);
  }

  if (const json* d = c.optional(data, "disturbances")) checkDisturbances(c, *d);
  if (const json* world = c.optional(data, "world")) checkWorld(c, *world);
  if (const json* taught = c.optional(data, "taught_path")) {
    c.object(*taught, "taught_path");
    c.vertices(c.member(*taught, "taught_path", "waypoints"), "taught_path.waypoints", 2);
    const json& closed = c.member(*taught, "taught_path", "closed");
    if (!closed.is_boolean()) c.fail("taught_path.closed", "expected true or false", &closed);
  }
  if (const json* plan = c.optional(data, "plan")) {
    c.object(*plan, "plan");
    for (const auto& [key, value] : plan->items()) {
      if (value.is_structured()) c.fail(dot("plan", key), "expected a scalar", &value);
    }
  }

  // No controllers: a plan without flights (`cmpcc plan`), which must then say so with `plan`.
  const json& controllers = c.object(c.member(data, "", "controllers"), "controllers");
  if (controllers.empty() && !data.contains("plan")) {
    c.fail("controllers", "expected at least one controller (or a plan: `plan`)");
  }
  for (const auto& [name, controller] : controllers.items()) {
    const std::string at = dot("controllers", name);
    c.object(controller, at);
    if (const json* label = c.optional(controller, "label")) c.string(*label, dot(at, "label"));
    checkSeries(c, c.member(controller, at, "series"), dot(at, "series"));
    if (const json* plans = c.optional(controller, "plans"))
      checkPlans(c, *plans, dot(at, "plans"));
  }

  if (const json* calm = c.optional(data, "undisturbed")) {
    c.object(*calm, "undisturbed");
    const std::size_t n = c.numbers(c.member(*calm, "undisturbed", "time"), "undisturbed.time", 1);
    c.nonDecreasing((*calm)["time"], "undisturbed.time");
    c.numbers(c.member(*calm, "undisturbed", "ref_t"), "undisturbed.ref_t");
    c.sameLength((*calm)["ref_t"], "undisturbed.ref_t", n, "undisturbed.time");
  }
}

void validateSummary(const json& summary, const std::string& file) {
  const Checker c(file);
  c.object(summary, "");
  for (const auto& [name, metrics] : summary.items()) {
    c.object(metrics, name);
    const json& completed = c.member(metrics, name, "completed");
    if (!completed.is_boolean())
      c.fail(dot(name, "completed"), "expected true or false", &completed);
    for (const char* key : {"flight_time_s", "reference_duration_s", "rms_tracking_error_m",
                            "max_tracking_error_m", "min_clearance_m", "time_outside_s"}) {
      c.number(c.member(metrics, name, key), dot(name, key));
    }
    for (const char* key : {"corridor_exits", "fallbacks"}) {
      const json& count = c.member(metrics, name, key);
      if (!count.is_number_integer() || count.get<long long>() < 0) {
        c.fail(dot(name, key), "expected a non-negative integer", &count);
      }
    }
    const std::string solve = dot(name, "solve_us");
    c.object(c.member(metrics, name, "solve_us"), solve);
    for (const char* key : {"median", "p99", "max"})
      c.number(c.member(metrics["solve_us"], solve, key), dot(solve, key));
  }
}

json shrinkReportData(const json& data, const ReportLimits& limits) {
  limits.validate();
  json out = data;
  const json& reference = data["reference"];
  const std::vector<std::size_t> kept =
      strided(reference["t"].size(), limits.max_reference_samples);
  for (const char* key : {"t", "x", "y", "z"}) out["reference"][key] = pick(reference[key], kept);
  for (auto& [name, controller] : out["controllers"].items()) {
    controller["series"] = shrinkSeries(controller["series"], limits.max_series_samples);
    if (controller.contains("plans"))
      controller["plans"] = shrinkPlans(controller["plans"], limits.max_plan_numbers);
  }
  if (data.contains("undisturbed")) {
    const json& calm = data["undisturbed"];
    const std::vector<std::size_t> indices =
        strided(calm["time"].size(), limits.max_series_samples);
    out["undisturbed"]["time"] = pick(calm["time"], indices);
    out["undisturbed"]["ref_t"] = pick(calm["ref_t"], indices);
  }
  if (data.contains("world") && data["world"].contains("points")) {
    // Every k-th point: a scan's points come in scan order, so a stride thins it evenly.
    const json& points = data["world"]["points"];
    const std::size_t n = points.size() / 3;
    out["world"]["points_total"] = n;
    if (n > limits.max_world_points) {
      const std::size_t stride = (n + limits.max_world_points - 1) / limits.max_world_points;
      json kept = json::array();
      for (std::size_t i = 0; i < n; i += stride) {
        for (std::size_t k = 0; k < 3; ++k) kept.push_back(points[3 * i + k]);
      }
      out["world"]["points"] = kept;
    }
  }
  roundAll(out, limits.significant_digits);
  return out;
}

}  // namespace cmpcc::report
