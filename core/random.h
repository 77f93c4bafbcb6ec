// Seeded random numbers that give the same bytes on every platform.
//
// std::mt19937 is portable but the std distributions are not (their algorithms
// are implementation-defined), so futureloc draws through its own. Every
// random source is a Rng derived from the configuration's seed and a stream
// name; seed 0 is a seed like any other.
#pragma once

#include <cstdint>
#include <string_view>

namespace futureloc {

// FNV-1a 64-bit hash: a stable way to turn names into stream ids.
uint64_t HashString(std::string_view text);
// Mixes a seed with a stream id (splitmix64 finaliser); Mix(s, a) != Mix(s, b) for a != b.
uint64_t MixSeed(uint64_t seed, uint64_t stream);

// xoshiro256** (Blackman and Vigna), seeded through splitmix64.
class Rng {
 public:
  explicit Rng(uint64_t seed);
  // A generator for a named sub-stream: Derive(seed, "walker/3").
  static Rng Derive(uint64_t seed, std::string_view stream);

  uint64_t NextU64();
  // Uniform in [0, 1), 53 bits.
  double Uniform();
  double Uniform(double low, double high);
  // Uniform integer in [0, n), unbiased (Lemire's method); n must be > 0.
  uint64_t UniformInt(uint64_t n);
  int64_t UniformInt(int64_t low, int64_t high_inclusive);
  // Standard normal by the Box-Muller transform (one value per call).
  double Normal();
  double Normal(double mean, double stddev);
  bool Bernoulli(double probability);
  // A new independent seed drawn from this stream.
  uint64_t NextSeed() { return NextU64(); }

 private:
  uint64_t state_[4] = {};
};

}  // namespace futureloc
