// Fuzz target: the sampled trajectory CSV loader (io::parseTrajectoryCsv), open and closed.
#include "cmpcc/io/trajectory_csv.hpp"
#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return cmpcc::fuzz::loadBytes(
      data, size, [](const std::string& text) { cmpcc::io::parseTrajectoryCsv(text, "fuzz.csv"); });
}
