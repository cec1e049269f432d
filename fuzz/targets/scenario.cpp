// Fuzz target: the scenario file reader (scenario::parseScenarioFile), without planning a world
// + path (the planner is not a file loader); referenced files resolve in fuzz/referenced/.
#include "cmpcc/scenario/scenario_file.hpp"
#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return cmpcc::fuzz::loadBytes(data, size, [](const std::string& text) {
    cmpcc::scenario::parseScenarioFile(text, "fuzz.yaml", CMPCC_FUZZ_BASE_DIRECTORY);
  });
}
