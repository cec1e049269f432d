// Bad input never crashes `cmpcc`: every numeric option of every command rejects NaN, infinities
// and out-of-range values, every file option rejects missing, empty, binary, truncated files
// and folders, each with exit code 2, a message naming the option (or the file) and the value,
// and no output folder left behind. The cases run in one shell script (one process start per
// case, one std::system call) to keep the test short.

#include <gtest/gtest.h>

#include <filesystem>
#include <fstream>
#include <sstream>
#include <stdexcept>
#include <string>
#include <vector>

#include "cli/cli_test_support.hpp"
#include "cmpcc/io/output_directory.hpp"
#include "support/build_kind.hpp"

namespace cmpcc {
namespace {

namespace fs = std::filesystem;
using test::readFile;
using test::scratchDirectory;

const std::string kExamples = std::string(CMPCC_SOURCE_DIR) + "/examples/";

struct Case {
  std::string arguments;
  /// Every one of these must appear in stderr.
  std::vector<std::string> expected;
  /// The --out folder the case names (must not exist afterwards), if any.
  std::string out;
};

struct Result {
  int exit_code = -1;
  std::string out;
  std::string err;
};

std::string quoted(const std::string& text) { return "'" + text + "'"; }

// Runs every case through the built executable, in one shell script.
std::vector<Result> runAll(const std::vector<Case>& cases, const fs::path& scratch) {
  std::string script = "#!/bin/sh\n";
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string stem = (scratch / std::to_string(i)).string();
    script += quoted(CMPCC_EXECUTABLE) + " " + cases[i].arguments + " >" + quoted(stem + ".out") +
              " 2>" + quoted(stem + ".err") + "; echo $? >" + quoted(stem + ".rc") + "\n";
  }
  const fs::path path = scratch / "cases.sh";
  std::ofstream(path) << script;
  const std::string command = "sh " + quoted(path.string());
  if (std::system(command.c_str()) != 0) ADD_FAILURE() << "the case script failed";
  std::vector<Result> results(cases.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const std::string stem = (scratch / std::to_string(i)).string();
    const std::string code = readFile(stem + ".rc");
    results[i].exit_code = code.empty() ? -1 : std::stoi(code);
    results[i].out = readFile(stem + ".out");
    results[i].err = readFile(stem + ".err");
  }
  return results;
}

void expectRejected(const std::vector<Case>& cases, const std::vector<Result>& results) {
  ASSERT_EQ(cases.size(), results.size());
  for (std::size_t i = 0; i < cases.size(); ++i) {
    const Case& c = cases[i];
    const Result& r = results[i];
    EXPECT_EQ(r.exit_code, 2) << "cmpcc " << c.arguments << "\nstdout: " << r.out
                              << "\nstderr: " << r.err;
    for (const std::string& part : c.expected) {
      EXPECT_NE(r.err.find(part), std::string::npos)
          << "cmpcc " << c.arguments << ": stderr lacks '" << part << "':\n"
          << r.err;
    }
    if (!c.out.empty()) {
      EXPECT_FALSE(fs::exists(c.out)) << "cmpcc " << c.arguments << " left " << c.out;
    }
  }
}

// `arguments` without the option `option` and its value (an option is given once per case).
std::string without(const std::string& arguments, const std::string& option) {
  std::istringstream words(arguments);
  std::string word;
  std::string kept;
  while (words >> word) {
    if (word == option) {
      words >> word;
      continue;
    }
    kept += (kept.empty() ? "" : " ") + word;
  }
  return kept;
}

// A numeric option: its command with otherwise valid arguments that finish fast (should the
// check fail to reject, the command runs briefly and exits 0), and the values to reject.
struct NumericOption {
  std::string command;
  std::string option;
  std::vector<std::string> out_of_range;
};

// Every numeric option of `fly` (of_fly) or of the other commands, in one script.
void checkNumericOptions(bool of_fly) {
  const fs::path scratch = scratchDirectory(of_fly ? "bad_input_fly_numbers" : "bad_input_numbers");
  const std::string files = "--reference " + kExamples + "lap_reference.yaml --corridor " +
                            kExamples + "lap_corridor.yaml";
  const std::string fly =
      "fly --scenario figure-eight-calm --controller tracking --no-undisturbed --duration 0.05";
  const std::string check = "check " + files;
  const std::string bench = "bench --steps 40 --horizons 5";
  const std::string export_qp = "export-qp " + files + " --steps 1";
  const std::string random = "scenario random";
  const std::vector<NumericOption> options = {
      {fly, "--duration", {"-1", "3601"}},
      {fly, "--laps", {"0", "101"}},
      {fly, "--rho", {"-0.001"}},
      {fly, "--horizon", {"4", "401", "20.5"}},
      {fly, "--vt-max", {"0", "-0.2"}},
      {fly, "--jerk-limit", {"0", "-8"}},
      {fly, "--observer-gain", {"0", "1.5"}},
      {fly, "--progress-rate-weight", {"-0.1"}},
      {fly, "--clock-weight", {"-1"}},
      {fly, "--tube-margin", {"-0.01", "1.5"}},
      {fly, "--tube-slack-weight", {"0"}},
      {fly, "--gust", {"-1", "101"}},
      {fly, "--wind", {"200,0,0", "1,2", "1,2,3,4"}},
      {fly, "--hit", {"0,0,0,0,-1", "1,2000,0,0,0.1", "1,2,3"}},
      {check, "--step", {"0", "-0.01"}},
      {check, "--tolerance", {"0", "-1"}},
      {check, "--margin", {"-1"}},
      {check, "--min-clearance", {"-0.1"}},
      {bench, "--horizons", {"4", "10,401", "10,nan"}},
      {bench, "--steps", {"39", "100001"}},
      {export_qp, "--every", {"0"}},
      {export_qp, "--steps", {"0", "1000001"}},
      {export_qp, "--horizon", {"4", "401"}},
      {random, "--seed", {"-1", "1.5", "18446744073709551616"}},
  };
  std::vector<Case> cases;
  for (const NumericOption& option : options) {
    if ((option.command.rfind("fly", 0) == 0) != of_fly) continue;
    std::vector<std::string> values = option.out_of_range;
    // A list option: a list of three (or five) non-finite numbers.
    const bool list = option.option == "--wind" || option.option == "--hit";
    for (const char* bad : {"nan", "inf", "-inf"}) {
      values.push_back(list ? std::string(bad) + ",0,0" + (option.option == "--hit" ? ",0,0" : "")
                            : std::string(bad));
    }
    // Under the sanitizers (every process start is slow there): one out-of-range value and NaN.
    if (test::kSanitizedBuild) values = {values.front(), values[option.out_of_range.size()]};
    for (const std::string& value : values) {
      const std::string out = (scratch / ("out" + std::to_string(cases.size()))).string();
      const bool writes = option.command.rfind("fly", 0) == 0 ||
                          option.command.rfind("export-qp", 0) == 0 ||
                          option.command.rfind("scenario", 0) == 0;
      std::string arguments =
          without(option.command, option.option) + " " + option.option + "=" + value;
      if (writes) arguments += " --out " + quoted(out);
      // A list split by CLI11 (--horizons) is checked, and named, element by element.
      const std::string named =
          option.option == "--horizons" ? value.substr(value.rfind(',') + 1) : value;
      cases.push_back({arguments, {option.option, named}, writes ? out : std::string()});
    }
  }
  // Also the seed of `fly`, an unsigned 64-bit integer (strtoull alone takes -1 as 2^64 - 1).
  for (const char* value : {"-1", "nan", "1e3"}) {
    if (of_fly) cases.push_back({fly + " --seed=" + value, {"--seed", value}, {}});
  }
  const std::vector<Result> results = runAll(cases, scratch);
  expectRejected(cases, results);
  // The message says why: the settings' rule, or what the text is not.
  for (std::size_t i = 0; i < cases.size(); ++i) {
    if (cases[i].arguments.find("--rho=-0.001") != std::string::npos) {
      EXPECT_NE(results[i].err.find("setting mpc.progress_weight"), std::string::npos)
          << results[i].err;
    }
    if (cases[i].arguments.find("--rho=nan") != std::string::npos) {
      EXPECT_NE(results[i].err.find("is not a finite number"), std::string::npos) << results[i].err;
    }
  }
}

TEST(BadInput, EveryNumericOptionOfFlyRejectsNanInfinityAndOutOfRange) {
  checkNumericOptions(true);
}

TEST(BadInput, EveryNumericOptionOfCheckBenchExportQpScenarioRejectsNanInfinityAndOutOfRange) {
  checkNumericOptions(false);
}

// Bad files of one kind, made from a valid example `valid` (truncated mid-line).
struct BadFiles {
  std::string missing, empty, binary, truncated, directory;
};

BadFiles makeBadFiles(const fs::path& scratch, const std::string& stem, const std::string& valid,
                      const std::string& extension) {
  BadFiles files;
  const auto path = [&](const std::string& kind) {
    return (scratch / (stem + "_" + kind + extension)).string();
  };
  files.missing = path("missing");
  files.empty = path("empty");
  std::ofstream(files.empty).flush();
  files.binary = path("binary");
  {
    std::ofstream binary(files.binary, std::ios::binary);
    for (int i = 0; i < 512; ++i) binary.put(static_cast<char>((i * 37 + 11) % 256));
  }
  files.truncated = path("truncated");
  const std::string text = readFile(valid);
  // Cut inside a number in the middle of the file: no format can read that as complete.
  const std::size_t middle = text.find_first_of("0123456789", text.size() / 2);
  std::ofstream(files.truncated, std::ios::binary) << text.substr(0, middle + 1) << ",";
  files.directory = path("directory");
  fs::create_directories(files.directory);
  return files;
}

// Every file option of `fly` and `check` (fly_and_check) or of the other commands.
void checkFileOptions(bool fly_and_check) {
  const fs::path scratch =
      scratchDirectory(fly_and_check ? "bad_input_fly_files" : "bad_input_files");
  const std::string reference = kExamples + "lap_reference.yaml";
  const std::string corridor = kExamples + "lap_corridor.yaml";
  const BadFiles references = makeBadFiles(scratch, "reference", reference, ".yaml");
  const BadFiles csv_references =
      makeBadFiles(scratch, "reference_csv", kExamples + "lap_reference.csv", ".csv");
  const BadFiles corridors = makeBadFiles(scratch, "corridor", corridor, ".yaml");
  const BadFiles authors_corridors =
      makeBadFiles(scratch, "authors", kExamples + "lap_corridor_authors.yaml", ".yaml");
  const BadFiles scenarios =
      makeBadFiles(scratch, "scenario", kExamples + "lap_fan_scenario.yaml", ".yaml");
  // The truncated scenario must still find its reference and corridor next to it.
  fs::copy_file(reference, scratch / "lap_reference.yaml");
  fs::copy_file(corridor, scratch / "lap_corridor.yaml");

  // `{}` stands for the bad file.
  const std::vector<std::string> commands = {
      "fly --reference {} --corridor " + corridor,
      "fly --reference " + reference + " --corridor {}",
      "fly --scenario {}",
      "check --reference {} --corridor " + corridor,
      "check --reference " + reference + " --corridor {}",
      "check --scenario {}",
      "bench --reference {} --corridor " + corridor,
      "bench --reference " + reference + " --corridor {}",
      "export-qp --reference {} --corridor " + corridor,
      "export-qp --reference " + reference + " --corridor {}",
      "plan --scenario {}",
  };
  std::vector<Case> cases;
  for (const std::string& command : commands) {
    const bool of_fly_or_check = command.rfind("fly", 0) == 0 || command.rfind("check", 0) == 0;
    if (of_fly_or_check != fly_and_check) continue;
    const bool reference_option = command.find("--reference {}") != std::string::npos;
    const bool scenario_option = command.find("--scenario {}") != std::string::npos;
    std::vector<const BadFiles*> kinds;
    if (reference_option) kinds = {&references, &csv_references};
    if (scenario_option) kinds = {&scenarios};
    if (!reference_option && !scenario_option) kinds = {&corridors, &authors_corridors};
    for (const BadFiles* kind : kinds) {
      // A second format of the same option differs only in parsing: its binary and truncated
      // files (and, under the sanitizers, only those of the first format).
      if (test::kSanitizedBuild && kind != kinds.front()) continue;
      std::vector<std::string> files = {kind->binary, kind->truncated};
      if (kind == kinds.front() && !test::kSanitizedBuild) {
        files.insert(files.end(), {kind->missing, kind->empty, kind->directory});
      }
      for (const std::string& file : files) {
        std::string arguments = command;
        arguments.replace(arguments.find("{}"), 2, quoted(file));
        const std::string out = (scratch / ("out" + std::to_string(cases.size()))).string();
        const bool writes = command.rfind("bench", 0) != 0 && command.rfind("check", 0) != 0;
        if (writes) arguments += " --out " + quoted(out);
        cases.push_back({arguments, {file}, writes ? out : std::string()});
      }
    }
  }
  // `cmpcc report RUN_DIR`: a missing folder, and run folders whose summary.json is empty,
  // binary, truncated or a folder (a build without the report bundle says so first).
  const fs::path runs = scratch / "runs";
  if (CMPCC_REPORT_BUNDLE_EXPECTED && !fly_and_check) {
    cases.push_back({"report " + quoted((runs / "missing").string()), {"missing"}, {}});
    const std::string valid_summary = "{\"cmpcc\": {\"completed\": true}}";
    const std::vector<std::pair<std::string, std::string>> summaries = {
        {"empty", ""},
        {"binary", std::string("\x00\xff\x13{", 4)},
        {"truncated", valid_summary.substr(0, valid_summary.size() / 2)}};
    for (const auto& [name, content] : summaries) {
      fs::create_directories(runs / name);
      std::ofstream(runs / name / "summary.json", std::ios::binary) << content;
      cases.push_back({"report " + quoted((runs / name).string()),
                       {(runs / name / "summary.json").string()},
                       {}});
    }
    fs::create_directories(runs / "folder" / "summary.json");
    cases.push_back({"report " + quoted((runs / "folder").string()),
                     {(runs / "folder" / "summary.json").string()},
                     {}});
  }
  // An unknown scenario name that is no file either: the built-in names are listed.
  if (fly_and_check) {
    cases.push_back({"fly --scenario figure-nine --out " + quoted((scratch / "nine").string()),
                     {"figure-nine", "figure-eight", "figure-eight-calm", "room"},
                     (scratch / "nine").string()});
  } else {
    cases.push_back({"plan --scenario figure-nine --out " + quoted((scratch / "nine").string()),
                     {"figure-nine", "figure-eight"},
                     (scratch / "nine").string()});
  }
  expectRejected(cases, runAll(cases, scratch));
}

TEST(BadInput, EveryFileOptionOfFlyAndCheckRejectsMissingEmptyBinaryTruncatedAndFolders) {
  checkFileOptions(true);
}

TEST(BadInput, EveryFileOptionOfBenchExportQpPlanReportRejectsBadFiles) { checkFileOptions(false); }

TEST(BadInput, AFailedWriteLeavesNoOutputFolder) {
  const fs::path scratch = scratchDirectory("bad_input_write");
  const fs::path target = scratch / "new" / "deeper" / "run";
  EXPECT_THROW(io::writeDirectory(target.string(),
                                  [](const fs::path& folder) {
                                    // The staging folder has the final name (reports show it).
                                    EXPECT_EQ(folder.filename(), "run");
                                    std::ofstream(folder / "a.txt") << "partial";
                                    throw std::runtime_error("disk full");
                                  }),
               std::runtime_error);
  EXPECT_FALSE(fs::exists(scratch / "new"));
  EXPECT_EQ(std::distance(fs::directory_iterator(scratch), fs::directory_iterator()), 0);

  io::writeDirectory(target.string(),
                     [](const fs::path& folder) { std::ofstream(folder / "a.txt") << "done"; });
  EXPECT_EQ(readFile(target / "a.txt"), "done");
  // Nothing else next to it: the staging folder is gone.
  EXPECT_EQ(std::distance(fs::directory_iterator(target.parent_path()), fs::directory_iterator()),
            1);
  // An existing folder is written into; a failure there leaves it (and what it had).
  EXPECT_THROW(io::writeDirectory(target.string(),
                                  [](const fs::path& folder) {
                                    std::ofstream(folder / "b.txt") << "partial";
                                    throw std::runtime_error("disk full");
                                  }),
               std::runtime_error);
  EXPECT_EQ(readFile(target / "a.txt"), "done");
}

}  // namespace
}  // namespace cmpcc
