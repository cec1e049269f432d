// The embedded front-end bundle and the `cmpcc report` command, in the state the build says it is
// in: CMPCC_REPORT_BUNDLE_EXPECTED comes from CMake (CMPCC_REPORT_BUNDLE,
// cmake/report_bundle.cmake): 1, report/dist is embedded byte for byte; 0, the build has no bundle
// and says how to get one.

#include "cmpcc/report/bundle.hpp"

#include <sys/wait.h>

#include <cstdio>
#include <filesystem>

#include <gtest/gtest.h>

#include "cmpcc/report/report_writer.hpp"
#include "report/run_fixture.hpp"

#ifndef CMPCC_REPORT_BUNDLE_EXPECTED
#error "CMPCC_REPORT_BUNDLE_EXPECTED must come from the build (tests/CMakeLists.txt)"
#endif

namespace cmpcc::report {
namespace {

constexpr bool kBundleExpected = CMPCC_REPORT_BUNDLE_EXPECTED != 0;

struct Result {
  int code;
  std::string output;
};

Result run(const std::string& arguments) {
  const std::string command = std::string(CMPCC_EXECUTABLE) + " " + arguments + " 2>&1";
  FILE* pipe = ::popen(command.c_str(), "r");
  if (pipe == nullptr) throw std::runtime_error("popen failed");
  std::string output;
  char buffer[4096];
  while (std::size_t n = std::fread(buffer, 1, sizeof buffer, pipe)) output.append(buffer, n);
  const int status = ::pclose(pipe);
  return {WIFEXITED(status) ? WEXITSTATUS(status) : -1, output};
}

class ReportBundle : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = testing::makeTempDir();
    testing::writeRun(dir_, testing::validSummary(), testing::reportDataOf(20));
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }
  std::string dir_;
};

TEST_F(ReportBundle, TheBuildHasTheBundleItSaysItHas) {
  ASSERT_EQ(embeddedBundleAvailable(), kBundleExpected)
      << "CMake expected " << (kBundleExpected ? "a" : "no")
      << " report bundle in this build (CMPCC_REPORT_BUNDLE; AUTO follows report/dist at "
         "configure time: re-configure after building or removing it)";
}

TEST_F(ReportBundle, EmbeddedBundleIsTheBuiltOneOrAClearError) {
  const std::string dist = std::string(CMPCC_SOURCE_DIR) + "/report/dist/";
  if (kBundleExpected) {
    ASSERT_TRUE(embeddedBundleAvailable());
    const Bundle& bundle = embeddedBundle();
    // Byte for byte what `npm run build` wrote: the embedding step runs on every build, so a
    // rebuilt bundle is re-embedded before this test is built.
    ASSERT_TRUE(std::filesystem::is_regular_file(dist + "report.js")) << dist;
    ASSERT_TRUE(std::filesystem::is_regular_file(dist + "report.css")) << dist;
    const std::string script = testing::readFile(dist + "report.js");
    ASSERT_FALSE(script.empty());
    EXPECT_EQ(bundle.script.size(), script.size());
    EXPECT_TRUE(bundle.script == script);
    EXPECT_TRUE(bundle.style == testing::readFile(dist + "report.css"));
    // The page code reads the element that the writer fills.
    EXPECT_NE(bundle.script.find("cmpcc-report-data"), std::string::npos);
    EXPECT_FALSE(bundle.style.empty());
    const std::string path = writeReport(dir_);
    EXPECT_NE(testing::readFile(path).find(bundle.script.substr(0, 200)), std::string::npos);
  } else {
    ASSERT_FALSE(embeddedBundleAvailable());
    try {
      embeddedBundle();
      FAIL() << "no error";
    } catch (const std::runtime_error& error) {
      EXPECT_NE(std::string(error.what()).find("report bundle not built: run scripts/setup.sh"),
                std::string::npos);
    }
    EXPECT_THROW(writeReport(dir_), std::runtime_error);
    EXPECT_FALSE(std::filesystem::exists(dir_ + "/report.html"));
  }
}

TEST_F(ReportBundle, CommandWritesTheReportAndPrintsItsPath) {
  const Result result = run("report " + dir_);
  if (kBundleExpected) {
    EXPECT_EQ(result.code, 0) << result.output;
    EXPECT_EQ(result.output, dir_ + "/report.html\n");
    EXPECT_TRUE(std::filesystem::is_regular_file(dir_ + "/report.html"));
  } else {
    EXPECT_EQ(result.code, 2) << result.output;
    EXPECT_NE(result.output.find("report bundle not built"), std::string::npos) << result.output;
  }
}

TEST_F(ReportBundle, CommandRejectsBadInputWithExitCode2) {
  std::filesystem::remove(dir_ + "/summary.json");
  const Result missing = run("report " + dir_);
  EXPECT_EQ(missing.code, 2);
  if (kBundleExpected) {
    EXPECT_NE(missing.output.find(dir_ + "/summary.json: cannot open"), std::string::npos)
        << missing.output;
  }
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/report.html"));
  const Result no_argument = run("report");
  EXPECT_EQ(no_argument.code, 2);
  EXPECT_NE(no_argument.output.find("RUN_DIR"), std::string::npos) << no_argument.output;
}

}  // namespace
}  // namespace cmpcc::report
