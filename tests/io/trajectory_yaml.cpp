#include "cmpcc/io/trajectory_yaml.hpp"

#include <gtest/gtest.h>

#include <sstream>

#include "cmpcc/io/load_error.hpp"
#include "io/trajectory_error_check.hpp"
#include "io/trajectory_test_files.hpp"
#include "trajectory/test_curves.hpp"

namespace cmpcc {
namespace {

using test::expectLoadError;

class TrajectoryYaml : public test::TrajectoryFiles {};

const char* const kSmall = R"(# a quarter-second climb, then a straight
format: cmpcc-trajectory
version: 1
topology: open
start_time: 2.5
segments:
  - duration: 0.25
    x: [0.0, 1.0]
    y: [0.0, 0.0, 2.0]
    z: [1.0, 0.0, 0.0, 4.0]
  - duration: 1
    x: [0.25, 1.0]
    y: [0.125, 1.0]
    z: [1.0625, 0.75]
)";

TEST_F(TrajectoryYaml, ReadsTheDocumentedExample) {
  const Trajectory t = io::loadTrajectoryYaml(write("small.yaml", kSmall));
  EXPECT_FALSE(t.isClosed());
  EXPECT_EQ(t.startTime(), 2.5);
  EXPECT_EQ(t.endTime(), 3.75);
  ASSERT_EQ(t.segmentCount(), 2u);
  // Axes of different lengths: the missing high powers are zero.
  EXPECT_EQ(t.segment(0).coefficients.cols(), 4);
  EXPECT_EQ(t.segment(0).coefficients(0, 3), 0.0);
  // s = 0.25 at the end of the first piece: (0.25, 2 s^2, 1 + 4 s^3).
  EXPECT_EQ(t.position(2.75), Eigen::Vector3d(0.25, 0.125, 1.0625));
  EXPECT_EQ(t.position(3.75), Eigen::Vector3d(1.25, 1.125, 1.8125));
}

TEST_F(TrajectoryYaml, SavedFilesLoadBackBitIdentical) {
  for (const Trajectory& original : {test::figureEightTrajectory(), test::Hairpin::trajectory(),
                                     io::parseTrajectoryYaml(kSmall, "small")}) {
    std::ostringstream out;
    io::saveTrajectoryYaml(out, original);
    const Trajectory copy = io::parseTrajectoryYaml(out.str(), "copy");
    EXPECT_EQ(copy.topology(), original.topology());
    EXPECT_EQ(copy.startTime(), original.startTime());
    ASSERT_EQ(copy.segmentCount(), original.segmentCount());
    for (std::size_t k = 0; k < copy.segmentCount(); ++k) {
      EXPECT_EQ(copy.segment(k).duration, original.segment(k).duration);
      EXPECT_EQ(copy.segment(k).coefficients, original.segment(k).coefficients) << k;
    }
    EXPECT_EQ(copy.breakpoints(), original.breakpoints());
  }
}

// Replaces the first occurrence of `from` in the small example.
std::string edited(const std::string& from, const std::string& to) {
  std::string text = kSmall;
  const auto at = text.find(from);
  EXPECT_NE(at, std::string::npos) << from;
  return text.replace(at, from.size(), to);
}

TEST_F(TrajectoryYaml, BadFilesGiveOneClearError) {
  struct Case {
    const char* name;
    std::string text;
    const char* location;
    const char* message;
    const char* value;
  };
  const std::vector<Case> cases = {
      {"empty", "", "", "file is empty", ""},
      {"comments_only", "# nothing here\n", "", "file is empty", ""},
      {"syntax", "format: [cmpcc-trajectory\n", "line 2", "not valid YAML", ""},
      {"not_a_map", "- 1\n- 2\n", "line 1, top level", "expected a mapping, got a sequence",
       "[1, 2]"},
      {"format", edited("cmpcc-trajectory", "other"), "line 2, format",
       "expected 'cmpcc-trajectory'", "other"},
      {"no_format", edited("format: cmpcc-trajectory\n", ""), "format", "missing field", ""},
      {"version", edited("version: 1", "version: 2"), "line 3, version", "unsupported version",
       "2"},
      {"topology", edited("topology: open", "topology: loop"), "line 4, topology",
       "expected 'open' or 'closed'", "loop"},
      {"start_time", edited("start_time: 2.5", "start_time: .inf"), "line 5, start_time",
       "not a finite number", ".inf"},
      {"unknown_top", edited("start_time", "start_tme"), "line 5, start_tme", "unknown field",
       "start_tme"},
      {"no_segments", edited("segments:", "segment:"), "segment", "unknown field", "segment"},
      {"empty_segments", "format: cmpcc-trajectory\nversion: 1\ntopology: open\nsegments: []\n",
       "line 4, segments", "no segments", ""},
      {"segments_scalar", "format: cmpcc-trajectory\nversion: 1\ntopology: open\nsegments: 3\n",
       "line 4, segments", "expected a list", "3"},
      {"zero_duration", edited("duration: 1", "duration: 0"), "line 11, segments[1].duration",
       "must be positive", "0"},
      {"negative_duration", edited("duration: 0.25", "duration: -0.25"),
       "line 7, segments[0].duration", "must be positive", "-0.25"},
      {"duration_type", edited("duration: 1", "duration: one"), "line 11, segments[1].duration",
       "not a number", "one"},
      {"duration_list", edited("duration: 1", "duration: [1]"), "line 11, segments[1].duration",
       "expected a number, got a sequence", "[1]"},
      {"nan", edited("[0.0, 0.0, 2.0]", "[0.0, .nan, 2.0]"), "line 9, segments[0].y[1]",
       "not a finite number", ".nan"},
      {"inf", edited("[0.25, 1.0]", "[0.25, -inf]"), "line 12, segments[1].x[1]",
       "not a finite number", "-inf"},
      {"coefficient_type", edited("[0.25, 1.0]", "[0.25, 1.0x]"), "line 12, segments[1].x[1]",
       "not a number", "1.0x"},
      {"axis_scalar", edited("z: [1.0625, 0.75]", "z: 1.0625"), "line 14, segments[1].z",
       "expected a list", "1.0625"},
      {"axis_empty", edited("z: [1.0625, 0.75]", "z: []"), "line 14, segments[1].z",
       "no coefficients", ""},
      {"missing_axis", edited("    z: [1.0625, 0.75]\n", ""), "segments[1].z", "missing field", ""},
      {"unknown_segment_field", edited("duration: 1", "durations: 1"),
       "line 11, segments[1].durations", "unknown field", "durations"},
      {"not_closed", edited("topology: open", "topology: closed"), "segments",
       "closed lap does not join", ""},
  };
  for (const Case& c : cases) {
    SCOPED_TRACE(c.name);
    const std::string file = write(std::string(c.name) + ".yaml", c.text);
    expectLoadError([&] { io::loadTrajectoryYaml(file); }, file, c.location, c.message, c.value);
  }
  const std::string missing = path("missing.yaml");
  expectLoadError([&] { io::loadTrajectoryYaml(missing); }, missing, "",
                  "cannot open the file (no such file)", "");
}

}  // namespace
}  // namespace cmpcc
