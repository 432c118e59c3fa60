// Seeded random streams. Every random step of handpose takes a seed; to keep results independent of
// the thread count, parallel work does not share one generator but derives its own stream from
// (seed, stream id), e.g. one per tree, per image or per particle:
//   Rng rng(seed, /*stream=*/tree_index);
// The generator is xoshiro256** seeded through SplitMix64, and the distributions are written here
// (not std::*_distribution, whose output differs between standard libraries), so a seed gives the
// same numbers on every platform.
#pragma once

#include <cstdint>

namespace handpose {

class Rng {
 public:
  explicit Rng(std::uint64_t seed, std::uint64_t stream = 0);

  // 64 random bits.
  std::uint64_t NextU64();
  // Uniform in [0, 1).
  double Uniform();
  // Uniform in [low, high).
  double Uniform(double low, double high);
  // Uniform integer in [0, n), n > 0, without modulo bias.
  std::uint64_t UniformIndex(std::uint64_t n);
  // Standard normal (mean 0, deviation 1), Marsaglia's polar method.
  double Normal();
  double Normal(double mean, double deviation) { return mean + deviation * Normal(); }

  // A new independent generator for sub-stream `stream` of this one's current state.
  Rng Split(std::uint64_t stream);

 private:
  std::uint64_t state_[4];
  bool has_spare_normal_ = false;
  double spare_normal_ = 0;
};

}  // namespace handpose
