#pragma once
/// @file
/// One Monte Carlo run's random disturbances: which quantities are drawn, how a draw is made from
/// a seed and a draw index alone (so any run can be replayed by itself), and how it is applied
/// to a flight's settings.

#include <Eigen/Core>
#include <array>
#include <cstdint>
#include <nlohmann/json.hpp>
#include <optional>
#include <string>

#include "cmpcc/planning/world.hpp"
#include "cmpcc/scenario/monte_carlo_settings.hpp"
#include "cmpcc/sim/flight_run.hpp"
#include "cmpcc/trajectory/trajectory.hpp"

namespace cmpcc::run {

/// The drawn magnitudes, one per scenario::MonteCarloSettings range.
enum class DrawQuantity {
  hit,             ///< impulse, N s
  wind,            ///< constant wind speed, m/s
  gust,            ///< gust intensity, m/s
  position_noise,  ///< odometry position noise std, m
  velocity_noise,  ///< odometry velocity noise std, m/s
  delay,           ///< odometry delay, s
  mass,            ///< mass factor
  drag,            ///< drag factor
  motor,           ///< thrust coefficient factor
  offset,          ///< start offset, m
  obstacle_speed   ///< speed of the crossing ball not in the map, m/s
};
inline constexpr int kDrawQuantityCount = 11;
/// Every quantity in declaration order.
const std::array<DrawQuantity, kDrawQuantityCount>& drawQuantities();

/// Name used by `--sweep` ("hit", "wind", "gust", "position-noise", "velocity-noise", "delay",
/// "mass", "drag", "motor", "offset", "obstacle-speed").
const char* sweepName(DrawQuantity quantity);
/// Key of the quantity in a draw's JSON ("hit_impulse_ns", "wind_speed_mps", ...).
const char* jsonKey(DrawQuantity quantity);
/// Unit for labels ("N s", "m/s", "m", "s", or "" for a factor).
const char* unit(DrawQuantity quantity);
/// Name of the quantity's range in a scenario's `montecarlo:` section and in
/// monteCarloSettingsJson ("hit_impulse", "wind_speed", ...).
const char* rangeName(DrawQuantity quantity);
/// The range of `quantity` in `settings`.
const scenario::DrawRange& rangeOf(const scenario::MonteCarloSettings& settings,
                                   DrawQuantity quantity);
/// The quantity whose sweepName is `name`; std::nullopt for an unknown name.
std::optional<DrawQuantity> quantityFromSweepName(const std::string& name);

/// One quantity held at a value instead of drawn (a sweep step).
struct FixedQuantity {
  DrawQuantity quantity = DrawQuantity::hit;
  double value = 0.0;
};

struct MonteCarloDraw {
  /// Per quantity (indexed by DrawQuantity): applied to the flight at all (its range is on, or
  /// it is the fixed quantity), and its magnitude in the quantity's unit.
  std::array<bool, kDrawQuantityCount> applied{};
  std::array<double, kDrawQuantityCount> magnitude{};
  double hit_time_s = 0.0;
  Eigen::Vector3d hit_direction = Eigen::Vector3d::UnitX();
  Eigen::Vector3d wind_direction = Eigen::Vector3d::UnitX();
  Eigen::Vector3d offset_direction = Eigen::Vector3d::UnitX();
  /// The crossing ball (with obstacle_speed): where and when it crosses (a fraction of the
  /// reference's duration) and its radius (m).
  double obstacle_crossing = 0.0;
  double obstacle_radius_m = 0.0;
  /// Seeds the gust processes and the odometry noise of the run.
  std::uint64_t noise_seed = 0;

  bool isApplied(DrawQuantity q) const { return applied[static_cast<int>(q)]; }
  double value(DrawQuantity q) const { return magnitude[static_cast<int>(q)]; }
};

/// The draw of run `draw_index` of a study seeded `seed`: a function of (seed, draw_index,
/// settings, fixed, nominal_duration_s) alone. Each quantity has its own random stream
/// (sim::deriveSeed of the run's seed and the quantity), so turning one range off or fixing it
/// leaves the others' values unchanged. The hit starts at hit_time x nominal_duration_s.
/// Throws std::invalid_argument on invalid settings or a non-positive nominal duration.
MonteCarloDraw drawRun(std::uint64_t seed, std::uint64_t draw_index,
                       const scenario::MonteCarloSettings& settings,
                       const std::optional<FixedQuantity>& fixed, double nominal_duration_s);

/// How long the flight is meant to last (s): `duration` when set, else the laps of a closed
/// reference or the open reference's duration.
double nominalFlightDuration(const Trajectory& reference, const sim::FlightSettings& settings);

/// Adds the draw to `settings` (on top of the scenario's disturbances unless
/// settings.keep_scenario_disturbances is false): the hit as an impulse, the wind, a gust
/// process, the odometry noise and delay (their seeds from noise_seed), the mismatch factors
/// (multiplying the scenario's) and the initial position offset. Quantities not applied leave
/// their settings as they are.
void applyDraw(const MonteCarloDraw& draw, const scenario::MonteCarloSettings& settings,
               sim::FlightSettings& flight);

/// Adds the draw's crossing ball, when obstacle_speed is applied, to the obstacles the flight
/// measures collisions against and its range sensor sees (scenario::crossingBall on
/// `reference`, not in the global map: the corridor is unchanged): a new sim::ObstacleField of
/// `world` (the scenario's; none: the ball alone, no floor) with the ball.
void applyObstacleDraw(const MonteCarloDraw& draw, const Trajectory& reference,
                       const std::optional<planning::World>& world, sim::FlightSettings& flight);

/// The draw as runs.jsonl has it: each applied quantity under its jsonKey, the hit's start and
/// direction, the wind's direction, the offset's direction, the crossing ball's crossing and
/// radius, noise_seed (docs/run-output.md).
nlohmann::json drawJson(const MonteCarloDraw& draw);

/// scenario::MonteCarloSettings as JSON (ranges as [min, max] or "off").
nlohmann::json monteCarloSettingsJson(const scenario::MonteCarloSettings& settings);

}  // namespace cmpcc::run
