#pragma once
// The body of every fuzz target: the input bytes as text, handed to one loader. A loader
// rejecting the text with io::LoadError or std::invalid_argument is the correct outcome; any
// other exception escapes and libFuzzer reports it (uncaught exception: abort), as it does a
// crash, a hang (-timeout), a leak or a sanitizer report.

#include <cstddef>
#include <cstdint>
#include <stdexcept>
#include <string>

#include "cmpcc/io/load_error.hpp"

namespace cmpcc::fuzz {

template <class Load>
int loadBytes(const std::uint8_t* data, std::size_t size, Load load) {
  const std::string text(reinterpret_cast<const char*>(data), size);
  try {
    load(text);
  } catch (const io::LoadError&) {
  } catch (const std::invalid_argument&) {
  }
  return 0;
}

}  // namespace cmpcc::fuzz

// Folder the loaders resolve referenced files against (scenario and world files name other
// files): fuzz/referenced/, small files the seeds refer to.
#ifndef CMPCC_FUZZ_BASE_DIRECTORY
#define CMPCC_FUZZ_BASE_DIRECTORY ""
#endif
