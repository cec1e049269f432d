#pragma once
/// @file
/// Seeded Gaussian samples that are bit-reproducible for a given seed: std::mt19937_64 (whose
/// output sequence the C++ standard fixes) and our own Box-Muller transform, because the
/// standard distributions are implementation-defined.

#include <cstdint>
#include <random>

namespace cmpcc::sim {

/// A well-mixed 64-bit seed for stream `stream` of a base seed (SplitMix64 finaliser), so that
/// independent random processes seeded from one user seed do not share sequences.
std::uint64_t deriveSeed(std::uint64_t seed, std::uint64_t stream);

/// Standard normal samples by Box-Muller on 53-bit uniforms from std::mt19937_64.
class GaussianSampler {
 public:
  explicit GaussianSampler(std::uint64_t seed);

  /// A sample of N(0, 1).
  double standard();
  /// A uniform sample in (0, 1], 53-bit resolution.
  double uniform();

 private:
  std::mt19937_64 engine_;
  double spare_ = 0.0;
  bool has_spare_ = false;
};

}  // namespace cmpcc::sim
