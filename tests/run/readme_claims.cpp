// The README's headline results, each asserted as the README states it, through the same
// commands a user runs: the default `room` (both controllers, and CMPCC without its tube), the
// built-in `figure-eight` (a 16 m/s fan and a hit), and pinned Monte Carlo studies. Flights and
// studies are reproducible bit for bit, so the studies' counts are exact; a change of the
// controller that moves them must update the README's figures with them.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>

#include <nlohmann/json.hpp>

#include "cli/cli_test_support.hpp"
#include "support/build_kind.hpp"

namespace cmpcc::test {
namespace {

nlohmann::json fly(const std::string& arguments, const std::string& name) {
  const auto scratch = scratchDirectory(name);
  const CommandRun run =
      runCmpcc("fly " + arguments + " --out '" + (scratch / "run").string() + "'", scratch);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return nlohmann::json::parse(readFile(scratch / "run" / "summary.json"));
}

nlohmann::json study(const std::string& arguments, const std::string& name) {
  const auto scratch = scratchDirectory(name);
  const CommandRun run = runCmpcc(
      "montecarlo " + arguments + " --out '" + (scratch / "study").string() + "'", scratch);
  EXPECT_EQ(run.exit_code, 0) << run.err;
  return nlohmann::json::parse(readFile(scratch / "study" / "summary.json"))["controllers"];
}

// The README's 200-run rate lies inside the pinned smaller study's Wilson 95 % interval.
void expectRateInside(const nlohmann::json& controller, double readme_rate) {
  EXPECT_LE(controller["wilson_95"][0].get<double>(), readme_rate);
  EXPECT_GE(controller["wilson_95"][1].get<double>(), readme_rate);
}

TEST(ReadmeClaims, TheDefaultRoom) {
  // "The baseline leaves the corridor twice (by 5 cm); CMPCC keeps 3.5 cm inside."
  const nlohmann::json both = fly("--scenario room", "readme-room");
  EXPECT_EQ(both["tracking"]["corridor_exits"], 2);
  EXPECT_NEAR(both["tracking"]["min_clearance_m"].get<double>(), -0.05, 0.005);
  EXPECT_EQ(both["cmpcc"]["corridor_exits"], 0);
  EXPECT_TRUE(both["cmpcc"]["completed"].get<bool>());
  EXPECT_NEAR(both["cmpcc"]["min_clearance_m"].get<double>(), 0.035, 0.0005);
  // "... and without its tube (--no-tube) it leaves too."
  const nlohmann::json no_tube =
      fly("--scenario room --controller cmpcc --no-tube", "readme-room-no-tube");
  EXPECT_GE(no_tube["cmpcc"]["corridor_exits"].get<int>(), 1);
}

TEST(ReadmeClaims, TheBuiltInFigureEightFanAndHit) {
  // "CMPCC keeps a 16 m/s fan from pushing it out of the corridor where the tracking baseline
  // leaves it (cmpcc fly --scenario figure-eight)."
  const nlohmann::json both = fly("--scenario figure-eight", "readme-figure-eight");
  EXPECT_EQ(both["cmpcc"]["corridor_exits"], 0);
  EXPECT_TRUE(both["cmpcc"]["completed"].get<bool>());
  EXPECT_GE(both["tracking"]["corridor_exits"].get<int>(), 1);
}

TEST(ReadmeClaims, PinnedMonteCarloStudiesOfRoomAndFigureEight) {
  // The pins are the Release build's numbers; under the sanitizers the study's code is run by
  // MonteCarlo.* at fewer runs (this test alone took 85 s there).
  if (kSanitizedBuild) GTEST_SKIP() << "pinned Release numbers, 160 flights";
  // 40 runs of seed 1, the first 40 of the README's 200-run studies.
  const nlohmann::json room = study("--scenario room --runs 40 --seed 1", "readme-mc-room");
  EXPECT_EQ(room["cmpcc"]["successes"], 36);
  EXPECT_EQ(room["tracking"]["successes"], 0);
  expectRateInside(room["cmpcc"], 0.915);   // README: 91.5 %
  expectRateInside(room["tracking"], 0.0);  // README: 0 %
  const nlohmann::json no_tube =
      study("--scenario room --runs 40 --seed 1 --no-tube", "readme-mc-room-no-tube");
  EXPECT_EQ(no_tube["cmpcc"]["successes"], 0);
  expectRateInside(no_tube["cmpcc"], 0.005);  // README: 0.5 %
  const nlohmann::json eight =
      study("--scenario figure-eight --runs 40 --seed 1", "readme-mc-figure-eight");
  EXPECT_EQ(eight["cmpcc"]["successes"], 26);
  EXPECT_EQ(eight["tracking"]["successes"], 4);
  expectRateInside(eight["cmpcc"], 0.715);    // README: 71.5 %
  expectRateInside(eight["tracking"], 0.15);  // README: 15.0 %
}

}  // namespace
}  // namespace cmpcc::test

