#include <gtest/gtest.h>

#include <cmath>
#include <vector>

#include "dep/core/rng.h"

namespace dep {
namespace {

TEST(Rng, SameSeedSameSequence) {
  Rng a(42);
  Rng b(42);
  for (int i = 0; i < 1000; ++i) EXPECT_EQ(a.nextU64(), b.nextU64());
}

TEST(Rng, DifferentSeedsDiffer) {
  Rng a(1);
  Rng b(2);
  int equal = 0;
  for (int i = 0; i < 100; ++i) equal += a.nextU64() == b.nextU64() ? 1 : 0;
  EXPECT_EQ(equal, 0);
}

TEST(Rng, ForkDependsOnSeedAndStreamOnly) {
  Rng a(7);
  Rng b(7);
  for (int i = 0; i < 10; ++i) b.nextU64();
  Rng fa = a.fork(3);
  Rng fb = b.fork(3);
  EXPECT_EQ(fa.nextU64(), fb.nextU64());
  EXPECT_NE(a.fork(3).nextU64(), a.fork(4).nextU64());
}

TEST(Rng, UniformMomentsAndRange) {
  Rng r(123);
  double sum = 0.0;
  double sum2 = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double u = r.uniform();
    ASSERT_GE(u, 0.0);
    ASSERT_LT(u, 1.0);
    sum += u;
    sum2 += u * u;
  }
  EXPECT_NEAR(sum / n, 0.5, 0.005);
  EXPECT_NEAR(sum2 / n - 0.25, 1.0 / 12.0, 0.003);
}

TEST(Rng, NormalMoments) {
  Rng r(9);
  double sum = 0.0;
  double sum2 = 0.0;
  const int n = 200000;
  for (int i = 0; i < n; ++i) {
    const double x = r.normal(2.0, 0.5);
    sum += x;
    sum2 += x * x;
  }
  const double mean = sum / n;
  EXPECT_NEAR(mean, 2.0, 0.01);
  EXPECT_NEAR(std::sqrt(sum2 / n - mean * mean), 0.5, 0.01);
}

TEST(Rng, UniformIndexCoversAllValues) {
  Rng r(5);
  std::vector<int> hist(7, 0);
  for (int i = 0; i < 7000; ++i) ++hist[r.uniformIndex(7)];
  for (int h : hist) EXPECT_GT(h, 800);
}

}  // namespace
}  // namespace dep
