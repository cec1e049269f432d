#include "cmpcc/sim/disturbance.hpp"

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/sim/disturbance_fields.hpp"

#include <algorithm>
#include <cmath>
#include <sstream>
#include <stdexcept>
#include <string>
#include <utility>

namespace cmpcc::sim {
namespace {

template <class Spec>
void check(const SettingFields<Spec>& fields, const Spec& spec, const std::string& prefix) {
  checkSettingFields(fields, spec, ("DisturbanceSpec." + prefix).c_str());
}

// The table checks each field; the rules between fields stay here.
void validateRegion(const std::string& field, const Region& region) {
  if (region.shape == RegionShape::box) {
    check(boxRegionFields(), region, field + ".box.");
    for (int i = 0; i < 3; ++i) {
      if (region.box_min[i] > region.box_max[i]) {
        throw std::invalid_argument(
            "DisturbanceSpec." + field + ".box.max: " + shortestNumberText(region.box_max[i]) +
            " is below min (" + shortestNumberText(region.box_min[i]) + ") on axis " + "xyz"[i]);
      }
    }
  } else {
    check(cylinderRegionFields(), region, field + ".cylinder.");
    if (region.axis_direction.norm() <= 0.0) {
      throw std::invalid_argument("DisturbanceSpec." + field +
                                  ".cylinder.direction: must not be zero");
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
  const auto entry = [](const char* list, std::size_t index) {
    return std::string(list) + "[" + std::to_string(index) + "].";
  };
  for (std::size_t i = 0; i < impulses.size(); ++i) {
    check(impulseFields(), impulses[i], entry("impulses", i));
  }
  check(disturbanceSpecFields(), *this, "");
  for (std::size_t i = 0; i < fans.size(); ++i) {
    validateRegion("fans[" + std::to_string(i) + "]", fans[i].region);
    check(fanFields(), fans[i], entry("fans", i));
  }
  for (std::size_t i = 0; i < gusts.size(); ++i) check(gustFields(), gusts[i], entry("gusts", i));
  check(mismatchFields(), mismatch, "mismatch.");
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
