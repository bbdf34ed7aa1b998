// KdTreeNeighbors against the brute-force LinearNeighbors: identical answers (ties by id) on random
// sets, tie-heavy grids, incremental growth and removals.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <memory>
#include <numeric>
#include <stdexcept>

#include "dep/core/config_error.h"
#include "dep/core/rng.h"
#include "dep/planning/nearest_neighbors.h"

namespace dep {
namespace {

Vec3 randomPoint(Rng& rng, double lo, double hi) {
  return {rng.uniform(lo, hi), rng.uniform(lo, hi), rng.uniform(lo, hi)};
}

// Every query kind, compared between the two sets.
void expectSameAnswers(const NearestNeighbors& tree, const NearestNeighbors& oracle,
                       const Vec3& q) {
  ASSERT_EQ(tree.size(), oracle.size());
  const auto a = tree.nearest(q);
  const auto b = oracle.nearest(q);
  ASSERT_EQ(a.has_value(), b.has_value());
  if (a) {
    EXPECT_EQ(*a, *b);
  }
  for (const std::size_t k :
       {std::size_t{1}, std::size_t{2}, std::size_t{7}, std::size_t{15}, oracle.size() + 3}) {
    EXPECT_EQ(tree.kNearest(q, k), oracle.kNearest(q, k)) << "k=" << k;
  }
  for (const double r : {0.0, 0.1, 0.5, 1.0, 2.5, 100.0}) {
    EXPECT_EQ(tree.radius(q, r), oracle.radius(q, r)) << "r=" << r;
  }
}

TEST(NearestNeighbors, LinearOracleIsSortedAndComplete) {
  Rng rng(1);
  LinearNeighbors lin;
  std::vector<Vec3> pts;
  for (int i = 0; i < 200; ++i) {
    pts.push_back(randomPoint(rng, 0.0, 5.0));
    lin.add(i, pts.back());
  }
  const Vec3 q(2.0, 2.5, 1.0);
  const auto all = lin.radius(q, 1.5);
  for (std::size_t i = 1; i < all.size(); ++i) {
    EXPECT_LE(all[i - 1].distance_m, all[i].distance_m);
  }
  std::size_t inside = 0;
  for (const Vec3& p : pts) inside += (p - q).norm() <= 1.5 ? 1 : 0;
  EXPECT_EQ(all.size(), inside);
  const auto k5 = lin.kNearest(q, 5);
  ASSERT_EQ(k5.size(), 5u);
  std::vector<double> d;
  for (const Vec3& p : pts) d.push_back((p - q).norm());
  std::sort(d.begin(), d.end());
  for (int i = 0; i < 5; ++i) EXPECT_NEAR(k5[static_cast<std::size_t>(i)].distance_m, d[i], 1e-12);
}

TEST(NearestNeighbors, KdTreeMatchesLinearOnRandomPoints) {
  Rng rng(7);
  KdTreeNeighbors tree;
  LinearNeighbors lin;
  // Ids are scattered, not 0..n-1, so the id mapping is exercised.
  std::vector<PointId> ids(600);
  std::iota(ids.begin(), ids.end(), 0);
  for (std::size_t i = ids.size(); i > 1; --i) {
    std::swap(ids[i - 1], ids[rng.uniformIndex(i)]);
  }
  for (std::size_t i = 0; i < ids.size(); ++i) {
    const Vec3 p = randomPoint(rng, -5.0, 5.0);
    tree.add(ids[i] * 3 + 11, p);
    lin.add(ids[i] * 3 + 11, p);
    // Query while the dynamic index grows (its forest changes shape at powers of two).
    if (i % 37 == 0) expectSameAnswers(tree, lin, randomPoint(rng, -6.0, 6.0));
  }
  for (int q = 0; q < 200; ++q) expectSameAnswers(tree, lin, randomPoint(rng, -6.0, 6.0));
}

TEST(NearestNeighbors, TiesAreBrokenByIdIdentically) {
  // Points on an integer grid give many exactly equal distances; ids run against the grid order.
  KdTreeNeighbors tree(KdTreeParams{3});
  LinearNeighbors lin;
  PointId id = 1000;
  for (int x = 0; x < 6; ++x) {
    for (int y = 0; y < 6; ++y) {
      for (int z = 0; z < 4; ++z) {
        tree.add(id, Vec3(x, y, z));
        lin.add(id, Vec3(x, y, z));
        id -= 7;
      }
    }
  }
  // Duplicate positions too.
  tree.add(5000, Vec3(2, 2, 2));
  lin.add(5000, Vec3(2, 2, 2));
  tree.add(-5, Vec3(2, 2, 2));
  lin.add(-5, Vec3(2, 2, 2));
  for (const Vec3& q : {Vec3(2, 2, 2), Vec3(2.5, 2.5, 1.5), Vec3(0, 0, 0), Vec3(3, 2.5, 2),
                        Vec3(-1, -1, -1), Vec3(2.5, 2.5, 2.5)}) {
    expectSameAnswers(tree, lin, q);
  }
  const auto n = lin.kNearest(Vec3(2, 2, 2), 3);
  ASSERT_EQ(n.size(), 3u);
  EXPECT_EQ(n[0].id, -5);  // the smallest id among the three at distance 0
  EXPECT_DOUBLE_EQ(n[0].distance_m, 0.0);
}

TEST(NearestNeighbors, RemovalAndReAddMatchLinear) {
  Rng rng(3);
  KdTreeNeighbors tree;
  LinearNeighbors lin;
  for (PointId i = 0; i < 300; ++i) {
    const Vec3 p = randomPoint(rng, 0.0, 4.0);
    tree.add(i, p);
    lin.add(i, p);
  }
  for (PointId i = 0; i < 300; i += 3) {
    EXPECT_TRUE(tree.remove(i));
    EXPECT_TRUE(lin.remove(i));
  }
  EXPECT_FALSE(tree.remove(0));
  EXPECT_FALSE(lin.remove(0));
  EXPECT_FALSE(tree.contains(3));
  EXPECT_TRUE(tree.contains(4));
  for (int q = 0; q < 50; ++q) expectSameAnswers(tree, lin, randomPoint(rng, 0.0, 4.0));
  // Removed ids may come back with a new position.
  for (PointId i = 0; i < 300; i += 6) {
    const Vec3 p = randomPoint(rng, 0.0, 4.0);
    tree.add(i, p);
    lin.add(i, p);
    EXPECT_EQ(tree.point(i), p);
  }
  for (int q = 0; q < 50; ++q) expectSameAnswers(tree, lin, randomPoint(rng, 0.0, 4.0));
  tree.clear();
  lin.clear();
  EXPECT_TRUE(tree.empty());
  expectSameAnswers(tree, lin, Vec3::Zero());
  tree.add(1, Vec3(1, 1, 1));
  EXPECT_EQ(tree.nearest(Vec3::Zero())->id, 1);
}

TEST(NearestNeighbors, EmptySetAndBadInput) {
  std::vector<std::unique_ptr<NearestNeighbors>> sets;
  sets.push_back(std::make_unique<KdTreeNeighbors>());
  sets.push_back(std::make_unique<LinearNeighbors>());
  for (auto& nn : sets) {
    EXPECT_FALSE(nn->nearest(Vec3::Zero()).has_value());
    EXPECT_TRUE(nn->kNearest(Vec3::Zero(), 4).empty());
    EXPECT_TRUE(nn->radius(Vec3::Zero(), 10.0).empty());
    nn->add(4, Vec3(1, 2, 3));
    EXPECT_THROW(nn->add(4, Vec3(0, 0, 0)), std::invalid_argument);
    EXPECT_THROW(nn->add(5, Vec3(std::nan(""), 0, 0)), std::invalid_argument);
    EXPECT_THROW((void)nn->point(99), std::out_of_range);
    EXPECT_EQ(nn->size(), 1u);
    EXPECT_TRUE(nn->kNearest(Vec3::Zero(), 0).empty());
    EXPECT_TRUE(nn->radius(Vec3::Zero(), -1.0).empty());
    const auto n = nn->nearest(Vec3::Zero());
    ASSERT_TRUE(n.has_value());
    EXPECT_DOUBLE_EQ(n->distance_m, std::sqrt(14.0));
  }
  EXPECT_THROW(KdTreeNeighbors(KdTreeParams{0}), ConfigError);
}

}  // namespace
}  // namespace dep
