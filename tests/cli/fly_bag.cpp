// `cmpcc fly --bag`: the bag of a short flight read back by ROS's own Python reader (Debian's
// python3-rosbag, found at configure time) and `rosbag info`, the same flight giving the same
// bytes, and a bad path refused before the flight.

#include <gtest/gtest.h>

#include <filesystem>
#include <string>

#include "cli/cli_test_support.hpp"

namespace cmpcc {
namespace {

using test::readFile;
using test::runCmpcc;
using test::scratchDirectory;

std::string quote(const std::filesystem::path& path) { return "'" + path.string() + "'"; }

// Long enough for two chunks (about 1.1 kB of messages per command tick, 768 KiB a chunk).
const std::string kFlight = "fly --scenario figure-eight-calm --duration 8 --no-undisturbed";

TEST(FlyBag, RosbagReadsEveryTopicAsTheLogHasItAndTheBytesRepeat) {
  const auto scratch = scratchDirectory("fly_bag");
  const auto bag = scratch / "flight.bag";
  const test::CommandRun run =
      runCmpcc(kFlight + " --out " + quote(scratch / "run") + " --bag " + quote(bag), scratch);
  ASSERT_EQ(run.exit_code, 0) << run.err;
  EXPECT_NE(run.out.find("bag: " + bag.string()), std::string::npos) << run.out;
  ASSERT_TRUE(std::filesystem::exists(bag));
  EXPECT_FALSE(std::filesystem::exists(bag.string() + ".partial"));

  // Same flight, same bytes; a bag named inside the --out folder is written with the folder.
  const auto again = scratch / "again" / "flight.bag";
  ASSERT_EQ(
      runCmpcc(kFlight + " --out " + quote(scratch / "again") + " --bag " + quote(again), scratch)
          .exit_code,
      0);
  EXPECT_EQ(readFile(again), readFile(bag));

  if (std::string(CMPCC_ROSBAG_PYTHON).empty()) {
    GTEST_SKIP() << "python3-rosbag is not importable by /usr/bin/python3 (checked at configure "
                    "time): the bag was written but not read back by ROS";
  }
  const std::string check =
      std::string(CMPCC_ROSBAG_PYTHON) + " " +
      quote(std::string(CMPCC_SOURCE_DIR) + "/tests/cli/check_flight_bag.py") + " " + quote(bag) +
      " " + quote(scratch / "run") + " cmpcc " + quote(std::string(CMPCC_ROSBAG_TOOL));
  const std::string output = (scratch / "check.txt").string();
  const int status = std::system((check + " >'" + output + "' 2>&1").c_str());
  EXPECT_EQ(status, 0) << readFile(output);
  EXPECT_NE(readFile(output).find("in 2 chunk(s)"), std::string::npos) << readFile(output);
}

TEST(FlyBag, TheBaselineAloneGivesItsFlightWithoutPlans) {
  const auto scratch = scratchDirectory("fly_bag_tracking");
  const auto bag = scratch / "tracking.bag";
  ASSERT_EQ(runCmpcc("fly --scenario figure-eight-calm --duration 2 --controller tracking --out " +
                         quote(scratch / "run") + " --bag " + quote(bag),
                     scratch)
                .exit_code,
            0);
  if (std::string(CMPCC_ROSBAG_PYTHON).empty()) {
    GTEST_SKIP() << "python3-rosbag is not importable by /usr/bin/python3 (checked at configure "
                    "time)";
  }
  const std::string check =
      std::string(CMPCC_ROSBAG_PYTHON) + " " +
      quote(std::string(CMPCC_SOURCE_DIR) + "/tests/cli/check_flight_bag.py") + " " + quote(bag) +
      " " + quote(scratch / "run") + " tracking " + quote(std::string(CMPCC_ROSBAG_TOOL));
  const std::string output = (scratch / "check.txt").string();
  EXPECT_EQ(std::system((check + " >'" + output + "' 2>&1").c_str()), 0) << readFile(output);
}

TEST(FlyBag, ABadPathExits2NamingTheOptionAndWritesNothing) {
  const auto scratch = scratchDirectory("fly_bag_bad");
  const auto out = scratch / "run";
  for (const std::filesystem::path& bad :
       {scratch / "missing" / "flight.bag", scratch, scratch / "flight.bag" / ""}) {
    const test::CommandRun run =
        runCmpcc(kFlight + " --out " + quote(out) + " --bag " + quote(bad), scratch);
    EXPECT_EQ(run.exit_code, 2) << bad;
    EXPECT_NE(run.err.find("--bag"), std::string::npos) << run.err;
    EXPECT_NE(run.err.find(bad.string()), std::string::npos) << run.err;
    EXPECT_FALSE(std::filesystem::exists(out)) << bad;
    EXPECT_FALSE(std::filesystem::exists(scratch / "missing"));
    EXPECT_TRUE(run.out.find("rms tracking error") == std::string::npos) << "flew anyway";
  }
}

}  // namespace
}  // namespace cmpcc
