#pragma once
/// @file The one source of randomness in DEP: an explicitly seeded generator.

#include <cstdint>

namespace dep {

/// Seeded pseudo-random generator (xoshiro256** seeded by splitmix64). Every random draw in DEP
/// comes from an Rng passed in explicitly; there is no global generator. The distributions are
/// implemented here (not std::*_distribution) so a seed gives the same numbers with every standard
/// library. Not thread-safe: give each thread its own `fork()`.
class Rng {
 public:
  explicit Rng(std::uint64_t seed);

  /// A statistically independent generator for sub-stream `stream`, derived from this generator's
  /// seed only (not its state), so forks are stable no matter how many draws were made before.
  [[nodiscard]] Rng fork(std::uint64_t stream) const;

  /// The seed this generator was created with.
  [[nodiscard]] std::uint64_t seed() const { return seed_; }

  /// Next raw 64-bit value. Inline, as the draws below: samplers call them in tight loops.
  std::uint64_t nextU64() {
    const std::uint64_t result = rotl(s_[1] * 5, 7) * 9;
    const std::uint64_t t = s_[1] << 17;
    s_[2] ^= s_[0];
    s_[3] ^= s_[1];
    s_[1] ^= s_[2];
    s_[0] ^= s_[3];
    s_[2] ^= t;
    s_[3] = rotl(s_[3], 45);
    return result;
  }
  /// Uniform in [0, 1).
  double uniform() { return static_cast<double>(nextU64() >> 11) * 0x1.0p-53; }
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi) { return lo + (hi - lo) * uniform(); }
  /// Uniform integer in [0, n); n must be > 0.
  std::uint64_t uniformIndex(std::uint64_t n);
  /// Standard normal draw scaled: mean + stddev * N(0,1) (Marsaglia polar method).
  double normal(double mean, double stddev);

 private:
  static std::uint64_t rotl(std::uint64_t x, int k) { return (x << k) | (x >> (64 - k)); }

  std::uint64_t seed_;
  std::uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace dep
