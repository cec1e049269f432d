#include "cmpcc/planning/random_world.hpp"

#include <Eigen/Geometry>
#include <cmath>
#include <sstream>
#include <stdexcept>

#include "cmpcc/planning/obstacle_inflation.hpp"
#include "cmpcc/planning/taught_polyline.hpp"

namespace cmpcc::planning {
namespace {

constexpr double kPi = 3.14159265358979323846;

/// splitmix64 (Steele, Lea, Flood 2014): tiny, fast, and the same sequence on every platform.
/// Every draw below is a statement or an element of a braced list, both evaluated in order: the
/// arguments of one call are evaluated in an unspecified order (gcc took them last to first,
/// clang first to last), which made the worlds depend on the compiler. Where a call once drew
/// several arguments, they are now drawn last to first, as the worlds were first made.
class SplitMix64 {
 public:
  explicit SplitMix64(std::uint64_t seed) : state_(seed) {}
  std::uint64_t next() {
    std::uint64_t z = (state_ += 0x9E3779B97F4A7C15ull);
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [lower, upper): the top 53 bits as a double in [0, 1).
  double uniform(double lower, double upper) {
    const double unit = static_cast<double>(next() >> 11) * 0x1.0p-53;
    return lower + (upper - lower) * unit;
  }
  /// Uniform integer in [lower, upper] (the modulo bias is ~1e-18 here).
  int integer(int lower, int upper) {
    return lower + static_cast<int>(next() % static_cast<std::uint64_t>(upper - lower + 1));
  }

 private:
  std::uint64_t state_;
};

/// Obstacles are kept this far (m, beyond the vehicle radius) from the taught path at least: the
/// corridor's seed cubes (half size min_overlap = 0.1 m, corner 0.17 m) and some room to bend.
constexpr double kMinimumGap = 0.3;

class WorldBuilder {
 public:
  WorldBuilder(SplitMix64& random, double vehicle_radius)
      : random_(random), radius_(vehicle_radius) {}

  void setPath(const TaughtPath& path) {
    path_ = path;
    const TaughtPolyline polyline(path);
    samples_.clear();
    for (double arc : polyline.sampleArcs(0.05)) samples_.push_back(polyline.point(arc));
  }

  /// Clearance (surface distance minus the vehicle radius) of the path to a candidate.
  double pathGap(const OrientedBox& box) const {
    double gap = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& p : samples_) gap = std::min(gap, distanceToBox(p, box));
    return gap - radius_;
  }
  double pathGap(const Cylinder& cylinder) const {
    double gap = std::numeric_limits<double>::infinity();
    for (const Eigen::Vector3d& p : samples_) gap = std::min(gap, distanceToCylinder(p, cylinder));
    return gap - radius_;
  }

  /// A gap drawn so that about a third of the obstacles come close to the path (corners where
  /// the reference skims the corridor wall) and the others stand farther off.
  double drawGap() {
    return random_.uniform(0.0, 1.0) < 0.35 ? random_.uniform(kMinimumGap, 0.5)
                                            : random_.uniform(0.5, 2.0);
  }

  bool tryAdd(const OrientedBox& box) {
    if (pathGap(box) < drawGap()) return false;
    world.boxes.push_back(box);
    return true;
  }
  bool tryAdd(const Cylinder& cylinder) {
    if (pathGap(cylinder) < drawGap()) return false;
    for (const Cylinder& other : world.cylinders) {
      if ((other.center - cylinder.center).norm() < other.radius + cylinder.radius + 0.3)
        return false;
    }
    world.cylinders.push_back(cylinder);
    return true;
  }

  Eigen::Matrix3d yaw(double angle) const {
    return Eigen::AngleAxisd(angle, Eigen::Vector3d::UnitZ()).toRotationMatrix();
  }

  void addPillars(int candidates, double z_top) {
    for (int i = 0; i < candidates; ++i) {
      Cylinder pillar;
      pillar.center = {random_.uniform(world.bounds_min.x() + 0.5, world.bounds_max.x() - 0.5),
                       random_.uniform(world.bounds_min.y() + 0.5, world.bounds_max.y() - 0.5)};
      pillar.radius = random_.uniform(0.15, 0.45);
      pillar.z_min = world.bounds_min.z();
      pillar.z_max = z_top;
      tryAdd(pillar);
    }
  }

