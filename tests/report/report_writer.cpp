// The report writer: what it inlines, how it escapes, and that bad input names the file and field
// and leaves no output behind.

#include "cmpcc/report/report_writer.hpp"

#include <filesystem>
#include <functional>

#include <gtest/gtest.h>

#include "cmpcc/io/load_error.hpp"
#include "report/run_fixture.hpp"

namespace cmpcc::report {
namespace {

using namespace testing;
using nlohmann::json;

const Bundle kBundle{"document.title = 'bundle';", "body { margin: 0; }"};

std::size_t countInsensitive(const std::string& text, const std::string& needle) {
  std::string lower = text;
  for (char& ch : lower) ch = static_cast<char>(std::tolower(static_cast<unsigned char>(ch)));
  std::size_t count = 0;
  for (std::size_t at = lower.find(needle); at != std::string::npos;
       at = lower.find(needle, at + 1))
    ++count;
  return count;
}

class ReportWriter : public ::testing::Test {
 protected:
  void SetUp() override {
    dir_ = makeTempDir();
    summary_ = validSummary();
    data_ = reportDataOf(20);
  }
  void TearDown() override { std::filesystem::remove_all(dir_); }

  std::string write() {
    writeRun(dir_, summary_, data_);
    return writeReport(dir_, kBundle);
  }

  // Expects writeReport to throw a LoadError whose message holds every one of `parts`, and to
  // leave no file behind.
  void expectError(const std::vector<std::string>& parts) {
    writeRun(dir_, summary_, data_);
    try {
      writeReport(dir_, kBundle);
      FAIL() << "no error";
    } catch (const io::LoadError& error) {
      const std::string message = error.what();
      for (const std::string& part : parts)
        EXPECT_NE(message.find(part), std::string::npos) << message;
    }
    EXPECT_TRUE(extraFiles(dir_).empty()) << extraFiles(dir_).front();
  }

