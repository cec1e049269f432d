#pragma once
/// @file
/// The description of the disturbance and fault specs' fields: for each entry of a
/// DisturbanceSpec (a hit, a fan and its region, a gust, the model mismatch) and of the
/// FlightFaults (an odometry fault), the key a scenario file and a run's JSON spell it by, its
/// unit, help, valid range and whether a file must give it. validate(), the scenario reader, the
/// run's report data, the report's check of it and the docs' table all iterate these tables, so
/// a field is spelt once.
///
/// What a table cannot say stays in code: the rules between fields (a box's max not below its
/// min, a cylinder's direction not zero), the region's shape (`box:` or `cylinder:`), the
/// odometry fault's kind and the gust seed (an unsigned 64-bit integer).

#include "cmpcc/core/setting_fields.hpp"
#include "cmpcc/sim/disturbance.hpp"
#include "cmpcc/sim/flight_faults.hpp"

namespace cmpcc::sim {

/// `force` (N), `start` (s), `duration` (s): an entry of `disturbances.impulses`.
SettingFields<ImpulseDisturbance> impulseFields();
/// `wind` (m/s): an entry of `disturbances.fans`, besides its region.
SettingFields<FanDisturbance> fanFields();
/// `min`, `max` (m): a fan's `box:` region.
SettingFields<Region> boxRegionFields();
/// `point`, `direction`, `radius`, `length` (m): a fan's `cylinder:` region.
SettingFields<Region> cylinderRegionFields();
/// `intensity` (m/s), `correlation_time` (s): an entry of `disturbances.gusts`.
SettingFields<GustDisturbance> gustFields();
/// `mass_factor`, `drag_factor`, `motor_factor`: `disturbances.mismatch`.
SettingFields<ModelMismatch> mismatchFields();
/// `constant_wind` (m/s): the spec's own numbers (its lists and `seed` aside).
SettingFields<DisturbanceSpec> disturbanceSpecFields();
/// `start`, `duration` (s): an entry of `faults.odometry`, besides its kind.
SettingFields<OdometryFault> odometryFaultFields();
/// `solve_latency` (s): the faults' own numbers.
SettingFields<FlightFaults> flightFaultFields();

}  // namespace cmpcc::sim