  /// Boxes on the floor: tables, shelves and crates, some turned about z.
  void addClutter(int candidates) {
    for (int i = 0; i < candidates; ++i) {
      OrientedBox box;
      const int type = random_.integer(0, 2);
      if (type == 0) {  // table
        box.half_extent = {random_.uniform(0.4, 1.0), random_.uniform(0.3, 0.6),
                           random_.uniform(0.35, 0.5)};
      } else if (type == 1) {  // shelf
        box.half_extent = {random_.uniform(0.2, 0.3), random_.uniform(0.5, 1.0),
                           random_.uniform(0.9, 1.2)};
      } else {  // crate
        const double half = random_.uniform(0.25, 0.6);
        box.half_extent = {half, half, half};
      }
      box.center = {random_.uniform(world.bounds_min.x() + 0.5, world.bounds_max.x() - 0.5),
                    random_.uniform(world.bounds_min.y() + 0.5, world.bounds_max.y() - 0.5),
                    world.bounds_min.z() + box.half_extent.z()};
      if (random_.uniform(0.0, 1.0) < 0.4) box.rotation = yaw(random_.uniform(0.0, kPi));
      tryAdd(box);
    }
  }

  /// Ducts and lamps hanging from the ceiling (long thin boxes, some turned about z).
  void addHanging(int candidates) {
    for (int i = 0; i < candidates; ++i) {
      OrientedBox box;
      box.half_extent = {random_.uniform(0.5, 2.5), random_.uniform(0.15, 0.35),
                         random_.uniform(0.15, 0.5)};
      box.center = {random_.uniform(world.bounds_min.x() + 0.5, world.bounds_max.x() - 0.5),
                    random_.uniform(world.bounds_min.y() + 0.5, world.bounds_max.y() - 0.5),
                    world.bounds_max.z() - box.half_extent.z()};
      if (random_.uniform(0.0, 1.0) < 0.5) box.rotation = yaw(random_.uniform(0.0, kPi));
      tryAdd(box);
    }
  }

  /// A scanned object: points on the surface of a box (a map's point cloud of, say, a sofa).
  void addScannedObject(int points) {
    for (int attempt = 0; attempt < 20; ++attempt) {
      OrientedBox box;
      box.half_extent = {random_.uniform(0.4, 1.0), random_.uniform(0.3, 0.6),
                         random_.uniform(0.3, 0.6)};
      box.center = {random_.uniform(world.bounds_min.x() + 1.0, world.bounds_max.x() - 1.0),
                    random_.uniform(world.bounds_min.y() + 1.0, world.bounds_max.y() - 1.0),
                    world.bounds_min.z() + box.half_extent.z()};
      box.rotation = yaw(random_.uniform(0.0, kPi));
      if (pathGap(box) < 0.4) continue;
      for (int i = 0; i < points; ++i) {
        // A random point of the surface: pick a face (by area), then a point on it.
        const double local_z = random_.uniform(-1.0, 1.0);
        const double local_y = random_.uniform(-1.0, 1.0);
        const double local_x = random_.uniform(-1.0, 1.0);
        Eigen::Vector3d local(local_x, local_y, local_z);
        const int axis = random_.integer(0, 2);
        local(axis) = random_.uniform(0.0, 1.0) < 0.5 ? -1.0 : 1.0;
        world.points.push_back(box.center + box.rotation * local.cwiseProduct(box.half_extent));
      }
      return;
    }
  }

  World world;

