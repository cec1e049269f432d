#include "cmpcc/run/monte_carlo_draw.hpp"

#include <algorithm>
#include <cmath>
#include <memory>
#include <stdexcept>
#include <string>

#include "cmpcc/scenario/builtin_scenarios.hpp"
#include "cmpcc/sim/random.hpp"

namespace cmpcc::run {
namespace {

struct QuantityInfo {
  const char* sweep_name;
  const char* json_key;
  const char* unit;
  const char* range_name;
  bool factor;  // neutral value 1 (else 0)
};

const QuantityInfo& info(DrawQuantity quantity) {
  static const std::array<QuantityInfo, kDrawQuantityCount> table = {{
      {"hit", "hit_impulse_ns", "N s", "hit_impulse", false},
      {"wind", "wind_speed_mps", "m/s", "wind_speed", false},
      {"gust", "gust_intensity_mps", "m/s", "gust_intensity", false},
      {"position-noise", "position_noise_m", "m", "position_noise", false},
      {"velocity-noise", "velocity_noise_mps", "m/s", "velocity_noise", false},
      {"delay", "odometry_delay_s", "s", "odometry_delay", false},
      {"mass", "mass_factor", "", "mass_factor", true},
      {"drag", "drag_factor", "", "drag_factor", true},
      {"motor", "motor_factor", "", "motor_factor", true},
      {"offset", "start_offset_m", "m", "start_offset", false},
      {"obstacle-speed", "obstacle_speed_mps", "m/s", "obstacle_speed", false},
  }};
  return table[static_cast<std::size_t>(quantity)];
}

// Streams of a run's seed beyond the quantities' own (0 .. kDrawQuantityCount - 1).
constexpr std::uint64_t kHitTimeStream = 100;
constexpr std::uint64_t kNoiseSeedStream = 101;
constexpr std::uint64_t kOdometrySeedStream = 1;
constexpr std::uint64_t kObstacleCrossingStream = 102;
constexpr std::uint64_t kObstacleRadiusStream = 103;

double uniformIn(sim::GaussianSampler& sampler, double min, double max) {
  return min + (max - min) * sampler.uniform();
}

Eigen::Vector3d direction(sim::GaussianSampler& sampler,
                          scenario::DirectionDistribution distribution) {
  constexpr double kTwoPi = 6.283185307179586476925;
  if (distribution == scenario::DirectionDistribution::horizontal) {
    const double angle = kTwoPi * sampler.uniform();
    return {std::cos(angle), std::sin(angle), 0.0};
  }
  // Archimedes: z uniform on [-1, 1] and an independent uniform azimuth are uniform on the sphere.
  const double z = 2.0 * sampler.uniform() - 1.0;
  const double angle = kTwoPi * sampler.uniform();
  const double radius = std::sqrt(std::max(0.0, 1.0 - z * z));
  return {radius * std::cos(angle), radius * std::sin(angle), z};
}

nlohmann::json rangeJson(const scenario::DrawRange& range) {
  if (!range.enabled) return "off";
  return {range.min, range.max};
}

nlohmann::json vectorJson(const Eigen::Vector3d& v) { return {v.x(), v.y(), v.z()}; }

}  // namespace

const std::array<DrawQuantity, kDrawQuantityCount>& drawQuantities() {
  static const std::array<DrawQuantity, kDrawQuantityCount> all = {DrawQuantity::hit,
                                                                   DrawQuantity::wind,
                                                                   DrawQuantity::gust,
                                                                   DrawQuantity::position_noise,
                                                                   DrawQuantity::velocity_noise,
                                                                   DrawQuantity::delay,
                                                                   DrawQuantity::mass,
                                                                   DrawQuantity::drag,
                                                                   DrawQuantity::motor,
                                                                   DrawQuantity::offset,
                                                                   DrawQuantity::obstacle_speed};
  return all;
}

const char* sweepName(DrawQuantity quantity) { return info(quantity).sweep_name; }
const char* jsonKey(DrawQuantity quantity) { return info(quantity).json_key; }
const char* unit(DrawQuantity quantity) { return info(quantity).unit; }
const char* rangeName(DrawQuantity quantity) { return info(quantity).range_name; }

const scenario::DrawRange& rangeOf(const scenario::MonteCarloSettings& settings,
                                   DrawQuantity quantity) {
  switch (quantity) {
    case DrawQuantity::hit:
      return settings.hit_impulse;
    case DrawQuantity::wind:
      return settings.wind_speed;
    case DrawQuantity::gust:
      return settings.gust_intensity;
    case DrawQuantity::position_noise:
      return settings.position_noise;
    case DrawQuantity::velocity_noise:
      return settings.velocity_noise;
    case DrawQuantity::delay:
      return settings.odometry_delay;
    case DrawQuantity::mass:
      return settings.mass_factor;
    case DrawQuantity::drag:
      return settings.drag_factor;
    case DrawQuantity::motor:
      return settings.motor_factor;
    case DrawQuantity::obstacle_speed:
      return settings.obstacle_speed;
    case DrawQuantity::offset:
      break;
  }
  return settings.start_offset;
}

std::optional<DrawQuantity> quantityFromSweepName(const std::string& name) {
  for (const DrawQuantity quantity : drawQuantities()) {
    if (name == sweepName(quantity)) return quantity;
  }
  return std::nullopt;
}

MonteCarloDraw drawRun(std::uint64_t seed, std::uint64_t draw_index,
                       const scenario::MonteCarloSettings& settings,
                       const std::optional<FixedQuantity>& fixed, double nominal_duration_s) {
  settings.validate();
  if (!std::isfinite(nominal_duration_s) || nominal_duration_s <= 0.0) {
    throw std::invalid_argument("drawRun: nominal flight duration " +
                                std::to_string(nominal_duration_s) + " s must be > 0");
  }
  const std::uint64_t run_seed = sim::deriveSeed(seed, draw_index);
  MonteCarloDraw draw;
  for (const DrawQuantity quantity : drawQuantities()) {
    const int q = static_cast<int>(quantity);
    const scenario::DrawRange& range = rangeOf(settings, quantity);
    sim::GaussianSampler sampler(sim::deriveSeed(run_seed, static_cast<std::uint64_t>(q)));
    // The magnitude is drawn even when fixed or off, so the direction below always comes from
    // the same place in the stream.
    const double drawn = uniformIn(sampler, range.min, range.max);
    draw.magnitude[q] = info(quantity).factor ? 1.0 : 0.0;
    if (fixed && fixed->quantity == quantity) {
      draw.applied[q] = true;
      draw.magnitude[q] = fixed->value;
    } else if (range.enabled) {
      draw.applied[q] = true;
      draw.magnitude[q] = drawn;
    }
    if (quantity == DrawQuantity::hit)
      draw.hit_direction = direction(sampler, settings.hit_direction);
    if (quantity == DrawQuantity::wind) {
      draw.wind_direction = direction(sampler, settings.wind_direction);
    }
    if (quantity == DrawQuantity::offset) {
      draw.offset_direction = direction(sampler, scenario::DirectionDistribution::sphere);
    }
  }
  sim::GaussianSampler hit_time(sim::deriveSeed(run_seed, kHitTimeStream));
  draw.hit_time_s =
      uniformIn(hit_time, settings.hit_time.min, settings.hit_time.max) * nominal_duration_s;
  draw.noise_seed = sim::deriveSeed(run_seed, kNoiseSeedStream);
  sim::GaussianSampler crossing(sim::deriveSeed(run_seed, kObstacleCrossingStream));
  draw.obstacle_crossing =
      uniformIn(crossing, settings.obstacle_crossing.min, settings.obstacle_crossing.max);
  sim::GaussianSampler radius(sim::deriveSeed(run_seed, kObstacleRadiusStream));
  draw.obstacle_radius_m =
      uniformIn(radius, settings.obstacle_radius.min, settings.obstacle_radius.max);
  return draw;
}

double nominalFlightDuration(const Trajectory& reference, const sim::FlightSettings& settings) {
  if (settings.duration > 0.0) return settings.duration;
  return reference.isClosed() ? settings.laps * reference.duration() : reference.duration();
}

void applyDraw(const MonteCarloDraw& draw, const scenario::MonteCarloSettings& settings,
               sim::FlightSettings& flight) {
  sim::DisturbanceSpec& spec = flight.simulator.disturbances;
  if (!settings.keep_scenario_disturbances) spec = sim::DisturbanceSpec{};
  spec.seed = draw.noise_seed;
  if (draw.isApplied(DrawQuantity::hit) && draw.value(DrawQuantity::hit) > 0.0) {
    sim::ImpulseDisturbance hit;
    hit.force = draw.hit_direction * (draw.value(DrawQuantity::hit) / settings.hit_duration);
    hit.start_time = draw.hit_time_s;
    hit.duration = settings.hit_duration;
    spec.impulses.push_back(hit);
  }
  if (draw.isApplied(DrawQuantity::wind)) {
    spec.constant_wind += draw.value(DrawQuantity::wind) * draw.wind_direction;
  }
  if (draw.isApplied(DrawQuantity::gust) && draw.value(DrawQuantity::gust) > 0.0) {
    spec.gusts.push_back({draw.value(DrawQuantity::gust), settings.gust_correlation_time});
  }
  if (draw.isApplied(DrawQuantity::mass))
    spec.mismatch.mass_factor *= draw.value(DrawQuantity::mass);
  if (draw.isApplied(DrawQuantity::drag))
    spec.mismatch.drag_factor *= draw.value(DrawQuantity::drag);
  if (draw.isApplied(DrawQuantity::motor)) {
    spec.mismatch.motor_factor *= draw.value(DrawQuantity::motor);
  }
  sim::OdometrySettings& odometry = flight.simulator.odometry;
  odometry.seed = sim::deriveSeed(draw.noise_seed, kOdometrySeedStream);
  if (draw.isApplied(DrawQuantity::position_noise)) {
    odometry.position_noise_std = draw.value(DrawQuantity::position_noise);
  }
  if (draw.isApplied(DrawQuantity::velocity_noise)) {
    odometry.velocity_noise_std = draw.value(DrawQuantity::velocity_noise);
  }
  if (draw.isApplied(DrawQuantity::delay)) odometry.delay = draw.value(DrawQuantity::delay);
  if (draw.isApplied(DrawQuantity::offset)) {
    flight.initial_position_offset += draw.value(DrawQuantity::offset) * draw.offset_direction;
  }
}

void applyObstacleDraw(const MonteCarloDraw& draw, const Trajectory& reference,
                       const std::optional<planning::World>& world, sim::FlightSettings& flight) {
  if (!draw.isApplied(DrawQuantity::obstacle_speed)) return;
  planning::World with_ball = world ? *world : planning::World{};
  with_ball.unmapped.push_back(scenario::crossingBall(reference, draw.obstacle_crossing,
                                                      draw.value(DrawQuantity::obstacle_speed),
                                                      draw.obstacle_radius_m));
  flight.obstacles = std::make_shared<const sim::ObstacleField>(with_ball, world.has_value());
}

nlohmann::json drawJson(const MonteCarloDraw& draw) {
  nlohmann::json out = nlohmann::json::object();
  for (const DrawQuantity quantity : drawQuantities()) {
    if (draw.isApplied(quantity)) out[jsonKey(quantity)] = draw.value(quantity);
  }
  if (draw.isApplied(DrawQuantity::hit)) {
    out["hit_time_s"] = draw.hit_time_s;
    out["hit_direction"] = vectorJson(draw.hit_direction);
  }
  if (draw.isApplied(DrawQuantity::wind)) out["wind_direction"] = vectorJson(draw.wind_direction);
  if (draw.isApplied(DrawQuantity::offset)) {
    out["start_offset_direction"] = vectorJson(draw.offset_direction);
  }
  if (draw.isApplied(DrawQuantity::obstacle_speed)) {
    out["obstacle_crossing"] = draw.obstacle_crossing;
    out["obstacle_radius_m"] = draw.obstacle_radius_m;
  }
  out["noise_seed"] = draw.noise_seed;
  return out;
}

nlohmann::json monteCarloSettingsJson(const scenario::MonteCarloSettings& settings) {
  nlohmann::json out = nlohmann::json::object();
  out["hit_impulse"] = rangeJson(settings.hit_impulse);
  out["hit_duration"] = settings.hit_duration;
  out["hit_time"] = rangeJson(settings.hit_time);
  out["hit_direction"] = scenario::toString(settings.hit_direction);
  out["wind_speed"] = rangeJson(settings.wind_speed);
  out["wind_direction"] = scenario::toString(settings.wind_direction);
  out["gust_intensity"] = rangeJson(settings.gust_intensity);
  out["gust_correlation_time"] = settings.gust_correlation_time;
  out["position_noise"] = rangeJson(settings.position_noise);
  out["velocity_noise"] = rangeJson(settings.velocity_noise);
  out["odometry_delay"] = rangeJson(settings.odometry_delay);
  out["mass_factor"] = rangeJson(settings.mass_factor);
  out["drag_factor"] = rangeJson(settings.drag_factor);
  out["motor_factor"] = rangeJson(settings.motor_factor);
  out["start_offset"] = rangeJson(settings.start_offset);
  out["obstacle_speed"] = rangeJson(settings.obstacle_speed);
  out["obstacle_crossing"] = rangeJson(settings.obstacle_crossing);
  out["obstacle_radius"] = rangeJson(settings.obstacle_radius);
  out["scenario_disturbances"] = settings.keep_scenario_disturbances;
  return out;
}

}  // namespace cmpcc::run
