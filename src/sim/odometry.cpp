#include "cmpcc/sim/odometry.hpp"

#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>

#include "cmpcc/core/number_text.hpp"

namespace cmpcc::sim {
namespace {

// Absorbs the rounding of accumulated simulation time against the k / rate schedule.
constexpr double kTimeTolerance = 1e-9;

using S = OdometrySettings;

// The upper bounds keep the buffer of pending samples (2 delay * rate + 2 of them) under a few
// hundred thousand; the noises' bounds are far beyond any odometry worth simulating.
constexpr SettingField<S> kFields[] = {
    realSetting<S>("rate", &S::rate, "Hz", openBelowRange(0.0, 1e4),
                   "Samples per second (taken on the simulator's steps at or after each due "
                   "time)."),
    realSetting<S>("delay", &S::delay, "s", closedRange(0.0, 10.0),
                   "A sample stamped t becomes available at t + delay."),
    realSetting<S>("position_noise_std", &S::position_noise_std, "m", closedRange(0.0, 100.0),
                   "Standard deviation of the white Gaussian noise per axis of the position."),
    realSetting<S>("velocity_noise_std", &S::velocity_noise_std, "m/s", closedRange(0.0, 100.0),
                   "Standard deviation of the noise per axis of the velocity."),
    realSetting<S>("attitude_noise_std", &S::attitude_noise_std, "rad", closedRange(0.0, 1.0),
                   "Standard deviation per body axis of a small rotation applied to the "
                   "attitude."),
    realSetting<S>("angular_velocity_noise_std", &S::angular_velocity_noise_std, "rad/s",
                   closedRange(0.0, 100.0),
                   "Standard deviation of the noise per axis of the angular velocity."),
};

}  // namespace

SettingFields<OdometrySettings> odometrySettingFields() {
  return {kFields, sizeof(kFields) / sizeof(kFields[0])};
}

void OdometrySettings::validate() const {
  checkSettingFields(odometrySettingFields(), *this, "OdometrySettings.");
}

Odometry::Odometry(const OdometrySettings& settings, double start_time,
                   const QuadrotorState& initial)
    : settings_(settings), sampler_(settings.seed), start_time_(start_time) {
  settings_.validate();
  // Pending stamps lie within one delay and are at least half a period apart (one per update,
  // at most one per due time), hence this capacity.
  const double pending = std::ceil(settings_.delay * settings_.rate);
  pending_.resize(2 * static_cast<std::size_t>(pending) + 2);
  latest_.stamp = start_time;
  latest_.position = initial.position;
  latest_.velocity = initial.velocity;
  latest_.attitude = initial.attitude;
  latest_.angular_velocity = initial.angular_velocity;
}

OdometrySample Odometry::measure(double time, const QuadrotorState& truth) {
  OdometrySample sample;
  sample.stamp = time;
  sample.position = truth.position;
  sample.velocity = truth.velocity;
  sample.attitude = truth.attitude;
  sample.angular_velocity = truth.angular_velocity;
  // Every noise draw happens whatever the std, so changing one std leaves the others' sequences.
  for (int i = 0; i < 3; ++i)
    sample.position[i] += settings_.position_noise_std * sampler_.standard();
  for (int i = 0; i < 3; ++i)
    sample.velocity[i] += settings_.velocity_noise_std * sampler_.standard();
  Eigen::Vector3d tilt;
  for (int i = 0; i < 3; ++i) tilt[i] = settings_.attitude_noise_std * sampler_.standard();
  for (int i = 0; i < 3; ++i) {
    sample.angular_velocity[i] += settings_.angular_velocity_noise_std * sampler_.standard();
  }
  const double angle = tilt.norm();
  if (angle > 0.0) {
    sample.attitude =
        (truth.attitude * Eigen::Quaterniond(Eigen::AngleAxisd(angle, tilt / angle))).normalized();
  }
  return sample;
}

bool Odometry::update(double time, const QuadrotorState& truth) {
  const double period = 1.0 / settings_.rate;
  const double due = start_time_ + static_cast<double>(next_index_) * period;
  if (time + kTimeTolerance >= due) {
    const std::size_t capacity = pending_.size();
    if (count_ == capacity) {  // only reachable with a step longer than the delay window
      head_ = (head_ + 1) % capacity;
      --count_;
    }
    pending_[(head_ + count_) % capacity] = measure(time, truth);
    ++count_;
    // Skip due times that this (long) step already covered: one sample per update at most.
    next_index_ = static_cast<std::uint64_t>(
                      std::floor((time + kTimeTolerance - start_time_) * settings_.rate)) +
                  1;
  }
  bool published = false;
  while (count_ > 0 && pending_[head_].stamp + settings_.delay <= time + kTimeTolerance) {
    latest_ = pending_[head_];
    head_ = (head_ + 1) % pending_.size();
    --count_;
    ++published_;
    published = true;
  }
  return published;
}

}  // namespace cmpcc::sim
