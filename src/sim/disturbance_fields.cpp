#include "cmpcc/sim/disturbance_fields.hpp"

#include <limits>

namespace cmpcc::sim {
namespace {

constexpr double kInfinity = std::numeric_limits<double>::infinity();

// Far beyond anything a quadrotor flies in (a 12-Beaufort hurricane is 33 m/s; the built-in
// scenarios use up to 16 m/s and 30 N): the bounds keep a typo such as 1e9 from turning the
// simulation into overflow. Times and lengths need only be finite.
constexpr double kMaxWind = 100.0;    // m/s, per axis and gust intensity
constexpr double kMaxForce = 1000.0;  // N, per axis
constexpr SettingRange kFinite = closedRange(-kInfinity, kInfinity);
constexpr SettingRange kNonNegative = closedRange(0.0, kInfinity);
constexpr SettingRange kPositive = openBelowRange(0.0, kInfinity);

template <class Spec, std::size_t N>
SettingFields<Spec> fieldsOf(const SettingField<Spec> (&table)[N]) {
  return {table, N};
}

constexpr SettingField<ImpulseDisturbance> kImpulse[] = {
    requiredField(vector3Setting<ImpulseDisturbance>(
        "force", &ImpulseDisturbance::force, "N", closedRange(-kMaxForce, kMaxForce),
        "World-frame force of the hit, held for its duration: the impulse is force x duration.")),
    requiredField(realSetting<ImpulseDisturbance>("start", &ImpulseDisturbance::start_time, "s",
                                                  kFinite, "Flight time the force starts.")),
    requiredField(realSetting<ImpulseDisturbance>(
        "duration", &ImpulseDisturbance::duration, "s", kNonNegative,
        "How long the force acts; the simulator applies its exact step average.")),
};

constexpr SettingField<FanDisturbance> kFan[] = {
    requiredField(vector3Setting<FanDisturbance>(
        "wind", &FanDisturbance::wind, "m/s", closedRange(-kMaxWind, kMaxWind),
        "Wind added inside the region (zero outside); drag turns it into force.")),
};

constexpr SettingField<Region> kBox[] = {
    requiredField(vector3Setting<Region>("min", &Region::box_min, "m", kFinite,
                                         "Lower corner of the axis-aligned box.")),
    requiredField(vector3Setting<Region>("max", &Region::box_max, "m", kFinite,
                                         "Upper corner, not below min on any axis.")),
};

constexpr SettingField<Region> kCylinder[] = {
    requiredField(vector3Setting<Region>("point", &Region::axis_point, "m", kFinite,
                                         "Centre of the cylinder's start disc.")),
    requiredField(
        vector3Setting<Region>("direction", &Region::axis_direction, "", kFinite,
                               "Direction of the axis from point (any non-zero length).")),
    requiredField(
        realSetting<Region>("radius", &Region::radius, "m", kPositive, "Radius of the disc.")),
    requiredField(realSetting<Region>("length", &Region::length, "m", kPositive,
                                      "How far the disc is swept along the direction.")),
};

constexpr SettingField<GustDisturbance> kGust[] = {
    requiredField(realSetting<GustDisturbance>(
        "intensity", &GustDisturbance::intensity, "m/s", closedRange(0.0, kMaxWind),
        "Stationary standard deviation of each axis' Ornstein-Uhlenbeck wind.")),
    realSetting<GustDisturbance>("correlation_time", &GustDisturbance::correlation_time, "s",
                                 kPositive,
                                 "Autocorrelation time: the wind's correlation is exp(-lag / it)."),
};

constexpr SettingField<ModelMismatch> kMismatch[] = {
    realSetting<ModelMismatch>("mass_factor", &ModelMismatch::mass_factor, "", kPositive,
                               "True mass over the controller's nominal (inertia unchanged)."),
    realSetting<ModelMismatch>("drag_factor", &ModelMismatch::drag_factor, "", kNonNegative,
                               "True drag coefficient over the nominal (0: no drag)."),
    realSetting<ModelMismatch>(
        "motor_factor", &ModelMismatch::motor_factor, "", kPositive,
        "True thrust coefficient kf over the nominal (a weaker motor, battery sag)."),
};

constexpr SettingField<DisturbanceSpec> kSpec[] = {
    vector3Setting<DisturbanceSpec>("constant_wind", &DisturbanceSpec::constant_wind, "m/s",
                                    closedRange(-kMaxWind, kMaxWind),
                                    "Uniform wind over the whole world."),
};

constexpr SettingField<OdometryFault> kOdometryFault[] = {
    requiredField(realSetting<OdometryFault>("start", &OdometryFault::start_time, "s", kNonNegative,
                                             "Flight time the fault starts.")),
    realSetting<OdometryFault>(
        "duration", &OdometryFault::duration, "s", kNonNegative,
        "How long it lasts (0: the one planner step in [start, start + planner period))."),
};

constexpr SettingField<FlightFaults> kFaults[] = {
    realSetting<FlightFaults>(
        "solve_latency", &FlightFaults::solve_latency, "s", kNonNegative,
        "Every plan becomes usable this long after its step; steps due meanwhile are skipped."),
};

}  // namespace

SettingFields<ImpulseDisturbance> impulseFields() { return fieldsOf(kImpulse); }
SettingFields<FanDisturbance> fanFields() { return fieldsOf(kFan); }
SettingFields<Region> boxRegionFields() { return fieldsOf(kBox); }
SettingFields<Region> cylinderRegionFields() { return fieldsOf(kCylinder); }
SettingFields<GustDisturbance> gustFields() { return fieldsOf(kGust); }
SettingFields<ModelMismatch> mismatchFields() { return fieldsOf(kMismatch); }
SettingFields<DisturbanceSpec> disturbanceSpecFields() { return fieldsOf(kSpec); }
SettingFields<OdometryFault> odometryFaultFields() { return fieldsOf(kOdometryFault); }
SettingFields<FlightFaults> flightFaultFields() { return fieldsOf(kFaults); }

}  // namespace cmpcc::sim