  std::string dir_;
  json summary_;
  json data_;
};

TEST_F(ReportWriter, InlinesBundleAndDataIntoOnePage) {
  const std::string path = write();
  EXPECT_EQ(path, dir_ + "/report.html");
  const std::string html = readFile(path);
  EXPECT_EQ(html.rfind("<!DOCTYPE html>", 0), 0u);
  EXPECT_NE(html.find("<style>\nbody { margin: 0; }\n</style>"), std::string::npos);
  EXPECT_NE(html.find("<script>\ndocument.title = 'bundle';\n</script>"), std::string::npos);
  EXPECT_NE(html.find("<title>unit-test run</title>"), std::string::npos);
  // Nothing is loaded from elsewhere: the page opens offline from disk.
  EXPECT_EQ(html.find("src="), std::string::npos);
  EXPECT_EQ(html.find("href="), std::string::npos);

  const json page = embeddedJson(html);
  // The metrics table shows summary.json's numbers, so those are inlined unrounded.
  EXPECT_EQ(page["summary"], summary_);
  EXPECT_EQ(page["summary"]["cmpcc"]["rms_tracking_error_m"].get<double>(), 0.1234567891);
  EXPECT_EQ(page["data"]["controllers"]["cmpcc"]["series"],
            data_["controllers"]["cmpcc"]["series"]);
  EXPECT_EQ(page["data"]["corridor"], data_["corridor"]);
  EXPECT_EQ(page["data"]["disturbances"], data_["disturbances"]);
  EXPECT_EQ(page["source"]["run_dir"], std::filesystem::path(dir_).filename().string());
  EXPECT_TRUE(extraFiles(dir_) == std::vector<std::string>{"report.html"});
}

TEST_F(ReportWriter, SummaryKeepsItsKeyOrder) {
  writeRun(dir_, summary_, data_);
  // Keys out of alphabetical order, as a person would write them.
  writeFile(dir_ + "/summary.json", "{\"tracking\": " + summaryOf(2.0).dump() +
                                        ", \"cmpcc\": {\"zeta\": 1, " +
                                        summaryOf(1.9).dump().substr(1) + "}");
  const std::string html = readFile(writeReport(dir_, kBundle));
  const std::size_t tracking = html.find("{\"summary\":{\"tracking\":");
  EXPECT_NE(tracking, std::string::npos);
  EXPECT_NE(html.find("\"cmpcc\":{\"zeta\":1,\"completed\":true", tracking), std::string::npos);
}

TEST_F(ReportWriter, DataCannotCloseItsScriptElement) {
  data_["title"] = "</script><script>alert('x')</script> & <!-- \"quoted\"";
  data_["controllers"]["cmpcc"]["label"] = "a</SCRIPT >b";
  const std::string html = readFile(write());
  // Exactly the two real closing tags (data element, code element) remain.
  EXPECT_EQ(countInsensitive(html, "</script"), 2u);
  EXPECT_EQ(countInsensitive(html, "<!--"), 0u);
  const json page = embeddedJson(html);
  EXPECT_EQ(page["data"]["title"], data_["title"]);
  EXPECT_EQ(page["data"]["controllers"]["cmpcc"]["label"], "a</SCRIPT >b");
  EXPECT_NE(
      html.find(
          "<title>&lt;/script&gt;&lt;script&gt;alert(&#39;x&#39;)&lt;/script&gt; &amp; &lt;!-- "
          "&quot;quoted&quot;</title>"),
      std::string::npos);
}

TEST_F(ReportWriter, BundleCannotCloseItsElements) {
  writeRun(dir_, summary_, data_);
  const Bundle bundle{"var a = '</script>', b = /<\\/x/, c = \"</ScRiPt\";",
                      "a::after { content: '</style>'; }"};
  const std::string html = readFile(writeReport(dir_, bundle));
  EXPECT_EQ(countInsensitive(html, "</script"), 2u);
  EXPECT_EQ(countInsensitive(html, "</style"), 1u);
  EXPECT_NE(html.find("var a = '<\\/script>', b = /<\\/x/, c = \"<\\/ScRiPt\";"),
            std::string::npos);
  EXPECT_NE(html.find("content: '<\\/style>'"), std::string::npos);
}

TEST_F(ReportWriter, RejectsBundleWithHtmlCommentOpener) {
  writeRun(dir_, summary_, data_);
  EXPECT_THROW(writeReport(dir_, Bundle{"var s = '<!--';", ""}), std::invalid_argument);
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/report.html"));
  EXPECT_THROW(writeReport(dir_, Bundle{"", "body{}"}), std::invalid_argument);
}

TEST_F(ReportWriter, MissingInputFilesAreNamed) {
  writeFile(dir_ + "/report_data.json", data_.dump());
  try {
    writeReport(dir_, kBundle);
    FAIL() << "no error";
  } catch (const io::LoadError& error) {
    EXPECT_EQ(error.file(), dir_ + "/summary.json");
    EXPECT_NE(std::string(error.what()).find("cannot open"), std::string::npos);
  }
  std::filesystem::remove(dir_ + "/report_data.json");
  writeFile(dir_ + "/summary.json", summary_.dump());
  try {
    writeReport(dir_, kBundle);
    FAIL() << "no error";
  } catch (const io::LoadError& error) {
    EXPECT_EQ(error.file(), dir_ + "/report_data.json");
  }
  EXPECT_FALSE(std::filesystem::exists(dir_ + "/report.html"));
}

TEST_F(ReportWriter, InvalidJsonNamesTheLine) {
  writeRun(dir_, summary_, data_);
  writeFile(dir_ + "/summary.json", "{\n  \"cmpcc\": {\n    \"completed\": tru\n  }\n}\n");
  try {
    writeReport(dir_, kBundle);
    FAIL() << "no error";
  } catch (const io::LoadError& error) {
    EXPECT_EQ(error.file(), dir_ + "/summary.json");
    EXPECT_EQ(error.location(), "line 3");
  }
}

TEST_F(ReportWriter, MissingSeriesField) {
  data_["controllers"]["cmpcc"]["series"].erase("clearance");
  expectError({"report_data.json", "controllers.cmpcc.series.clearance", "missing field"});
}

TEST_F(ReportWriter, SeriesOfUnequalLength) {
  data_["controllers"]["tracking"]["series"]["x"].erase(3);
  expectError(
      {"controllers.tracking.series.x", "19 entries", "controllers.tracking.series.time has 20"});
}

TEST_F(ReportWriter, NonNumberSampleNamesIndexAndValue) {
  data_["controllers"]["cmpcc"]["series"]["y"][2] = "abc";
  expectError({"controllers.cmpcc.series.y[2]", "expected a number", "(value: '\"abc\"')"});
}

TEST_F(ReportWriter, IncompleteOptionalGroup) {
  data_["controllers"]["cmpcc"]["series"]["qw"] = json::array();
  expectError({"controllers.cmpcc.series.qx", "missing field"});
}

TEST_F(ReportWriter, OutsideFlagMustBeZeroOrOne) {
  data_["controllers"]["cmpcc"]["series"]["outside"][4] = 2;
  expectError({"controllers.cmpcc.series.outside[4]", "expected 0 or 1"});
}

TEST_F(ReportWriter, DecreasingTime) {
  data_["controllers"]["cmpcc"]["series"]["time"][7] = 0.05;
  expectError({"controllers.cmpcc.series.time[7]", "must not decrease"});
}

TEST_F(ReportWriter, FaceWithTooFewVertices) {
  data_["corridor"][0][2] = json::array({0, 0, 0, 1, 0, 0});
  expectError({"corridor[0][2]", "at least 3 vertices", "got 6 numbers"});
}

TEST_F(ReportWriter, PlanCountsMustAgree) {
  data_["controllers"]["cmpcc"]["plans"]["tubes"].erase(1);
  expectError({"controllers.cmpcc.plans.tubes", "has 1 entries"});
}

// A stage without a tube (a local-corridor step before its first cloud) is an empty polygon; a
// polygon of one or two vertices is still an error.
TEST_F(ReportWriter, PlanStageWithoutATubeIsAnEmptyPolygon) {
  json& stages = data_["controllers"]["cmpcc"]["plans"]["tubes"][0];
  ASSERT_FALSE(stages.empty());
  stages[0] = json::array();
  EXPECT_NO_THROW(write());
  std::filesystem::remove(dir_ + "/report.html");
  stages[0] = json::array({0, 0, 0, 1, 0, 0});
  expectError({"controllers.cmpcc.plans.tubes[0][0]", "at least 3 vertices", "got 6 numbers"});
}

TEST_F(ReportWriter, FanRegionAndDisturbanceFieldsAreCheckedByTheirDescription) {
  data_["disturbances"]["fans"][0]["cone"] = data_["disturbances"]["fans"][0]["box"];
  expectError({"disturbances.fans[0].cone", "unknown field"});
  data_["disturbances"]["fans"][0].erase("cone");
  data_["disturbances"]["fans"][0].erase("box");
  expectError({"disturbances.fans[0]", "\"box\" or \"cylinder\""});
  data_["disturbances"]["fans"][0]["cylinder"] = {
      {"point", {0, 0, 0}}, {"direction", {0, 0, 1}}, {"radius", 0.5}, {"length", 0.0}};
  expectError({"disturbances.fans[0].cylinder.length", "0 is not > 0"});
  data_["disturbances"]["fans"][0]["cylinder"]["length"] = 2.0;
  data_["disturbances"]["impulses"][0]["force"] = {0, -2000, 0};
  expectError({"disturbances.impulses[0].force", "0,-2000,0 is not in [-1000, 1000] (y)"});
  data_["disturbances"]["impulses"][0]["force"] = {0, -10, 0};
  data_["disturbances"]["impulses"][0].erase("start");
  expectError({"disturbances.impulses[0].start", "missing field"});
  data_["disturbances"]["impulses"][0]["start"] = 0.5;
  data_["disturbances"]["gusts"] = {{{"intensity", 0.4}, {"correlation_time", -1}}};
  expectError({"disturbances.gusts[0].correlation_time", "-1 is not > 0"});
}

TEST_F(ReportWriter, WrongFormatOrVersion) {
  data_["version"] = 1;
  expectError({"report_data.json: version", "unsupported version"});
  data_["version"] = 2;
  data_["format"] = "something-else";
  expectError({"report_data.json: format"});
}

TEST_F(ReportWriter, SummaryFieldsAreChecked) {
  summary_["cmpcc"]["solve_us"].erase("p99");
  expectError({"summary.json: cmpcc.solve_us.p99: missing field"});
  summary_ = validSummary();
  summary_["tracking"]["corridor_exits"] = 1.5;
  expectError({"summary.json: tracking.corridor_exits", "non-negative integer"});
  summary_ = validSummary();
  summary_["cmpcc"]["completed"] = "yes";
  expectError({"cmpcc.completed", "true or false"});
}

TEST_F(ReportWriter, ControllersMustMatch) {
  summary_.erase("tracking");
  expectError({"summary.json: tracking: missing", "report_data.json has controller 'tracking'"});
  summary_ = validSummary();
  summary_["other"] = summaryOf(1.0);
  expectError({"report_data.json: controllers.other: missing"});
}

TEST_F(ReportWriter, FailedRewriteKeepsThePreviousReport) {
  const std::string path = write();
  const std::string before = readFile(path);
  data_["reference"].erase("z");
  writeRun(dir_, summary_, data_);
  EXPECT_THROW(writeReport(dir_, kBundle), io::LoadError);
  EXPECT_EQ(readFile(path), before);
  EXPECT_TRUE(extraFiles(dir_) == std::vector<std::string>{"report.html"});
}

TEST_F(ReportWriter, UnwritableDirectoryIsAnErrorWithoutOutput) {
  writeRun(dir_, summary_, data_);
  std::filesystem::create_directory(dir_ + "/report.html");  // rename onto a directory fails
  EXPECT_THROW(writeReport(dir_, kBundle), std::runtime_error);
  EXPECT_TRUE(std::filesystem::is_directory(dir_ + "/report.html"));
  EXPECT_TRUE(extraFiles(dir_) == std::vector<std::string>{"report.html"});
}

}  // namespace
}  // namespace cmpcc::report
