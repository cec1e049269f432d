// Fuzz target: the YAML world loader (io::parseWorld); point cloud files resolve in
// fuzz/referenced/.
#include "cmpcc/io/world_file.hpp"
#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return cmpcc::fuzz::loadBytes(data, size, [](const std::string& text) {
    cmpcc::io::parseWorld(text, "fuzz.yaml", CMPCC_FUZZ_BASE_DIRECTORY);
  });
}
