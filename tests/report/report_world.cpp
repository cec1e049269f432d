// report_data.json's world, taught path and plan sections: validation, the point cloud's
// decimation, and plan-only data (no controllers).

#include <gtest/gtest.h>

#include <string>

#include "cmpcc/io/load_error.hpp"
#include "cmpcc/report/report_data.hpp"
#include "cmpcc/run/run_output.hpp"
#include "report/run_fixture.hpp"

namespace cmpcc::report {
namespace {

using nlohmann::json;

planning::World smallWorld(std::size_t points) {
  planning::World world;
  world.bounds_min = Eigen::Vector3d(0, 0, 0);
  world.bounds_max = Eigen::Vector3d(10, 6, 3);
  planning::OrientedBox box;
  box.center = Eigen::Vector3d(4, 2, 1);
  box.half_extent = Eigen::Vector3d(0.5, 1, 1);
  world.boxes.push_back(box);
  planning::Cylinder cylinder;
  cylinder.center = Eigen::Vector2d(7, 4);
  cylinder.radius = 0.3;
  world.cylinders.push_back(cylinder);
  for (std::size_t i = 0; i < points; ++i) {
    // i / 1000 is the double nearest to its 6-digit text, so rounding keeps it.
    world.points.emplace_back(static_cast<double>(i) / 1000.0, 5.0, 1.0);
  }
  return world;
}

json withWorld(const planning::World& world) {
  json data = testing::reportDataOf(20);
  data["world"] = run::worldJson(world);
  return data;
}

void expectInvalid(const json& data, const std::string& field) {
  try {
    validateReportData(data, "report_data.json");
    FAIL() << "accepted " << field;
  } catch (const io::LoadError& error) {
    EXPECT_NE(std::string(error.what()).find(field), std::string::npos) << error.what();
  }
}

TEST(ReportWorld, TheWorldSectionValidatesAndKeepsBoxesAndCylinders) {
  const json data = withWorld(smallWorld(10));
  EXPECT_NO_THROW(validateReportData(data, "report_data.json"));
  EXPECT_EQ(data["world"]["boxes"][0]["rotation"], json::array({1.0, 0.0, 0.0, 0.0}));
  EXPECT_EQ(data["world"]["cylinders"][0]["z"], json::array({0.0, 3.0}));
  const json out = shrinkReportData(data, ReportLimits{});
  EXPECT_EQ(out["world"]["boxes"], data["world"]["boxes"]);
  EXPECT_EQ(out["world"]["points"], data["world"]["points"]);  // under the budget: all kept
  EXPECT_EQ(out["world"]["points_total"], 10);
}

TEST(ReportWorld, ThePointCloudIsDecimatedToTheBudget) {
  const json data = withWorld(smallWorld(50001));
  ReportLimits limits;
  limits.max_world_points = 20000;
  const json out = shrinkReportData(data, limits);
  // Every 3rd point (ceil(50001 / 20000)): 16667 points, the first one first.
  EXPECT_EQ(out["world"]["points"].size(), 3u * 16667u);
  EXPECT_EQ(out["world"]["points_total"], 50001);
  EXPECT_EQ(out["world"]["points"][3].get<double>(), 0.003);
  EXPECT_NO_THROW(validateReportData(out, "report_data.json"));
}

TEST(ReportWorld, BadWorldsNameTheField) {
  json data = withWorld(smallWorld(1));
  data["world"]["cylinders"][0]["radius"] = 0.0;
  expectInvalid(data, "world.cylinders[0].radius");
  data = withWorld(smallWorld(1));
  data["world"]["boxes"][0]["half_extent"][1] = -1.0;
  expectInvalid(data, "world.boxes[0].half_extent");
  data = withWorld(smallWorld(1));
  data["world"]["points"].push_back(1.0);
  expectInvalid(data, "world.points");
  data = withWorld(smallWorld(1));
  data["world"]["bounds"]["max"][2] = -1.0;
  expectInvalid(data, "world.bounds.max");
  data = withWorld(smallWorld(1));
  data["taught_path"] = {{"waypoints", {1, 2, 3}}, {"closed", false}};
  expectInvalid(data, "taught_path.waypoints");
  data["taught_path"] = {{"waypoints", {1, 2, 3, 4, 5, 6}}, {"closed", "no"}};
  expectInvalid(data, "taught_path.closed");
}

TEST(ReportWorld, NoControllersOnlyWithAPlan) {
  json data = withWorld(smallWorld(1));
  data["controllers"] = json::object();
  expectInvalid(data, "controllers");
  data["plan"] = {{"polyhedra", 3}, {"reference_duration_s", 8.5}};
  EXPECT_NO_THROW(validateReportData(data, "report_data.json"));
  EXPECT_NO_THROW(validateSummary(json::object(), "summary.json"));
  data["plan"]["nested"] = json::array({1});
  expectInvalid(data, "plan.nested");
}

}  // namespace
}  // namespace cmpcc::report
