// `cmpcc scenario random --seed S [--kind forest|room|window|lap|crossing] --out FILE`: writes a
// random world + path scenario file (planning::randomWorld, the world inline) that `cmpcc plan`,
// `fly` and `check --scenario` accept. The same seed and kind give the same bytes.

#include <cerrno>
#include <cstdint>
#include <cstdio>
#include <cstdlib>
#include <exception>
#include <filesystem>
#include <fstream>
#include <iostream>
#include <limits>
#include <memory>
#include <stdexcept>
#include <string>
#include <system_error>

#include "cmpcc/planning/random_world.hpp"
#include "cmpcc/scenario/scenario_file.hpp"
#include "commands.hpp"
#include "option_checks.hpp"

namespace cmpcc::cli {
namespace {

struct RandomOptions {
  std::uint64_t seed = 0;
  std::string kind = "room";
  std::string out;
};

int writeRandom(const RandomOptions& options) {
  const std::uint64_t seed = options.seed;
  std::string text;
  if (options.kind == "crossing") {
    text = scenario::randomCrossingScenarioYaml(seed);
  } else {
    planning::WorldKind kind;
    try {
      kind = planning::parseWorldKind(options.kind);
    } catch (const std::invalid_argument&) {
      throw std::invalid_argument(
          "--kind: expected forest, room, window, lap or crossing (value: '" + options.kind + "')");
    }
    text = scenario::randomScenarioYaml(seed, kind);
  }
  // Written to a temporary name and renamed: a failed write leaves no partial file.
  const std::filesystem::path target(options.out);
  const std::filesystem::path temporary = target.string() + ".partial";
  {
    std::ofstream out(temporary, std::ios::binary);
    if (!out) throw std::runtime_error(options.out + ": cannot open for writing");
    out << text;
    out.flush();
    if (!out) {
      out.close();
      std::filesystem::remove(temporary);
      throw std::runtime_error(options.out + ": write failed");
    }
  }
  std::error_code error;
  std::filesystem::rename(temporary, target, error);
  if (error) {
    std::filesystem::remove(temporary);
    throw std::runtime_error(options.out + ": cannot write (" + error.message() + ")");
  }
  std::cout << "wrote " << options.out << " (random " << options.kind << " world, seed " << seed
            << ")\n";
  return 0;
}

}  // namespace

void addScenarioCommand(CLI::App& app, int& exit_code) {
  CLI::App* command = app.add_subcommand("scenario", "make scenario files");
  command->require_subcommand(1);
  auto options = std::make_shared<RandomOptions>();
  CLI::App* random = command->add_subcommand(
      "random",
      "write a random world + path scenario file (exit 0: written, 2: invalid input, nothing "
      "written); the same seed and kind give the same bytes");
  random->add_option("--seed", options->seed, "seed, a non-negative integer")
      ->required()
      ->check(numberIn<std::uint64_t>(0, std::numeric_limits<std::uint64_t>::max()));
  random->add_option(
      "--kind", options->kind,
      "forest, room, window, lap or crossing (a forest with a ball not in the map crossing the "
      "reference at a drawn time and speed; default room)");
  random->add_option("--out", options->out, "the scenario file to write")->required();
  random->callback([options, &exit_code] {
    try {
      exit_code = writeRandom(*options);
    } catch (const std::exception& error) {
      std::cerr << "cmpcc scenario random: error: " << error.what() << "\n";
      exit_code = 2;
    }
  });
}

}  // namespace cmpcc::cli
