// ReachableCensus: counts against a direct oracle (box overlaps tested voxel by voxel, a flood
// over VoxelIndex neighbours) on random maps, and a gap narrower than the box by hand.

#include <gtest/gtest.h>

#include <cmath>
#include <deque>
#include <optional>
#include <set>

#include "dep/core/rng.h"
#include "dep/map/occupancy_map.h"
#include "dep/map/reachable_census.h"

namespace dep {
namespace {

// Every voxel of the grid, as an index.
std::vector<VoxelIndex> allVoxels(const OccupancyMap& map) {
  std::vector<VoxelIndex> out;
  const VoxelBlockRange& r = map.range();
  for (std::int64_t k = 0; k < r.count(); ++k) out.push_back(r.fromLinear(k));
  return out;
}

// The reachable census written out directly: a box centred on voxel v overlaps voxel w when
// their metric boxes overlap with positive volume.
ReachableCensus reachableOracle(const OccupancyMap& map, const Vec3& robot_m, const Vec3& half) {
  const double res = map.resolution();
  const auto overlaps = [&](const VoxelIndex& v, const VoxelIndex& w) {
    const Vec3 d = (map.lattice().center(v) - map.lattice().center(w)).cwiseAbs();
    return (d.array() < half.array() + 0.5 * res - 1e-9).all();
  };
  const std::vector<VoxelIndex> all = allVoxels(map);
  const auto blocked = [&](const VoxelIndex& v) {
    for (const VoxelIndex& w : all)
      if (map.state(w) == VoxelState::kOccupied && overlaps(v, w)) return true;
    return false;
  };
  ReachableCensus c;
  const VoxelIndex at = map.lattice().indexOf(robot_m);
  std::optional<VoxelIndex> seed;
  int best = 100;
  for (const VoxelIndex& v : all) {
    const VoxelIndex d = v - at;
    const int n = d.squaredNorm();
    if (d.cwiseAbs().maxCoeff() > 1 || n >= best) continue;
    if (blocked(v) || map.state(v) == VoxelState::kUnknown) continue;
    seed = v;
    best = n;
  }
  if (!seed) return c;
  const VoxelIndex faces[6] = {{1, 0, 0}, {-1, 0, 0}, {0, 1, 0}, {0, -1, 0}, {0, 0, 1}, {0, 0, -1}};
  std::set<std::array<int, 3>> reached{{seed->x(), seed->y(), seed->z()}};
  std::deque<VoxelIndex> queue{*seed};
  while (!queue.empty()) {
    const VoxelIndex v = queue.front();
    queue.pop_front();
    for (const VoxelIndex& f : faces) {
      const VoxelIndex n = v + f;
      if (!map.contains(n) || blocked(n)) continue;
      if (reached.insert({n.x(), n.y(), n.z()}).second) queue.push_back(n);
    }
  }
  c.reached = static_cast<std::int64_t>(reached.size());
  // Grown by the box and one voxel more: every voxel the box at a reached voxel overlaps, and
  // their neighbours (26).
  for (const VoxelIndex& w : all) {
    bool in = false;
    for (const auto& a : reached) {
      const VoxelIndex v(a[0], a[1], a[2]);
      const VoxelIndex d = (w - v).cwiseAbs();
      bool near = true;
      for (int k = 0; k < 3; ++k) {
        const int r = static_cast<int>(std::ceil(half[k] / res - 0.5 - 1e-9));
        near = near && d[k] <= std::max(0, r) + 1;
      }
      if (near) {
        in = true;
        break;
      }
    }
    if (!in) continue;
    ++c.region;
    c.unknown += map.state(w) == VoxelState::kUnknown ? 1 : 0;
  }
  c.valid = true;
  return c;
}

TEST(ReachableCensus, MatchesADirectFloodOnRandomMaps) {
  Rng rng(5);
  int valid = 0;
  for (int trial = 0; trial < 24; ++trial) {
    const Aabb bounds{Vec3(0, 0, 0), Vec3(2.0, 1.6 + 0.2 * (trial % 2), 1.0 + 0.2 * (trial % 3))};
    OccupancyMap map(OccupancyMapParams{}, bounds);
    const double p_occ = rng.uniform(0.0, 0.06);
    const double p_free = rng.uniform(0.2, 0.7);
    for (const VoxelIndex& v : allVoxels(map)) {
      const double u = rng.uniform(0.0, 1.0);
      map.setState(v, u < p_occ ? VoxelState::kOccupied
                                : (u < p_occ + p_free ? VoxelState::kFree : VoxelState::kUnknown));
    }
    // The robot box of the defaults and a thinner one (zero overlap along z).
    const Vec3 half = trial % 2 == 0 ? Vec3(0.2, 0.2, 0.15) : Vec3(0.3, 0.1, 0.1);
    const Vec3 robot(rng.uniform(0.3, 1.7), rng.uniform(0.3, 1.3), rng.uniform(0.3, 0.7));
    const ReachableCensus got = censusReachable(map, robot, half);
    const ReachableCensus want = reachableOracle(map, robot, half);
    ASSERT_EQ(got.valid, want.valid) << trial;
    if (!got.valid) continue;
    ++valid;
    EXPECT_EQ(got.reached, want.reached) << trial;
    EXPECT_EQ(got.region, want.region) << trial;
    EXPECT_EQ(got.unknown, want.unknown) << trial;
  }
  EXPECT_GE(valid, 12) << "too few trials had a clear start";
}

TEST(ReachableCensus, AGapNarrowerThanTheBoxKeepsTheRoomBehindItOut) {
  // 12 x 7 x 5 voxels: a known free room x < 5, a wall at x = 5 with a gap, unknown beyond.
  const Aabb bounds{Vec3(0, 0, 0), Vec3(2.4, 1.4, 1.0)};
  const Vec3 half(0.2, 0.2, 0.15);
  for (const int gap : {1, 3}) {
    OccupancyMap map(OccupancyMapParams{}, bounds);
    const VoxelIndex lo = map.range().min;
    for (int x = 0; x < 5; ++x)
      for (int y = 0; y < 7; ++y)
        for (int z = 0; z < 5; ++z) map.setState(lo + VoxelIndex(x, y, z), VoxelState::kFree);
    for (int y = 0; y < 7; ++y)
      for (int z = 0; z < 5; ++z) {
        const bool open = y >= 3 - gap / 2 && y <= 3 + gap / 2 && z >= 1 && z <= 3;
        if (!open) map.setState(lo + VoxelIndex(5, y, z), VoxelState::kOccupied);
      }
    const ReachableCensus c = censusReachable(map, Vec3(0.5, 0.7, 0.5), half);
    ASSERT_TRUE(c.valid);
    if (gap == 1) {
      // A box needs three clear voxels across: the room behind a one-voxel slit is out of reach;
      // only the slit and the first layer beyond the wall, next to the grown region, count.
      EXPECT_LE(c.unknown, 7 * 5);
    } else {
      EXPECT_EQ(c.unknown, 6 * 7 * 5 + 3 * 3) << "the room behind a box-wide gap and the gap";
    }
  }
}

TEST(ReachableCensus, NeedsAKnownFreeVoxelAtTheRobot) {
  OccupancyMap map(OccupancyMapParams{}, Aabb{Vec3(0, 0, 0), Vec3(1, 1, 1)});
  const ReachableCensus c = censusReachable(map, Vec3(0.5, 0.5, 0.5), Vec3(0.2, 0.2, 0.15));
  EXPECT_FALSE(c.valid);
  EXPECT_EQ(c.knownFraction(), 0.0);
}

}  // namespace
}  // namespace dep
