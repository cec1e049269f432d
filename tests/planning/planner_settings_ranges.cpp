// Every planner setting at each end of its range (plannerSettingFields), the others at their
// defaults: `cmpcc plan` on a small random room (`cmpcc scenario random --kind room --seed 1`)
// in a child process whose peak memory (wait4's ru_maxrss) and wall time are bounded, a few
// times what was measured. The child also runs under an address-space and CPU limit, so a
// setting that runs away fails this test instead of taking the machine. And the two values
// that used to run away (dt 1e-7, max_acceleration 1e-9) are now rejected before planning:
// exit 2 naming the file, the field and the value, nothing written, in well under a second.

#include <fcntl.h>
#include <gtest/gtest.h>
#include <sys/resource.h>
#include <sys/wait.h>
#include <unistd.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <string>
#include <vector>

#include "cmpcc/core/number_text.hpp"
#include "cmpcc/planning/global_planner.hpp"
#include "support/build_kind.hpp"

namespace cmpcc {
namespace {

namespace fs = std::filesystem;

struct ChildRun {
  int exit_code = -1;  ///< -1 when killed by a signal
  double peak_mb = 0.0;
  /// CPU time (user + system): the planner's work, not the shared machine's load (wall time
  /// under a parallel study ran 25 % over the bound).
  double seconds = 0.0;
  std::string err;
};

// A sanitizer build runs 5-20 times slower and keeps shadow memory: its bounds are scaled, and
// its address space (reserved by the sanitizer in terabytes) is not limited.
constexpr double kSlower = test::kSanitizedBuild ? 20.0 : 1.0;
constexpr double kLarger = test::kSanitizedBuild ? 4.0 : 1.0;

// Runs the cmpcc executable with `arguments` (no shell), stdout and stderr to files in
// `scratch`, under a 3 GB address-space limit (not in a sanitizer build) and a CPU limit.
ChildRun runLimited(const std::vector<std::string>& arguments, const fs::path& scratch) {
  const fs::path out = scratch / "stdout.txt";
  const fs::path err = scratch / "stderr.txt";
  std::vector<std::string> words = {CMPCC_EXECUTABLE};
  words.insert(words.end(), arguments.begin(), arguments.end());
  std::vector<char*> argv;
  for (std::string& word : words) argv.push_back(word.data());
  argv.push_back(nullptr);
  const pid_t pid = fork();
  if (pid == 0) {
    const rlimit memory{3ul << 30, 3ul << 30};
    const rlim_t seconds = static_cast<rlim_t>(120 * kSlower);
    const rlimit cpu{seconds, seconds};
    if (!test::kSanitizedBuild) setrlimit(RLIMIT_AS, &memory);
    setrlimit(RLIMIT_CPU, &cpu);
    const int out_fd = open(out.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    const int err_fd = open(err.c_str(), O_WRONLY | O_CREAT | O_TRUNC, 0644);
    dup2(out_fd, 1);
    dup2(err_fd, 2);
    execv(argv[0], argv.data());
    _exit(127);
  }
  ChildRun run;
  int status = 0;
  rusage usage{};
  if (pid < 0 || wait4(pid, &status, 0, &usage) != pid) return run;
  const auto cpuSeconds = [](const timeval& value) {
    return static_cast<double>(value.tv_sec) + 1e-6 * static_cast<double>(value.tv_usec);
  };
  run.seconds = cpuSeconds(usage.ru_utime) + cpuSeconds(usage.ru_stime);
  run.exit_code = WIFEXITED(status) ? WEXITSTATUS(status) : -1;
  run.peak_mb = static_cast<double>(usage.ru_maxrss) / 1024.0;  // ru_maxrss is in KiB
  std::ifstream in(err);
  std::ostringstream text;
  text << in.rdbuf();
  run.err = text.str();
  return run;
}

// One folder per test: ctest runs the two at once.
fs::path scratchDirectory(const std::string& name) {
  const fs::path dir = fs::path(CMPCC_BINARY_DIR) / "test-scratch" / ("planner_settings_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

// The random room's scenario file with `planner: {KEY: VALUE}` in place of its own block.
// `extra`: more lines of the block ("  max_half_size: 50\n").
fs::path scenarioWith(const fs::path& scratch, const std::string& key, const std::string& value,
                      const std::string& extra = "") {
  static std::string base;
  if (base.empty()) {
    const ChildRun made = runLimited({"scenario", "random", "--kind", "room", "--seed", "1",
                                      "--out", (scratch / "room.yaml").string()},
                                     scratch);
    EXPECT_EQ(made.exit_code, 0) << made.err;
    std::ifstream in(scratch / "room.yaml");
    std::string line;
    bool in_planner = false;
    while (std::getline(in, line)) {
      // Drop the file's own planner: block (its indented lines), if any.
      if (line.rfind("planner:", 0) == 0) {
        in_planner = true;
        continue;
      }
      if (in_planner && !line.empty() && line[0] == ' ') continue;
      in_planner = false;
      base += line + "\n";
    }
  }
  const fs::path file = scratch / (key + "_" + value + ".yaml");
  std::ofstream(file) << base << "planner:\n  " << key << ": " << value << "\n" << extra;
  return file;
}

TEST(PlannerSettingRanges, EachEndOfEachRangePlansWithinMemoryAndTime) {
  const fs::path scratch = scratchDirectory("ends");
  // The defaults first: what the ends are compared with in the log.
  const fs::path defaults = scenarioWith(scratch, "dt", "0.02");
  const ChildRun reference = runLimited(
      {"plan", "--scenario", defaults.string(), "--out", (scratch / "default").string()}, scratch);
  ASSERT_EQ(reference.exit_code, 0) << reference.err;
  std::cout << "defaults: " << reference.peak_mb << " MB, " << reference.seconds << " s\n";
  int index = 0;
  for (const SettingField<planning::PlannerSettings>& field : planning::plannerSettingFields()) {
    const SettingDescription& setting = field.description;
    if (setting.kind != SettingKind::real) continue;  // the flag's both ends are a default
    for (const double value : {setting.lower, setting.upper}) {
      const std::string text = shortestNumberText(value);
      // min_overlap must stay below max_half_size (3 by default): its upper end with the
      // largest max_half_size.
      const bool overlap_end = std::string(setting.key) == "min_overlap" && value >= 3.0;
      const fs::path file =
          scenarioWith(scratch, setting.key, text, overlap_end ? "  max_half_size: 50\n" : "");
      const fs::path out = scratch / ("out" + std::to_string(index++));
      const ChildRun run =
          runLimited({"plan", "--scenario", file.string(), "--out", out.string()}, scratch);
      std::cout << setting.key << " = " << text << ": exit " << run.exit_code << ", " << run.peak_mb
                << " MB, " << run.seconds << " s\n";
      // Planned (0), or the planner saying why not (2): never killed by the limits.
      EXPECT_TRUE(run.exit_code == 0 || run.exit_code == 2)
          << setting.key << " = " << text << ": exit " << run.exit_code << "\n"
          << run.err;
      // The bounds: a few times the largest measured (max_acceleration = 0.1: 93 MB, 0.8 s;
      // max_speed = 0.5: 80 MB, 0.3 s; the defaults: 20 MB, 0.13 s).
      EXPECT_LT(run.peak_mb, 300.0 * kLarger) << setting.key << " = " << text;
      EXPECT_LT(run.seconds, 4.0 * kSlower) << setting.key << " = " << text;
      // A value inside its range is never refused as out of range.
      EXPECT_EQ(run.err.find("is not in"), std::string::npos) << run.err;
    }
  }
}

TEST(PlannerSettingRanges, TheValuesThatRanAwayAreRejectedBeforePlanning) {
  const fs::path scratch = scratchDirectory("rejected");
  struct Case {
    const char* key;
    const char* value;
    const char* named;  ///< the value as the message prints it
    const char* rule;
  };
  // dt 1e-7: past 8 GB in 20 s before; max_acceleration 1e-9: past 6.7 GB.
  for (const Case& c : {Case{"dt", "1e-7", "1e-07 is not in", "[0.005, 0.1]"},
                        Case{"dt", "1e-4", "1e-04 is not in", "[0.005, 0.1]"},
                        Case{"max_acceleration", "1e-9", "1e-09 is not in", "[0.1, 100]"}}) {
    const fs::path file = scenarioWith(scratch, c.key, c.value);
    const fs::path out = scratch / "rejected";
    const ChildRun run =
        runLimited({"plan", "--scenario", file.string(), "--out", out.string()}, scratch);
    EXPECT_EQ(run.exit_code, 2) << run.err;
    for (const std::string& part : {file.string(), std::string("planner.") + c.key,
                                    std::string(c.named), std::string(c.rule)}) {
      EXPECT_NE(run.err.find(part), std::string::npos) << part << " not in " << run.err;
    }
    EXPECT_FALSE(fs::exists(out)) << c.key << " = " << c.value;
    // Measured: 16 MB (reading the scenario), 0.05 s.
    EXPECT_LT(run.seconds, 1.0 * kSlower) << c.key << " = " << c.value;
    EXPECT_LT(run.peak_mb, 64.0 * kLarger) << c.key << " = " << c.value;
  }
}

}  // namespace
}  // namespace cmpcc
