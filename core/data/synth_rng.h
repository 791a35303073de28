#pragma once
// Deterministic random numbers for the synthetic data. Sample k of seed S is a pure function of (S, k):
// its generator is seeded with a hash of both (splitmix64 mixing), and every draw uses our own integer
// arithmetic (no std::*_distribution, whose results differ between standard libraries), so the same
// (S, k) gives the same sample on every platform, on any thread, in any order.

#include <cstdint>
#include <vector>

namespace prismcad {

/// splitmix64 finaliser: a bijective 64-bit mix.
inline uint64_t mix64(uint64_t x) {
  x += 0x9E3779B97F4A7C15ull;
  x = (x ^ (x >> 30)) * 0xBF58476D1CE4E5B9ull;
  x = (x ^ (x >> 27)) * 0x94D049BB133111EBull;
  return x ^ (x >> 31);
}

/// Seed of sample `index` of the stream `seed` (streams: train, validation, test; see synth.h).
inline uint64_t sample_seed(uint64_t seed, uint64_t index) { return mix64(mix64(seed) ^ mix64(index + 0x51ED27ull)); }

/// A small generator (splitmix64 sequence). Not cryptographic; plenty for geometry sampling.
class SynthRng {
 public:
  explicit SynthRng(uint64_t seed) : state_(seed) {}
  uint64_t next() {
    state_ += 0x9E3779B97F4A7C15ull;
    uint64_t z = state_;
    z = (z ^ (z >> 30)) * 0xBF58476D1CE4E5B9ull;
    z = (z ^ (z >> 27)) * 0x94D049BB133111EBull;
    return z ^ (z >> 31);
  }
  /// Uniform in [0, 1), 53 bits.
  double uniform() { return double(next() >> 11) * (1.0 / 9007199254740992.0); }
  double uniform(double a, double b) { return a + (b - a) * uniform(); }
  /// Uniform integer in [0, n) (n > 0).
  int below(int n) { return int((unsigned __int128)next() * (unsigned)n >> 64); }
  bool chance(double p) { return uniform() < p; }
  /// Index drawn with probability proportional to weights (non-negative, not all zero).
  int pick(const std::vector<double>& weights) {
    double total = 0;
    for (double w : weights) total += w;
    double u = uniform() * total;
    for (size_t i = 0; i < weights.size(); ++i) {
      if (u < weights[i]) return int(i);
      u -= weights[i];
    }
    for (size_t i = weights.size(); i-- > 0;)
      if (weights[i] > 0) return int(i);
    return 0;
  }

 private:
  uint64_t state_;
};

}  // namespace prismcad
