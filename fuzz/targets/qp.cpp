// Fuzz target: the exported-QP text reader (io::parseQp).
#include "cmpcc/io/qp_export.hpp"
#include "fuzz_target.hpp"

extern "C" int LLVMFuzzerTestOneInput(const std::uint8_t* data, std::size_t size) {
  return cmpcc::fuzz::loadBytes(
      data, size, [](const std::string& text) { cmpcc::io::parseQp(text, "fuzz.qp"); });
}
