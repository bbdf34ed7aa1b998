// FreeSpaceSearch against a brute-force oracle (Bellman-Ford relaxation over the same voxel
// graph) on random maps, and its stop rule, start rule and paths.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>

#include "dep/core/rng.h"
#include "dep/map/occupancy_map.h"
#include "dep/planning/collision_checker.h"
#include "dep/planning/free_space_search.h"

namespace dep {
namespace {

struct Box {
  Aabb bounds{Vec3(0, 0, 0), Vec3(4, 3, 2)};
  OccupancyMap map{OccupancyMapParams{}, bounds};
  CollisionChecker checker{map, RobotParams{}, CollisionParams{}};
  explicit Box(VoxelState all = VoxelState::kFree) {
    for (std::int64_t k = 0; k < map.range().count(); ++k) {
      (void)map.setState(map.range().fromLinear(k), all);
    }
  }
};

// Shortest distances over the same graph (fitting voxel centres, 26 steps, diagonal steps with a
// free sweep) by plain relaxation until nothing changes.
std::vector<double> oracle(const CollisionChecker& c, const Vec3& start) {
  const OccupancyMap& map = c.map();
  const VoxelBlockRange& r = map.range();
  const auto n = static_cast<std::size_t>(r.count());
  std::vector<double> d(n, std::numeric_limits<double>::infinity());
  std::vector<char> fits(n);
  for (std::size_t k = 0; k < n; ++k) {
    fits[k] = c.isFree(map.lattice().center(r.fromLinear(static_cast<std::int64_t>(k))));
  }
  const VoxelIndex s = map.lattice().indexOf(start);
  d[static_cast<std::size_t>(r.linear(s))] = (map.lattice().center(s) - start).norm();
  for (bool changed = true; changed;) {
    changed = false;
    for (std::size_t k = 0; k < n; ++k) {
      if (!std::isfinite(d[k])) continue;
      const VoxelIndex v = r.fromLinear(static_cast<std::int64_t>(k));
      for (int dz = -1; dz <= 1; ++dz) {
        for (int dy = -1; dy <= 1; ++dy) {
          for (int dx = -1; dx <= 1; ++dx) {
            const int axes = std::abs(dx) + std::abs(dy) + std::abs(dz);
            const VoxelIndex w = v + VoxelIndex(dx, dy, dz);
            if (axes == 0 || !r.contains(w)) continue;
            const auto j = static_cast<std::size_t>(r.linear(w));
            if (!fits[j]) continue;
            if (axes > 1 && !c.segmentFree(map.lattice().center(v), map.lattice().center(w))) {
              continue;
            }
            const double nd = d[k] + 0.2 * std::sqrt(static_cast<double>(axes));
            if (nd < d[j] - 1e-6) {
              d[j] = nd;
              changed = true;
            }
          }
        }
      }
    }
  }
  return d;
}

TEST(FreeSpaceSearch, DistancesMatchABruteForceOracleOnRandomMaps) {
  Rng rng(4);
  int checked = 0;
  for (int trial = 0; trial < 4; ++trial) {
    Box b;
    for (int k = 0; k < 15; ++k) {
      const Vec3 lo(rng.uniform(0.0, 3.6), rng.uniform(0.0, 2.6), rng.uniform(0.0, 1.6));
      const Vec3 hi =
          lo + Vec3(rng.uniform(0.2, 0.8), rng.uniform(0.2, 0.8), rng.uniform(0.2, 1.0));
      const VoxelBlockRange& r = b.map.range();
      for (std::int64_t i = 0; i < r.count(); ++i) {
        const Vec3 c = b.map.lattice().center(r.fromLinear(i));
        // The start's surroundings stay free.
        if ((c - Vec3(0.5, 0.5, 1.1)).cwiseAbs().maxCoeff() < 0.45) continue;
        if ((c.array() >= lo.array()).all() && (c.array() <= hi.array()).all()) {
          (void)b.map.setState(r.fromLinear(i), rng.uniform(0.0, 1.0) < 0.5 ? VoxelState::kOccupied
                                                                            : VoxelState::kUnknown);
        }
      }
    }
    Vec3 start(0.5, 0.5, 1.1);
    ASSERT_TRUE(b.checker.isFree(start));
    const FreeSpaceSearch search(b.checker, start);
    const std::vector<double> truth = oracle(b.checker, start);
    int reached = 0;
    for (std::int64_t k = 0; k < b.map.range().count(); ++k) {
      const VoxelIndex v = b.map.range().fromLinear(k);
      const double t = truth[static_cast<std::size_t>(k)];
      ASSERT_EQ(search.reached(v), std::isfinite(t)) << v.transpose();
      if (!std::isfinite(t)) continue;
      ++reached;
      EXPECT_NEAR(search.distance_m(v), t, 1e-4) << v.transpose();
      // The path's steps are free sweeps and add up to the distance.
      const auto path = search.pathTo(v);
      double length = 0.0;
      for (std::size_t i = 1; i < path.size(); ++i) {
        length += (path[i] - path[i - 1]).norm();
        if (i >= 2) {
          EXPECT_TRUE(b.checker.segmentFree(path[i - 1], path[i]));
        }
      }
      EXPECT_NEAR(length, t, 1e-4);
    }
    EXPECT_GT(reached, 50) << trial;
    ++checked;
  }
  EXPECT_EQ(checked, 4);
}

TEST(FreeSpaceSearch, ADiagonalStepNeedsItsWholeSweepFree) {
  Box b;
  // With a 0.05 m margin (box 0.5 x 0.5 x 0.4 m), one occupied voxel that neither the box at
  // (1.1, 1.1) nor at (1.3, 1.3) touches, but the box swept between them does: the diagonal step
  // is not taken, two face steps round it are.
  const CollisionChecker checker(b.map, RobotParams{}, CollisionParams{0.05, 0.0});
  (void)b.map.setState(b.map.lattice().indexOf(Vec3(1.5, 0.9, 1.1)), VoxelState::kOccupied);
  const Vec3 a(1.1, 1.1, 1.1);
  const Vec3 c(1.3, 1.3, 1.1);
  ASSERT_TRUE(checker.isFree(a));
  ASSERT_TRUE(checker.isFree(c));
  ASSERT_FALSE(checker.segmentFree(a, c));
  const FreeSpaceSearch search(checker, a);
  EXPECT_NEAR(search.distance_m(b.map.lattice().indexOf(c)), 0.4, 1e-5);
}

TEST(FreeSpaceSearch, StopsAtTheFirstVoxelTheRuleAccepts) {
  Box b;
  const Vec3 start(0.5, 1.5, 1.1);
  const FreeSpaceSearch search(b.checker, start, [](const VoxelIndex& v, double) {
    return v.x() >= 12;  // x >= 2.4 m
  });
  ASSERT_TRUE(search.stoppedAt().has_value());
  EXPECT_EQ(search.stoppedAt()->x(), 12);
  EXPECT_NEAR(search.distance_m(*search.stoppedAt()), 2.0, 1e-5);
  const FreeSpaceSearch all(b.checker, start);
  EXPECT_LT(search.settledCount(), all.settledCount());
  EXPECT_FALSE(all.stoppedAt().has_value());
}

TEST(FreeSpaceSearch, ATargetListStopsWhereACountingRuleStops) {
  Box b;
  // A wall at x = 2 m with a gap: the far side is reached round it.
  const VoxelBlockRange& r = b.map.range();
  for (std::int64_t i = 0; i < r.count(); ++i) {
    const Vec3 c = b.map.lattice().center(r.fromLinear(i));
    if (std::abs(c.x() - 2.1) < 0.1 && c.y() < 2.0) {
      (void)b.map.setState(r.fromLinear(i), VoxelState::kOccupied);
    }
  }
  const Vec3 start(0.5, 0.5, 1.1);
  const VoxelLattice& lat = b.map.lattice();
  const VoxelIndex near = lat.indexOf(Vec3(1.1, 0.5, 1.1));
  const VoxelIndex far = lat.indexOf(Vec3(3.3, 0.5, 1.1));
  const VoxelIndex off_grid(-5, 0, 0);
  struct Case {
    std::vector<VoxelIndex> targets;
    std::size_t distinct;  // on the grid
  };
  const std::vector<Case> cases = {
      {{near, far}, 2}, {{far, near, far}, 2}, {{near, off_grid}, 1}, {{}, 0}};
  for (const Case& c : cases) {
    std::size_t left = c.distinct;
    const FreeSpaceSearch counted(b.checker, start, [&](const VoxelIndex& v, double) {
      return left == 0 ||
             (std::find(c.targets.begin(), c.targets.end(), v) != c.targets.end() && --left == 0);
    });
    const FreeSpaceSearch listed(b.checker, start, c.targets);
    ASSERT_TRUE(listed.stoppedAt().has_value());
    EXPECT_EQ(*listed.stoppedAt(), *counted.stoppedAt());
    EXPECT_EQ(listed.settledCount(), counted.settledCount());
    for (const VoxelIndex& t : c.targets) {
      EXPECT_EQ(listed.reached(t), counted.reached(t));
      EXPECT_EQ(listed.distance_m(t), counted.distance_m(t));
    }
  }
  // The far target is settled last, after the near one; with none the search stops at once.
  EXPECT_EQ(*FreeSpaceSearch(b.checker, start, {near, far}).stoppedAt(), far);
  EXPECT_EQ(FreeSpaceSearch(b.checker, start, std::vector<VoxelIndex>{}).settledCount(), 1u);
  // A target the box cannot reach (inside the wall) leaves the whole free space to settle.
  const VoxelIndex walled = lat.indexOf(Vec3(2.1, 0.5, 1.1));
  const FreeSpaceSearch blocked(b.checker, start, {near, walled});
  EXPECT_FALSE(blocked.stoppedAt().has_value());
  EXPECT_EQ(blocked.settledCount(), FreeSpaceSearch(b.checker, start).settledCount());
}

TEST(FreeSpaceSearch, AStartTooCloseToASurfaceBeginsAtTheFreeVoxelsNextToIt) {
  Box b;
  // An occupied slab at x 0.8-1.0: a start at x = 0.6 has the box (0.2 half) touching it.
  const VoxelBlockRange& r = b.map.range();
  for (std::int64_t i = 0; i < r.count(); ++i) {
    const Vec3 c = b.map.lattice().center(r.fromLinear(i));
    if (c.x() > 0.8 && c.x() < 1.0) (void)b.map.setState(r.fromLinear(i), VoxelState::kOccupied);
  }
  const Vec3 start(0.65, 1.5, 1.1);
  ASSERT_FALSE(b.checker.isFree(start));
  const FreeSpaceSearch search(b.checker, start);
  EXPECT_TRUE(search.reached(b.map.lattice().indexOf(Vec3(0.5, 1.5, 1.0))));
  EXPECT_FALSE(search.reached(b.map.lattice().indexOf(Vec3(2.0, 1.5, 1.0))));
  // Nothing is free in an unknown map.
  Box unknown(VoxelState::kUnknown);
  EXPECT_EQ(FreeSpaceSearch(unknown.checker, start).settledCount(), 0u);
}

// The camera never sees straight above or below a hovering robot: with a 0.1 m margin the box's
// top and bottom voxel layers over the start stay unknown, so neither the start nor any voxel
// next to it fits. The search begins two voxels away, horizontally.
TEST(FreeSpaceSearch, AStartOverAnUnseenColumnBeginsTwoVoxelsAwayHorizontally) {
  Box b;
  const CollisionChecker margin(b.map, RobotParams{}, CollisionParams{0.1, 0.0});
  const Vec3 start(2.1, 1.5, 1.0);
  const VoxelLattice& lat = b.map.lattice();
  for (const double z : {0.7, 1.3}) {
    for (const double y : {1.4, 1.6})
      (void)b.map.setState(lat.indexOf(Vec3(2.1, y, z)), VoxelState::kUnknown);
  }
  ASSERT_FALSE(margin.isFree(start));
  const FreeSpaceSearch search(margin, start);
  EXPECT_GT(search.settledCount(), 100u);
  EXPECT_TRUE(search.reached(lat.indexOf(Vec3(2.9, 1.5, 1.0))));
  // Every source is two voxels away horizontally, at most one up or down.
  const VoxelIndex s = lat.indexOf(start);
  for (int dz = -2; dz <= 2; ++dz) {
    for (int dy = -2; dy <= 2; ++dy) {
      for (int dx = -2; dx <= 2; ++dx) {
        const VoxelIndex v = s + VoxelIndex(dx, dy, dz);
        if (!search.reached(v) || search.distance_m(v) > (lat.center(v) - start).norm() + 1e-6) {
          continue;
        }
        EXPECT_EQ(std::max(std::abs(dx), std::abs(dy)), 2) << dx << " " << dy << " " << dz;
        EXPECT_LE(std::abs(dz), 1);
      }
    }
  }
}

TEST(FreeSpaceSearch, ShortcutsKeepBothEndsAndStayFree) {
  Box b;
  const Vec3 start(0.5, 0.5, 1.1);
  const FreeSpaceSearch search(b.checker, start);
  const VoxelIndex goal = b.map.lattice().indexOf(Vec3(3.5, 2.5, 1.0));
  const auto path = search.pathTo(goal);
  ASSERT_GT(path.size(), 3u);
  const auto s = shortcutPath(b.checker, path);
  ASSERT_EQ(s.size(), 2u);  // open space: one straight segment
  EXPECT_EQ(s.front(), path.front());
  EXPECT_EQ(s.back(), path.back());
}

}  // namespace
}  // namespace dep