 private:
  SplitMix64& random_;
  double radius_;
  TaughtPath path_;
  std::vector<Eigen::Vector3d> samples_;
};

double pathLength(const TaughtPath& path) {
  double length = 0.0;
  for (std::size_t i = 1; i < path.waypoints.size(); ++i)
    length += (path.waypoints[i] - path.waypoints[i - 1]).norm();
  if (path.closed && path.waypoints.size() > 1)
    length += (path.waypoints.front() - path.waypoints.back()).norm();
  return length;
}

RandomWorld forest(SplitMix64& random, double radius) {
  WorldBuilder builder(random, radius);
  builder.world.bounds_min = {0.0, -7.0, 0.0};
  builder.world.bounds_max = {40.0, 7.0, 4.0};
  TaughtPath path;
  const int waypoints = random.integer(6, 8);
  for (int i = 0; i < waypoints; ++i) {
    const double x = 2.0 + 36.0 * i / (waypoints - 1) +
                     (i == 0 || i == waypoints - 1 ? 0.0 : random.uniform(-1.0, 1.0));
    const double z = random.uniform(1.0, 2.5);
    const double y = random.uniform(-4.5, 4.5);
    path.waypoints.emplace_back(x, y, z);
  }
  builder.setPath(path);
  builder.addPillars(400, 4.0);
  return {builder.world, path};
}

RandomWorld room(SplitMix64& random, double radius) {
  WorldBuilder builder(random, radius);
  builder.world.bounds_min = {0.0, 0.0, 0.0};
  builder.world.bounds_max = {20.0, 12.0, 3.0};
  TaughtPath path;
  // A zig-zag through the room: legs of 4 to 8 m, turns of at most 120 degrees, 30 to 55 m.
  while (true) {
    const double start_y = random.uniform(1.5, 10.5);
    const double start_x = random.uniform(1.5, 3.0);
    path.waypoints.assign(1, Eigen::Vector3d(start_x, start_y, 1.2));
    double heading = random.uniform(-0.5 * kPi, 0.5 * kPi);
    for (int tries = 0; tries < 200 && pathLength(path) < 38.0; ++tries) {
      const double turn = random.uniform(-2.0 * kPi / 3.0, 2.0 * kPi / 3.0);
      const double leg = random.uniform(4.0, 8.0);
      const Eigen::Vector3d& last = path.waypoints.back();
      const Eigen::Vector3d next(last.x() + leg * std::cos(heading + turn),
                                 last.y() + leg * std::sin(heading + turn),
                                 random.uniform(0.8, 2.2));
      if (next.x() < 1.5 || next.x() > 18.5 || next.y() < 1.5 || next.y() > 10.5) continue;
      heading += turn;
      path.waypoints.push_back(next);
    }
    const double length = pathLength(path);
    if (length >= 30.0 && length <= 55.0) break;
  }
  builder.setPath(path);
  builder.addClutter(200);
  builder.addHanging(60);
  builder.addScannedObject(2000);
  return {builder.world, path};
}

RandomWorld window(SplitMix64& random, double radius) {
  WorldBuilder builder(random, radius);
  builder.world.bounds_min = {0.0, -6.0, 0.0};
  builder.world.bounds_max = {30.0, 6.0, 3.5};
  const double wall_x = random.uniform(13.0, 17.0);
  const double half_thickness = 0.15;
  const double window_y = random.uniform(-3.0, 3.0);
  const double window_z = random.uniform(1.2, 2.2);
  const double half_width = random.uniform(0.5, 0.7);
  const double half_height = random.uniform(0.45, 0.6);
  TaughtPath path;
  path.waypoints.emplace_back(2.0, random.uniform(-4.0, 4.0), 1.2);
  const auto waypoint = [&](double x_lower, double x_upper) {
    const double z = random.uniform(1.0, 2.2);
    const double y = random.uniform(-4.0, 4.0);
    const double x = random.uniform(x_lower, x_upper);
    return Eigen::Vector3d(x, y, z);
  };
  path.waypoints.push_back(waypoint(6.0, 9.0));
  path.waypoints.emplace_back(wall_x - 2.0, window_y, window_z);
  path.waypoints.emplace_back(wall_x + 2.0, window_y, window_z);
  path.waypoints.push_back(waypoint(21.0, 24.0));
  path.waypoints.emplace_back(28.0, random.uniform(-4.0, 4.0), 1.2);
  builder.setPath(path);
  const auto slab = [&](double y_lower, double y_upper, double z_lower, double z_upper) {
    OrientedBox box;
    box.center = {wall_x, 0.5 * (y_lower + y_upper), 0.5 * (z_lower + z_upper)};
    box.half_extent = {half_thickness, 0.5 * (y_upper - y_lower), 0.5 * (z_upper - z_lower)};
    builder.world.boxes.push_back(box);
  };
  const double y_min = builder.world.bounds_min.y(), y_max = builder.world.bounds_max.y();
  const double z_min = builder.world.bounds_min.z(), z_max = builder.world.bounds_max.z();
  slab(y_min, window_y - half_width, z_min, z_max);
  slab(window_y + half_width, y_max, z_min, z_max);
  slab(window_y - half_width, window_y + half_width, z_min, window_z - half_height);
  slab(window_y - half_width, window_y + half_width, window_z + half_height, z_max);
  builder.addPillars(200, 3.5);
  return {builder.world, path};
}

RandomWorld lap(SplitMix64& random, double radius) {
  WorldBuilder builder(random, radius);
  builder.world.bounds_min = {-12.0, -9.0, 0.0};
  builder.world.bounds_max = {12.0, 9.0, 3.5};
  TaughtPath path;
  path.closed = true;
  const int waypoints = random.integer(8, 10);
  const double radius_x = random.uniform(6.5, 9.0);
  const double radius_y = random.uniform(4.5, 6.5);
  for (int i = 0; i < waypoints; ++i) {
    const double angle = 2.0 * kPi * (i + random.uniform(-0.2, 0.2)) / waypoints;
    const double stretch = random.uniform(0.85, 1.1);
    path.waypoints.emplace_back(stretch * radius_x * std::cos(angle),
                                stretch * radius_y * std::sin(angle), random.uniform(1.0, 2.5));
  }
  builder.setPath(path);
  // The lap runs around a central block of clutter, with pillars inside and out.
  builder.addClutter(120);
  builder.addPillars(200, 3.5);
  return {builder.world, path};
}

std::uint64_t kindSalt(WorldKind kind) {
  switch (kind) {
    case WorldKind::forest:
      return 0x666F72657374ull;
    case WorldKind::room:
      return 0x726F6F6Dull;
    case WorldKind::window:
      return 0x77696E646F77ull;
    case WorldKind::lap:
      return 0x6C6170ull;
  }
  return 0;
}

}  // namespace

RandomWorld randomWorld(std::uint64_t seed, WorldKind kind, double vehicle_radius,
                        std::optional<PlannedTrack>* planned) {
  if (!(vehicle_radius >= 0.0 && vehicle_radius <= 0.5)) {
    std::ostringstream message;
    message << "randomWorld: vehicle_radius = " << vehicle_radius << ": must be in [0, 0.5] m";
    throw std::invalid_argument(message.str());
  }
  if (kindSalt(kind) == 0)
    throw std::invalid_argument("randomWorld: kind = " + std::to_string(static_cast<int>(kind)) +
                                " is not a WorldKind");
  SplitMix64 random(seed * 0x9E3779B97F4A7C15ull ^ kindSalt(kind));
  PlannerSettings settings;
  settings.vehicle_radius = vehicle_radius;
  constexpr int kAttempts = 50;
  for (int attempt = 0; attempt < kAttempts; ++attempt) {
    RandomWorld candidate;
    switch (kind) {
      case WorldKind::forest:
        candidate = forest(random, vehicle_radius);
        break;
      case WorldKind::room:
        candidate = room(random, vehicle_radius);
        break;
      case WorldKind::window:
        candidate = window(random, vehicle_radius);
        break;
      case WorldKind::lap:
        candidate = lap(random, vehicle_radius);
        break;
    }
    try {
      PlannedTrack track = planTrack(candidate.world, candidate.path, settings);
      if (planned) planned->emplace(std::move(track));
      return candidate;
    } catch (const std::invalid_argument&) {
      // Not plannable (e.g. the path's clearance too small somewhere): draw the next candidate.
    }
  }
  throw std::logic_error("randomWorld: no plannable candidate in " + std::to_string(kAttempts) +
                         " attempts (seed " + std::to_string(seed) + ", kind " + toString(kind) +
                         ")");
}

WorldKind parseWorldKind(const std::string& name) {
  if (name == "forest") return WorldKind::forest;
  if (name == "room") return WorldKind::room;
  if (name == "window") return WorldKind::window;
  if (name == "lap") return WorldKind::lap;
  throw std::invalid_argument("world kind = \"" + name + "\": must be forest, room, window or lap");
}

const char* toString(WorldKind kind) {
  switch (kind) {
    case WorldKind::forest:
      return "forest";
    case WorldKind::room:
      return "room";
    case WorldKind::window:
      return "window";
    case WorldKind::lap:
      return "lap";
  }
  return "unknown";
}

}  // namespace cmpcc::planning
