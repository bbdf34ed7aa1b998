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

  /// Next raw 64-bit value.
  std::uint64_t nextU64();
  /// Uniform in [0, 1).
  double uniform();
  /// Uniform in [lo, hi).
  double uniform(double lo, double hi);
  /// Uniform integer in [0, n); n must be > 0.
  std::uint64_t uniformIndex(std::uint64_t n);
  /// Standard normal draw scaled: mean + stddev * N(0,1) (Marsaglia polar method).
  double normal(double mean, double stddev);

 private:
  std::uint64_t seed_;
  std::uint64_t s_[4];
  bool has_spare_ = false;
  double spare_ = 0.0;
};

}  // namespace dep
