// Fuzz target: one ASCII point cloud reader (io::parsePointCloud); built once per format, the
// format given by the source name's extension CMPCC_FUZZ_CLOUD_EXTENSION (".pcd", ".ply",
// ".xyz").
#include "cmpcc/io/world_file.hpp"
#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return cmpcc::fuzz::loadBytes(data, size, [](const std::string& text) {
    cmpcc::io::parsePointCloud(text, std::string("fuzz") + CMPCC_FUZZ_CLOUD_EXTENSION);
  });
}
