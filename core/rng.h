// Named random streams. Every random process in the bench owns one RandomStream, seeded from the
// scenario seed and the stream's name ("clas/common", "clas/antenna3", "mb/pair1-3/state"...), so
// adding a stream never changes the numbers of another, and nothing depends on the clock, the
// thread or the order of construction. The generator (xoshiro256++) and the normal transform are
// our own, so sequences are identical across standard libraries and compilers.
#pragma once

#include <cstdint>
#include <string_view>

namespace adt {

// 64-bit FNV-1a of a string; stable across platforms.
std::uint64_t HashName(std::string_view name);
// SplitMix64 finaliser: a well-mixed 64-bit function of x.
std::uint64_t Mix64(std::uint64_t x);
// Seed of the stream `name` under scenario seed `seed`.
std::uint64_t StreamSeed(std::uint64_t seed, std::string_view name);

class RandomStream {
 public:
  RandomStream(std::uint64_t scenario_seed, std::string_view name);
  explicit RandomStream(std::uint64_t stream_seed);

  std::uint64_t NextU64();
  // Uniform in [0, 1).
  double Uniform();
  // Uniform in [lo, hi).
  double Uniform(double lo, double hi) { return lo + (hi - lo) * Uniform(); }
  // Standard normal (Box-Muller, both values used).
  double Normal();
  double Normal(double mean, double sigma) { return mean + sigma * Normal(); }
  // Exponential with the given mean (> 0).
  double Exponential(double mean);
  // True with probability p.
  bool Bernoulli(double p) { return Uniform() < p; }
  // Uniform integer in [0, n), n > 0.
  std::uint64_t UniformInt(std::uint64_t n);

 private:
  std::uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace adt
