#include "cmpcc/sim/range_sensor.hpp"

#include <cmath>
#include <stdexcept>
#include <string>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/sim/random.hpp"

namespace cmpcc::sim {
namespace {

constexpr double kDegree = 3.14159265358979323846 / 180.0;

}  // namespace

RangeSensor::RangeSensor(const RangeSensorSettings& settings) : settings_(settings) {
  settings_.validate();
  const int columns = rangeSensorColumns(settings_);
  const int rings = rangeSensorRings(settings_);
  rays_.resize(3, static_cast<Eigen::Index>(columns) * rings);
  const bool full = settings_.horizontal_fov >= 360.0 - 1e-9;
  const double first_azimuth = full ? 0.0 : -0.5 * settings_.horizontal_fov;
  Eigen::Index k = 0;
  for (int ring = 0; ring < rings; ++ring) {
    const double elevation =
        (settings_.vertical_min + ring * settings_.vertical_resolution) * kDegree;
    for (int column = 0; column < columns; ++column) {
      const double azimuth = (first_azimuth + column * settings_.horizontal_resolution) * kDegree;
      rays_.col(k++) =
          Eigen::Vector3d(std::cos(elevation) * std::cos(azimuth),
                          std::cos(elevation) * std::sin(azimuth), std::sin(elevation));
    }
  }
}

RangeScan RangeSensor::scan(const ObstacleField& field, double time, long index,
                            const Eigen::Vector3d& position,
                            const Eigen::Quaterniond& attitude) const {
  RangeScan result;
  result.time = time;
  result.available_at = time + settings_.latency;
  result.index = index;
  const Eigen::Matrix3d rotation = attitude.normalized().toRotationMatrix();
  result.origin = position + rotation * settings_.mount_offset;
  ObstacleField::Snapshot solids;
  field.snapshot(time, solids);
  GaussianSampler noise(deriveSeed(settings_.seed, static_cast<std::uint64_t>(index)));
  const bool noisy = settings_.range_noise_std > 0.0;
  result.points.reserve(static_cast<std::size_t>(rays_.cols()));
  for (Eigen::Index k = 0; k < rays_.cols(); ++k) {
    const Eigen::Vector3d direction = rotation * rays_.col(k);
    // One draw per ray, hit or not: a ray's noise does not depend on which rays before it had
    // a return (an obstacle moving into view changes its own rays only).
    const double error = noisy ? settings_.range_noise_std * noise.standard() : 0.0;
    const double hit = castRay(solids, result.origin, direction, settings_.max_range);
    if (!std::isfinite(hit)) continue;
    const double range = hit + error;
    if (range < settings_.min_range || range > settings_.max_range) continue;
    result.points.push_back(result.origin + range * direction);
  }
  return result;
}

void RangeSensor::update(const ObstacleField& field, double time, const Eigen::Vector3d& position,
                         const Eigen::Quaterniond& attitude) {
  while (static_cast<double>(next_index_) / settings_.rate <= time + 1e-12) {
    queue_.push_back(scan(field, static_cast<double>(next_index_) / settings_.rate, next_index_,
                          position, attitude));
    ++next_index_;
  }
}

std::vector<RangeScan> RangeSensor::takeDelivered(double time) {
  std::vector<RangeScan> delivered;
  while (!queue_.empty() && queue_.front().available_at <= time + 1e-12) {
    delivered.push_back(std::move(queue_.front()));
    queue_.pop_front();
  }
  return delivered;
}

}  // namespace cmpcc::sim