namespace cmpcc::test {
namespace {

// The obstacle study (docs/decisions.md, "Obstacle studies"): the first 10 runs of the 200-run
// `forest-crossing` studies. A ball not in the map crosses the track in every run: the baseline
// collides in all of them, CMPCC on the global corridor in all but one (a fast ball gone before
// the vehicle arrives), CMPCC on the local corridor (intersected) in 4. Exact counts: the study
// is the same bits on every run.
TEST(ReadmeClaims, PinnedObstacleStudyOfForestCrossing) {
  if (kSanitizedBuild) GTEST_SKIP() << "pinned Release numbers, 40 flights";
  const nlohmann::json local =
      study("--scenario forest-crossing --runs 10 --seed 1 --corridor-source 2",
            "readme-mc-crossing-local");
  EXPECT_EQ(local["cmpcc"]["collision_free"]["successes"], 6);
  EXPECT_EQ(local["tracking"]["collision_free"]["successes"], 0);
  EXPECT_EQ(local["cmpcc"]["successes"], 4);
  // README: 52.5 % of 200 runs collision-free.
  expectRateInside(local["cmpcc"]["collision_free"], 0.525);
  const nlohmann::json global =
      study("--scenario forest-crossing --runs 10 --seed 1", "readme-mc-crossing-global");
  EXPECT_EQ(global["cmpcc"]["collision_free"]["successes"], 1);
  EXPECT_EQ(global["tracking"]["collision_free"]["successes"], 0);
}

// The same with moving obstacles handed over (README: 78.5 % of 200 runs collision-free at
// 10 Hz): the built-in forest-crossing written as a file (`cmpcc scenario random --seed 1 --kind
// forest` and its study ranges) with `local_cloud: {moving_obstacles: true}`. Exact counts of
// the first 10 runs.
TEST(ReadmeClaims, PinnedMovingObstacleStudyOfForestCrossing) {
  if (kSanitizedBuild) GTEST_SKIP() << "pinned Release numbers, 20 flights";
  const auto scratch = scratchDirectory("readme-mc-crossing-moving");
  const std::filesystem::path file = scratch / "crossing.yaml";
  const CommandRun written =
      runCmpcc("scenario random --seed 1 --kind forest --out '" + file.string() + "'", scratch);
  ASSERT_EQ(written.exit_code, 0) << written.err;
  {
    std::ofstream out(file, std::ios::app);
    out << "montecarlo:\n  hit_impulse: off\n  wind_speed: off\n  gust_intensity: off\n"
           "  obstacle_speed: [0, 2]\nlocal_cloud:\n  moving_obstacles: true\n";
  }
  const nlohmann::json moving =
      study("--scenario '" + file.string() + "' --runs 10 --seed 1 --corridor-source 2",
            "readme-mc-crossing-moving-study");
  EXPECT_EQ(moving["cmpcc"]["collision_free"]["successes"], 8);
  EXPECT_EQ(moving["cmpcc"]["successes"], 8);
  EXPECT_EQ(moving["tracking"]["collision_free"]["successes"], 0);
  expectRateInside(moving["cmpcc"]["collision_free"], 0.785);
}

}  // namespace
}  // namespace cmpcc::test
