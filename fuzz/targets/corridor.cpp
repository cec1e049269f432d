// Fuzz target: the corridor loader (io::parseCorridor), both formats (cmpcc-corridor and the
// authors' corridor.yaml: the loader tells them apart by content, the corpus has seeds of both).
#include "cmpcc/io/corridor_file.hpp"
#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return cmpcc::fuzz::loadBytes(
      data, size, [](const std::string& text) { cmpcc::io::parseCorridor(text, "fuzz.yaml"); });
}
