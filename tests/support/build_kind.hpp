#pragma once
// Sanitizer builds check memory and undefined behaviour, not statistics: tests that repeat the
// same code over many random tracks run a few of them there (they run 5-20 times slower), and
// all of them in the normal build.

#include <cstddef>

namespace cmpcc::test {

#ifdef CMPCC_SANITIZED_BUILD
inline constexpr bool kSanitizedBuild = true;
#else
inline constexpr bool kSanitizedBuild = false;
#endif

/// Factor for a wall-clock bound: the sanitizers' instrumented code runs 5-20 times slower.
inline constexpr double kTimeScale = kSanitizedBuild ? 20.0 : 1.0;

/// `full` in a normal build, `sanitized` in a sanitizer build.
constexpr std::size_t repetitions(std::size_t full, std::size_t sanitized) {
  return kSanitizedBuild ? sanitized : full;
}

}  // namespace cmpcc::test
