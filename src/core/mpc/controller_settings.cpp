#include "cmpcc/mpc/controller_settings.hpp"

#include "settings_rules.hpp"

namespace cmpcc {

IpmSettings controllerSolverSettings() {
  IpmSettings settings = IpmSettings::speed();
  settings.cold_retry = true;
  settings.inaccurate_tolerance_factor = 100.0;
  return settings;
}

namespace {

using S = ControllerSettings;

constexpr SettingField<S> kTopLevelFields[] = {
    withSwitch(
        "no-lag-compensation", 0.0,
        vector3Setting<S>("acceleration_lag", &S::acceleration_lag, "s", closedRange(0.0, 0.5),
                          "Lag from the commanded acceleration to the vehicle's per axis x, y, z: "
                          "the feed-forward leads the plan by it (0 is the paper's command).")),
    integerSetting<S>("max_consecutive_failures", &S::max_consecutive_failures,
                      closedRange(1, 1000),
                      "After this many failed solves in a row the controller resets and "
                      "re-initialises."),
    realSetting<S>("max_estimate_age", &S::max_estimate_age, "s", closedRange(1e-3, 100.0),
                   "An estimate whose stamp is older than this at its step is not used (the "
                   "plan would start where the vehicle was, not where it is)."),
    withOption("corridor-source",
               integerSetting<S>("corridor_source", &S::corridor_source, closedRange(0, 2),
                                 "Where the stage tubes come from: 0 the global corridor, 1 the "
                                 "local corridor cut each step from the point cloud (in the "
                                 "simulator: the range sensor's), 2 both intersected.")),
    realSetting<S>("local_stop_distance", &S::local_stop_distance, "m", closedRange(0.0, 10.0),
                   "Local corridor modes: a blocked reference is stopped this far short of "
                   "where the seed first comes too close to a point."),
    realSetting<S>("local_seed_length", &S::local_seed_length, "m", closedRange(0.0, 20.0),
                   "Local corridor modes: a seed taken from the reference (no plan yet, or "
                   "after a blocked step) spans at least this far along it."),
    flagSetting<S>(
        "local_lead_faces", &S::local_lead_faces,
        "Local corridor modes: each stage's tube also holds its polyhedron's faces "
        "that face forward (within 60 deg of the tangent), so a stage ahead of its "
        "reference point stays out of the points ahead; off (default) is the paper's prism."),
    flagSetting<S>("local_slice_at_plan", &S::local_slice_at_plan,
                   "Local corridor modes: each stage's tube is sliced where the previous plan is "
                   "at that stage, not at its reference point, so a plan lagging its reference "
                   "is bound by the polyhedra it reaches; off (default) is the paper's slice."),
    realSetting<S>(
        "local_escape_speed", &S::local_escape_speed, "m/s", closedRange(0.0, 5.0),
        "Local corridor modes: a vehicle within the clearance of points moves away "
        "from them at this speed, then brakes, instead of holding still; 0 (default) holds."),
};

}  // namespace

SettingFields<ControllerSettings> controllerTopLevelSettingFields() {
  return {kTopLevelFields, sizeof(kTopLevelFields) / sizeof(kTopLevelFields[0])};
}

void ControllerSettings::validate() const {
  validateControllerSettingRanges(*this);
  checkMpcSettingRelations(mpc, "setting mpc.");
  envelope.validate();
  // The rules between the cutter's fields (its ranges are in the table above), where a cutter is
  // built; max_stages is the horizon in the controller.
  if (corridorSource() != CorridorSource::global) {
    local::LocalCorridorSettings cutter = local_corridor;
    cutter.max_stages = mpc.horizon;
    cutter.validate();
  }
}

const char* toString(CorridorSource source) {
  switch (source) {
    case CorridorSource::global:
      return "global";
    case CorridorSource::local:
      return "local";
    case CorridorSource::intersected:
      return "intersected";
  }
  return "unknown";
}

}  // namespace cmpcc
