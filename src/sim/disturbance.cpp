#include "cmpcc/sim/disturbance.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

#include "cmpcc/core/number_text.hpp"

namespace cmpcc::sim {
namespace {

[[noreturn]] void fail(const std::string& field, const std::string& requirement, double value) {
  std::ostringstream message;
  message << "DisturbanceSpec." << field << " " << requirement << ", got "
          << shortestNumberText(value);
  throw std::invalid_argument(message.str());
}

void requireFinite(const std::string& field, const Eigen::Vector3d& v) {
  for (int i = 0; i < 3; ++i) {
    if (!std::isfinite(v[i])) fail(field + "[" + std::to_string(i) + "]", "must be finite", v[i]);
  }
}

// Far beyond anything a quadrotor flies in (a 12-Beaufort hurricane is 33 m/s; the built-in
// scenarios use up to 16 m/s and 30 N); the bounds keep a typo such as 1e9 from turning the
// simulation into overflow.
constexpr double kMaxWind = 100.0;    // m/s, per axis and gust intensity
constexpr double kMaxForce = 1000.0;  // N, per axis

void requireBounded(const std::string& field, const Eigen::Vector3d& v, double bound,
                    const char* rule) {
  requireFinite(field, v);
  for (int i = 0; i < 3; ++i) {
    if (std::abs(v[i]) > bound) fail(field + "[" + std::to_string(i) + "]", rule, v[i]);
  }
}

void validateRegion(const std::string& field, const Region& region) {
  if (region.shape == RegionShape::box) {
    requireFinite(field + ".box_min", region.box_min);
    requireFinite(field + ".box_max", region.box_max);
    for (int i = 0; i < 3; ++i) {
      if (region.box_min[i] > region.box_max[i]) {
        fail(field + ".box_max[" + std::to_string(i) + "]",
             "must be >= box_min (" + shortestNumberText(region.box_min[i]) + ")",
             region.box_max[i]);
      }
    }
  } else {
    requireFinite(field + ".axis_point", region.axis_point);
    requireFinite(field + ".axis_direction", region.axis_direction);
    if (region.axis_direction.norm() <= 0.0) {
      fail(field + ".axis_direction", "must be non-zero (norm)", region.axis_direction.norm());
    }
    if (!std::isfinite(region.radius) || region.radius <= 0.0) {
      fail(field + ".radius", "must be finite and > 0", region.radius);
    }
    if (!std::isfinite(region.length) || region.length <= 0.0) {
      fail(field + ".length", "must be finite and > 0", region.length);
    }
  }
}

}  // namespace

void Region::validate() const { validateRegion("region", *this); }

bool Region::contains(const Eigen::Vector3d& p) const {
  if (shape == RegionShape::box) {
    return (p.array() >= box_min.array()).all() && (p.array() <= box_max.array()).all();
  }
  const Eigen::Vector3d axis = axis_direction.normalized();
  const Eigen::Vector3d offset = p - axis_point;
  const double along = offset.dot(axis);
  if (along < 0.0 || along > length) return false;
  return (offset - along * axis).squaredNorm() <= radius * radius;
}

void DisturbanceSpec::validate() const {
  for (std::size_t i = 0; i < impulses.size(); ++i) {
    const std::string field = "impulses[" + std::to_string(i) + "]";
    requireBounded(field + ".force", impulses[i].force, kMaxForce, "must be within +-1000 N");
    if (!std::isfinite(impulses[i].start_time)) {
      fail(field + ".start_time", "must be finite", impulses[i].start_time);
    }
    if (!std::isfinite(impulses[i].duration) || impulses[i].duration < 0.0) {
      fail(field + ".duration", "must be finite and >= 0", impulses[i].duration);
    }
  }
  requireBounded("constant_wind", constant_wind, kMaxWind, "must be within +-100 m/s");
  for (std::size_t i = 0; i < fans.size(); ++i) {
    const std::string field = "fans[" + std::to_string(i) + "]";
    validateRegion(field + ".region", fans[i].region);
    requireBounded(field + ".wind", fans[i].wind, kMaxWind, "must be within +-100 m/s");
  }
  for (std::size_t i = 0; i < gusts.size(); ++i) {
    const std::string field = "gusts[" + std::to_string(i) + "]";
    if (!std::isfinite(gusts[i].intensity) || gusts[i].intensity < 0.0 ||
        gusts[i].intensity > kMaxWind) {
      fail(field + ".intensity", "must be in [0, 100] m/s", gusts[i].intensity);
    }
    if (!std::isfinite(gusts[i].correlation_time) || gusts[i].correlation_time <= 0.0) {
      fail(field + ".correlation_time", "must be finite and > 0", gusts[i].correlation_time);
    }
  }
  if (!std::isfinite(mismatch.mass_factor) || mismatch.mass_factor <= 0.0) {
    fail("mismatch.mass_factor", "must be finite and > 0", mismatch.mass_factor);
  }
  if (!std::isfinite(mismatch.drag_factor) || mismatch.drag_factor < 0.0) {
    fail("mismatch.drag_factor", "must be finite and >= 0", mismatch.drag_factor);
  }
  if (!std::isfinite(mismatch.motor_factor) || mismatch.motor_factor <= 0.0) {
    fail("mismatch.motor_factor", "must be finite and > 0", mismatch.motor_factor);
  }
}

QuadrotorParams applyMismatch(const QuadrotorParams& nominal, const ModelMismatch& mismatch) {
  DisturbanceSpec check;
  check.mismatch = mismatch;
  check.validate();
  QuadrotorParams truth = nominal;
  truth.mass *= mismatch.mass_factor;
  truth.drag_coefficient *= mismatch.drag_factor;
  truth.thrust_coefficient *= mismatch.motor_factor;
  return truth;
}

DisturbanceSet::DisturbanceSet() = default;

DisturbanceSet::DisturbanceSet(DisturbanceSpec spec) : spec_(std::move(spec)) {
  spec_.validate();
  gust_states_.reserve(spec_.gusts.size());
  for (std::size_t i = 0; i < spec_.gusts.size(); ++i) {
    GustState state{Eigen::Vector3d::Zero(), GaussianSampler(deriveSeed(spec_.seed, i))};
    // Stationary from the start: no warm-up transient in the statistics.
    for (int axis = 0; axis < 3; ++axis) {
      state.value[axis] = spec_.gusts[i].intensity * state.sampler.standard();
    }
    gust_states_.push_back(state);
  }
}

void DisturbanceSet::beginStep(double t, double dt) {
  force_.setZero();
  const double step_end = t + dt;
  for (const ImpulseDisturbance& impulse : spec_.impulses) {
    const double overlap =
        std::min(step_end, impulse.start_time + impulse.duration) - std::max(t, impulse.start_time);
    if (overlap > 0.0 && dt > 0.0) force_ += impulse.force * (overlap / dt);
  }

  const double elapsed = started_ ? t - last_time_ : 0.0;
  if (elapsed > 0.0 || !started_) {
    last_time_ = t;
    started_ = true;
  }
  gust_wind_.setZero();
  for (std::size_t i = 0; i < gust_states_.size(); ++i) {
    GustState& state = gust_states_[i];
    if (elapsed > 0.0) {
      // Exact discretisation of dx = -x / tau dt + sigma sqrt(2 / tau) dW over `elapsed`.
      const double decay = std::exp(-elapsed / spec_.gusts[i].correlation_time);
      const double spread = spec_.gusts[i].intensity * std::sqrt(1.0 - decay * decay);
      for (int axis = 0; axis < 3; ++axis) {
        state.value[axis] = decay * state.value[axis] + spread * state.sampler.standard();
      }
    }
    gust_wind_ += state.value;
  }
}

Eigen::Vector3d DisturbanceSet::windAt(const Eigen::Vector3d& p) const {
  Eigen::Vector3d wind = spec_.constant_wind + gust_wind_;
  for (const FanDisturbance& fan : spec_.fans) {
    if (fan.region.contains(p)) wind += fan.wind;
  }
  if (has_operator_wind_) wind += operator_wind_;
  return wind;
}

void DisturbanceSet::setOperatorWind(const Eigen::Vector3d& wind) {
  if (!wind.allFinite()) throw std::invalid_argument("operator wind: not finite");
  operator_wind_ = wind;
  has_operator_wind_ = true;
}

}  // namespace cmpcc::sim
