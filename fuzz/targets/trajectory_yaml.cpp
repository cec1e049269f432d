// Fuzz target: the piecewise-polynomial trajectory YAML loader (io::parseTrajectoryYaml).
#include "cmpcc/io/trajectory_yaml.hpp"
#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return cmpcc::fuzz::loadBytes(data, size, [](const std::string& text) {
    cmpcc::io::parseTrajectoryYaml(text, "fuzz.yaml");
  });
}
