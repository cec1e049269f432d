#pragma once
// A small valid run directory (summary.json + report_data.json, docs/report.md) built in a fresh
// temporary folder, for the report writer's tests to break one field at a time.

#include <cstdlib>
#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include <nlohmann/json.hpp>

namespace cmpcc::report::testing {

using nlohmann::json;

inline std::string makeTempDir() {
  std::string pattern = (std::filesystem::temp_directory_path() / "cmpcc-report-XXXXXX").string();
  std::vector<char> buffer(pattern.begin(), pattern.end());
  buffer.push_back('\0');
  if (::mkdtemp(buffer.data()) == nullptr) throw std::runtime_error("mkdtemp failed");
  return buffer.data();
}

inline std::string readFile(const std::string& path) {
  std::ifstream in(path, std::ios::binary);
  std::ostringstream text;
  text << in.rdbuf();
  return text.str();
}

inline void writeFile(const std::string& path, const std::string& text) {
  std::ofstream out(path, std::ios::binary);
  out << text;
}

/// Summary metrics of one controller, as `cmpcc fly` writes them.
inline json summaryOf(double flight_time) {
  return {{"completed", true},
          {"flight_time_s", flight_time},
          {"reference_duration_s", 2.0},
          {"rms_tracking_error_m", 0.1234567891},
          {"max_tracking_error_m", 0.3},
          {"min_clearance_m", -0.05},
          {"corridor_exits", 1},
          {"time_outside_s", 0.2},
          {"solve_us", {{"median", 512.5}, {"p99", 900}, {"max", 1200.25}}},
          {"fallbacks", 0}};
}

/// A controller's series of n samples at 0.1 s, outside the corridor on samples [3, 5).
inline json seriesOf(std::size_t n) {
  json s;
  for (const char* key : {"time", "x", "y", "z", "tracking_error", "clearance", "outside"})
    s[key] = json::array();
  for (std::size_t i = 0; i < n; ++i) {
    // Exact quotients: values with at most 6 significant digits pass the writer's rounding as
    // they are, so tests can compare what is inlined with what was written.
    const double t = static_cast<double>(i) / 10.0;
    s["time"].push_back(t);
    s["x"].push_back(t);
    s["y"].push_back(static_cast<double>(i) / 20.0);
    s["z"].push_back(1.5);
    s["tracking_error"].push_back(static_cast<double>(i % 7) / 100.0);
    const bool out = i >= 3 && i < 5;
    s["clearance"].push_back(out ? -0.05 : 0.2);
    s["outside"].push_back(out ? 1 : 0);
  }
  return s;
}

inline json reportDataOf(std::size_t n) {
  const json box_face = {0, 0, 0, 1, 0, 0, 1, 1, 0, 0, 1, 0};
  return {
      {"format", "cmpcc-report-data"},
      {"version", 2},
      {"title", "unit-test run"},
      {"reference",
       {{"t", {0.0, 1.0, 2.0}}, {"x", {0.0, 1.0, 2.0}}, {"y", {0, 0, 0}}, {"z", {1.5, 1.5, 1.5}}}},
      {"corridor", json::array({json::array({box_face, box_face, box_face, box_face})})},
      {"disturbances",
       {{"impulses",
         {{{"start", 0.5}, {"duration", 0.1}, {"point", {0.5, 0, 1.5}}, {"force", {0, -10, 0}}}}},
        {"fans", {{{"box", {{"min", {0, 0, 0}}, {"max", {1, 1, 1}}}}, {"wind", {0, 3, 0}}}}}}},
      {"controllers",
       {{"cmpcc",
         {{"label", "CMPCC"},
          {"series", seriesOf(n)},
          {"plans",
           {{"time", {0.0, 0.5}},
            {"horizon", {{0, 0, 1.5, 0.1, 0, 1.5}, {0.5, 0, 1.5, 0.6, 0, 1.5}}},
            {"tubes", {{{0, 0, 1, 0, 1, 1, 0, 1, 2}}, {{0.5, 0, 1, 0.5, 1, 1, 0.5, 1, 2}}}}}}}},
        {"tracking", {{"series", seriesOf(n)}}}}}};
}

/// Writes a valid run into `dir`.
inline void writeRun(const std::string& dir, const json& summary, const json& data) {
  writeFile(dir + "/summary.json", summary.dump(2));
  writeFile(dir + "/report_data.json", data.dump());
}

inline json validSummary() { return {{"cmpcc", summaryOf(1.9)}, {"tracking", summaryOf(2.0)}}; }

/// The JSON inlined in a report page's <script type="application/json" id="cmpcc-report-data">.
inline json embeddedJson(const std::string& html) {
  const std::string open = "<script type=\"application/json\" id=\"cmpcc-report-data\">";
  const std::size_t begin = html.find(open);
  if (begin == std::string::npos) throw std::runtime_error("no data element");
  const std::size_t start = begin + open.size();
  const std::size_t end = html.find("</script>", start);
  return json::parse(html.substr(start, end - start));
}

/// Files in `dir` other than the run's inputs (a temporary file left behind would show here).
inline std::vector<std::string> extraFiles(const std::string& dir) {
  std::vector<std::string> names;
  for (const auto& entry : std::filesystem::directory_iterator(dir)) {
    const std::string name = entry.path().filename().string();
    if (name != "summary.json" && name != "report_data.json") names.push_back(name);
  }
  return names;
}

}  // namespace cmpcc::report::testing
