// Wall time of one range sensor scan of 100 000 rays (2000 azimuths x 50 rings) in a room of
// 40 pillars, boxes and balls, from the middle of it: the sensor is not in the controller's
// budget, but at 10-100 scans per simulated second it must not slow the simulation.
#include <benchmark/benchmark.h>

#include <random>

#include "cmpcc/sim/range_sensor.hpp"

namespace {

using cmpcc::planning::World;

World room(int obstacles) {
  std::mt19937 engine(5);
  const auto uniform = [&engine](double low, double high) {
    return std::uniform_real_distribution<double>(low, high)(engine);
  };
  World world;
  world.bounds_min = Eigen::Vector3d(-15.0, -15.0, 0.0);
  for (int axis = 0; axis < 2; ++axis) {
    for (const double side : {-1.0, 1.0}) {
      cmpcc::planning::OrientedBox wall;
      wall.center = Eigen::Vector3d(0.0, 0.0, 2.0);
      wall.center[axis] = side * 15.0;
      wall.half_extent = Eigen::Vector3d(15.0, 15.0, 2.0);
      wall.half_extent[axis] = 0.1;
      world.boxes.push_back(wall);
    }
  }
  for (int i = 0; i < obstacles; ++i) {
    const Eigen::Vector3d at(uniform(-13.0, 13.0), uniform(-13.0, 13.0), uniform(0.5, 3.0));
    switch (i % 3) {
      case 0: {
        cmpcc::planning::Cylinder pillar;
        pillar.center = at.head<2>();
        pillar.radius = uniform(0.2, 0.6);
        pillar.z_max = 4.0;
        world.cylinders.push_back(pillar);
        break;
      }
      case 1: {
        cmpcc::planning::OrientedBox box;
        box.center = at;
        box.rotation = Eigen::AngleAxisd(uniform(-3.0, 3.0), Eigen::Vector3d::UnitZ()).matrix();
        box.half_extent = Eigen::Vector3d(uniform(0.2, 1.0), uniform(0.2, 1.0), uniform(0.2, 1.0));
        world.boxes.push_back(box);
        break;
      }
      default: {
        cmpcc::planning::UnmappedObstacle ball;
        ball.shape = cmpcc::planning::UnmappedObstacle::Shape::sphere;
        ball.sphere = {at, uniform(0.2, 0.8)};
        ball.motion.kind = cmpcc::planning::ObstacleMotion::Kind::constant_velocity;
        ball.motion.velocity = Eigen::Vector3d(1.0, 0.0, 0.0);
        world.unmapped.push_back(ball);
      }
    }
  }
  return world;
}

void BM_Scan100kRays(benchmark::State& state) {
  const cmpcc::sim::ObstacleField field(room(static_cast<int>(state.range(0))));
  cmpcc::sim::RangeSensorSettings settings;
  settings.horizontal_resolution = 0.18;  // 2000 azimuths
  settings.vertical_min = -7.0;
  settings.vertical_max = 51.8;
  settings.vertical_resolution = 1.2;  // 50 rings
  const cmpcc::sim::RangeSensor sensor(settings);
  long index = 0;
  std::size_t points = 0;
  for (auto _ : state) {
    const cmpcc::sim::RangeScan scan =
        sensor.scan(field, 0.1 * static_cast<double>(index), index, Eigen::Vector3d(0.0, 0.0, 1.5),
                    Eigen::Quaterniond::Identity());
    points = scan.points.size();
    ++index;
    benchmark::DoNotOptimize(scan.points.data());
  }
  state.counters["rays"] = static_cast<double>(sensor.rays().cols());
  state.counters["points"] = static_cast<double>(points);
  state.counters["rays_per_second"] = benchmark::Counter(
      static_cast<double>(state.iterations() * sensor.rays().cols()), benchmark::Counter::kIsRate);
}

// The default sensor (Livox Mid-360-like, 21600 rays) in the same room.
void BM_DefaultScan(benchmark::State& state) {
  const cmpcc::sim::ObstacleField field(room(static_cast<int>(state.range(0))));
  const cmpcc::sim::RangeSensor sensor;
  long index = 0;
  for (auto _ : state) {
    const cmpcc::sim::RangeScan scan =
        sensor.scan(field, 0.1 * static_cast<double>(index), index, Eigen::Vector3d(0.0, 0.0, 1.5),
                    Eigen::Quaterniond::Identity());
    ++index;
    benchmark::DoNotOptimize(scan.points.data());
  }
  state.counters["rays"] = static_cast<double>(sensor.rays().cols());
}

}  // namespace

BENCHMARK(BM_DefaultScan)->Arg(40)->Unit(benchmark::kMillisecond);
BENCHMARK(BM_Scan100kRays)->Arg(0)->Arg(40)->Arg(200)->Unit(benchmark::kMillisecond);
