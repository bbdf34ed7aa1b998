// ReachableCensus: counts against a direct oracle (box overlaps tested voxel by voxel, a flood
// over VoxelIndex neighbours) on random maps with every option, and by hand: a gap narrower than
// the box, an unseen patch of a wall that the closing seals, a floor layer the box cannot use.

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
// Closing: an unknown voxel with an occupied one at most `close` voxels away on every axis
// counts as occupied, and so does one whose column is unknown from it to the grid's bottom (top)
// under (over) an occupied voxel, with close_feet (close_tops), or under (over) a free one a ray
// has ended in, with hit_caps as well. Inside the grid: every voxel the box overlaps is a voxel of
// the grid.
ReachableCensus reachableOracle(const OccupancyMap& map, const Vec3& robot_m, const Vec3& half,
                                const CensusOptions& options,
                                std::set<std::array<int, 3>>* region = nullptr) {
  const double res = map.resolution();
  const auto overlaps = [&](const VoxelIndex& v, const VoxelIndex& w) {
    const Vec3 d = (map.lattice().center(v) - map.lattice().center(w)).cwiseAbs();
    return (d.array() < half.array() + 0.5 * res - 1e-9).all();
  };
  const std::vector<VoxelIndex> all = allVoxels(map);
  // Column ends: from w towards the grid's bottom (dz -1) or top (+1) every voxel is unknown,
  // and the first known voxel the other way is occupied, with a known free voxel beyond it in
  // its column or a neighbouring one (a top seen from above, a roof from below).
  const auto endRun = [&](const VoxelIndex& w, int dz) {
    for (VoxelIndex v = w + VoxelIndex(0, 0, dz); map.contains(v); v.z() += dz)
      if (map.state(v) != VoxelState::kUnknown) return false;
    for (VoxelIndex v = w - VoxelIndex(0, 0, dz); map.contains(v); v.z() -= dz) {
      if (map.state(v) == VoxelState::kUnknown) continue;
      const bool hit_cap = options.hit_caps && map.everHit(v);
      if (map.state(v) != VoxelState::kOccupied && !hit_cap) return false;
      for (int dx = -1; dx <= 1; ++dx)  // a known free voxel beyond the cap, next to its column
        for (int dy = -1; dy <= 1; ++dy)
          if (map.state(VoxelIndex(v + VoxelIndex(dx, dy, -dz))) == VoxelState::kFree) return true;
      return false;
    }
    return false;
  };
  // With close_reach_voxels: w's column is unknown from w to the grid's end, and a voxel at w's
  // height in a column at most that far away sideways ends a run.
  const auto reachRun = [&](const VoxelIndex& w, int dz) {
    for (VoxelIndex v = w; map.contains(v); v.z() += dz)
      if (map.state(v) != VoxelState::kUnknown) return false;
    const int r = options.close_reach_voxels;
    for (int dx = -r; dx <= r; ++dx)
      for (int dy = -r; dy <= r; ++dy) {
        const VoxelIndex n = w + VoxelIndex(dx, dy, 0);
        if (map.contains(n) && map.state(n) == VoxelState::kUnknown && endRun(n, dz)) return true;
      }
    return false;
  };
  const auto solid = [&](const VoxelIndex& w) {
    if (map.state(w) == VoxelState::kOccupied) return true;
    if (map.state(w) != VoxelState::kUnknown) return false;
    if (options.close_feet && (endRun(w, -1) || reachRun(w, -1))) return true;
    if (options.close_tops && (endRun(w, +1) || reachRun(w, +1))) return true;
    if (options.close_unknown_voxels <= 0) return false;
    for (const VoxelIndex& o : all)
      if (map.state(o) == VoxelState::kOccupied &&
          (o - w).cwiseAbs().maxCoeff() <= options.close_unknown_voxels)
        return true;
    return false;
  };
  const auto blocked = [&](const VoxelIndex& v) {
    if (options.box_inside_grid) {
      for (int a = 0; a < 3; ++a) {
        const int r = std::max(0, static_cast<int>(std::ceil(half[a] / res - 0.5 - 1e-9)));
        for (const int s : {-r, r}) {
          VoxelIndex e = v;
          e[a] += s;
          if (!map.contains(e)) return true;
        }
      }
    }
    for (const VoxelIndex& w : all)
      if (overlaps(v, w) && solid(w)) return true;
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
    if (region != nullptr) region->insert({w.x(), w.y(), w.z()});
    ++c.region;
    c.unknown += map.state(w) == VoxelState::kUnknown ? 1 : 0;
  }
  c.valid = true;
  return c;
}

TEST(ReachableCensus, MatchesADirectFloodOnRandomMaps) {
  Rng rng(5);
  int valid = 0;
  for (int trial = 0; trial < 48; ++trial) {
    const Aabb bounds{Vec3(0, 0, 0), Vec3(2.0, 1.6 + 0.2 * (trial % 2), 1.0 + 0.2 * (trial % 3))};
    OccupancyMap map(OccupancyMapParams{}, bounds);
    const double p_occ = rng.uniform(0.0, 0.06);
    const double p_free = rng.uniform(0.2, 0.7);
    const double p_hit_free = rng.uniform(0.0, 0.3);
    for (const VoxelIndex& v : allVoxels(map)) {
      const double u = rng.uniform(0.0, 1.0);
      const VoxelState state =
          u < p_occ ? VoxelState::kOccupied
                    : (u < p_occ + p_free ? VoxelState::kFree : VoxelState::kUnknown);
      // Some free voxels were hit before: occupied first, then free.
      if (state == VoxelState::kFree && rng.uniform(0.0, 1.0) < p_hit_free)
        map.setState(v, VoxelState::kOccupied);
      map.setState(v, state);
    }
    // The robot box of the defaults and a thinner one (zero overlap along z).
    const Vec3 half = trial % 2 == 0 ? Vec3(0.2, 0.2, 0.15) : Vec3(0.3, 0.1, 0.1);
    const Vec3 robot(rng.uniform(0.3, 1.7), rng.uniform(0.3, 1.3), rng.uniform(0.3, 0.7));
    CensusOptions options{trial % 3, trial % 4 < 2};
    options.close_feet = trial % 5 < 2;
    options.close_tops = (trial / 2) % 3 == 0;
    options.open_keeps_columns = (trial / 3) % 2 == 0;
    options.hit_caps = (trial / 4) % 2 == 0;
    options.close_reach_voxels = (trial / 5) % 3;
    const ReachableCensus got = censusReachable(map, robot, half, options);
    const ReachableCensus want = reachableOracle(map, robot, half, options);
    ASSERT_EQ(got.valid, want.valid) << trial;
    if (!got.valid) continue;
    ++valid;
    EXPECT_EQ(got.reached, want.reached) << trial;
    EXPECT_EQ(got.region, want.region) << trial;
    EXPECT_EQ(got.unknown, want.unknown) << trial;
    // What the closing cut off: the open region's voxels (no closing; the same grid rule, and the
    // column rules where the open census keeps them) outside this one.
    CensusOptions reporting = options;
    reporting.report_sealed = true;
    const ReachableCensus both = censusReachable(map, robot, half, reporting);
    std::set<std::array<int, 3>> open_set, narrow_set;
    CensusOptions wide{0, options.box_inside_grid};
    if (options.open_keeps_columns) {
      wide.close_feet = options.close_feet;
      wide.close_tops = options.close_tops;
      wide.hit_caps = options.hit_caps;
      wide.close_reach_voxels = options.close_reach_voxels;
    }
    const ReachableCensus open = reachableOracle(map, robot, half, wide, &open_set);
    (void)reachableOracle(map, robot, half, options, &narrow_set);
    EXPECT_EQ(both.region, want.region) << trial;
    EXPECT_EQ(both.open_region, open.region) << trial;
    EXPECT_EQ(both.open_unknown, open.unknown) << trial;
    std::int64_t sealed = 0, sealed_free = 0;
    for (const auto& a : open_set) {
      if (narrow_set.count(a) != 0) continue;
      ++sealed;
      sealed_free += map.state(VoxelIndex(a[0], a[1], a[2])) == VoxelState::kFree ? 1 : 0;
    }
    EXPECT_EQ(both.sealed, sealed) << trial;
    EXPECT_EQ(both.sealed_free, sealed_free) << trial;
  }
  EXPECT_GE(valid, 24) << "too few trials had a clear start";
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
    // The gap's voxels are unknown and touch the wall: with the closing on, both gaps are sealed.
    EXPECT_LE(censusReachable(map, Vec3(0.5, 0.7, 0.5), half).unknown, 7 * 5) << gap;
    const ReachableCensus c =
        censusReachable(map, Vec3(0.5, 0.7, 0.5), half, CensusOptions{0, false});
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

// A known free room x < 5 of 12 x 10 x 7 voxels, a wall at x = 5 and unknown space beyond. The
// wall's middle (y 2-5, z 1-4) is either unseen (unknown) or seen through: free, and so are the
// two layers behind it that the rays through it crossed.
OccupancyMap wallWithPatch(bool seen_through) {
  OccupancyMap map(OccupancyMapParams{}, Aabb{Vec3(0, 0, 0), Vec3(2.4, 2.0, 1.4)});
  const VoxelIndex lo = map.range().min;
  for (int y = 0; y < 10; ++y)
    for (int z = 0; z < 7; ++z) {
      for (int x = 0; x < 5; ++x) map.setState(lo + VoxelIndex(x, y, z), VoxelState::kFree);
      const bool patch = y >= 2 && y <= 5 && z >= 1 && z <= 4;
      if (!patch) {
        map.setState(lo + VoxelIndex(5, y, z), VoxelState::kOccupied);
      } else if (seen_through) {
        for (int x = 5; x < 8; ++x) map.setState(lo + VoxelIndex(x, y, z), VoxelState::kFree);
      }
    }
  return map;
}

TEST(ReachableCensus, TheClosingSealsAnUnseenPatchButNotAnOpeningSeenThrough) {
  const Vec3 half(0.2, 0.2, 0.15);
  const Vec3 robot(0.5, 1.0, 0.7);
  constexpr std::int64_t kBehind = 6 * 10 * 7;  // the space behind the wall, unknown
  // Four voxels across: wide enough for the box (three) without the closing.
  const OccupancyMap unseen = wallWithPatch(false);
  const ReachableCensus open = censusReachable(unseen, robot, half, CensusOptions{0, true});
  EXPECT_GT(open.unknown, kBehind / 2);
  // Closing by one voxel leaves two: sealed, the space behind the wall is out.
  const ReachableCensus sealed = censusReachable(unseen, robot, half, CensusOptions{1, true});
  ASSERT_TRUE(sealed.valid);
  EXPECT_LE(sealed.unknown, 4 * 4 + 2 * 10 * 7);
  EXPECT_LT(sealed.region, open.region);
  // Seen through, the opening is free and stays open.
  const OccupancyMap seen = wallWithPatch(true);
  EXPECT_GT(censusReachable(seen, robot, half, CensusOptions{1, true}).unknown, kBehind / 2);
}

// A hall (x < 8, free over a seen floor) before a stage (x 8-24, its inside z 0-2 unknown, its
// top z = 3 seen from above but for a 5 x 5 patch, free over it).
OccupancyMap hallAndStage() {
  OccupancyMap map(OccupancyMapParams{}, Aabb{Vec3(0, 0, 0), Vec3(5.0, 3.0, 1.6)});
  const VoxelIndex lo = map.range().min;
  for (int x = 0; x < 25; ++x)
    for (int y = 0; y < 15; ++y)
      for (int z = 0; z < 8; ++z) {
        const VoxelIndex v = lo + VoxelIndex(x, y, z);
        const bool patch = x >= 14 && x < 19 && y >= 5 && y < 10;
        if (x < 8) {
          map.setState(v, z == 0 ? VoxelState::kOccupied : VoxelState::kFree);
        } else if (z == 3 && !patch) {
          map.setState(v, VoxelState::kOccupied);
        } else if (z > 3) {
          map.setState(v, VoxelState::kFree);
        }
      }
  return map;
}

TEST(ReachableCensus, WhatStandsOnTheFloorIsSolidUnderItsSeenTop) {
  const Vec3 half(0.2, 0.2, 0.15);
  const Vec3 robot(0.5, 1.5, 0.9);
  constexpr std::int64_t kInside = 17 * 15 * 3;
  OccupancyMap map = hallAndStage();
  CensusOptions options{0, true};
  const ReachableCensus open = censusReachable(map, robot, half, options);
  ASSERT_TRUE(open.valid);
  EXPECT_GE(open.unknown, kInside) << "the flood enters the stage through the patch";
  options.close_feet = true;
  const ReachableCensus feet = censusReachable(map, robot, half, options);
  ASSERT_TRUE(feet.valid);
  // Only the patch's own columns stay open, grown by the box and a voxel.
  EXPECT_GT(feet.unknown, 0);
  EXPECT_LE(feet.unknown, 9 * 9 * 4);
  // With the floor under the stage seen, the unknown runs stand on a known voxel: nothing is
  // closed.
  const VoxelIndex lo = map.range().min;
  for (int x = 8; x < 25; ++x)
    for (int y = 0; y < 15; ++y) map.setState(lo + VoxelIndex(x, y, 0), VoxelState::kOccupied);
  const ReachableCensus seen_floor = censusReachable(map, robot, half, options);
  options.close_feet = false;
  EXPECT_EQ(seen_floor.unknown, censusReachable(map, robot, half, options).unknown);
  // A top with nothing known over it (a ceiling over an unseen room) closes nothing either.
  OccupancyMap ceiling = hallAndStage();
  for (int x = 8; x < 25; ++x)
    for (int y = 0; y < 15; ++y) ceiling.setState(lo + VoxelIndex(x, y, 4), VoxelState::kUnknown);
  const ReachableCensus plain = censusReachable(ceiling, robot, half, options);
  options.close_feet = true;
  EXPECT_EQ(censusReachable(ceiling, robot, half, options).unknown, plain.unknown);
}

TEST(ReachableCensus, ASeenTopGoesOnUnderAnUnseenPatchWithCloseReach) {
  // The stage's top has an unseen 5 x 5 patch whose columns are unknown down to the floor (as the
  // auditorium's walkway along the back wall, never looked at), with free voxels over it: the
  // patch's columns have no cap of their own, so close_feet alone leaves them open.
  const Vec3 half(0.2, 0.2, 0.15);
  const Vec3 robot(0.5, 1.5, 0.9);
  const OccupancyMap map = hallAndStage();
  CensusOptions options{0, true};
  options.close_feet = true;
  const ReachableCensus feet = censusReachable(map, robot, half, options);
  ASSERT_TRUE(feet.valid);
  // One column sideways closes the patch's rim only: its inner 3 x 3 columns, two from the
  // capped ones, still take the box down.
  options.close_reach_voxels = 1;
  const ReachableCensus rim = censusReachable(map, robot, half, options);
  EXPECT_LT(rim.reached, feet.reached);
  options.close_reach_voxels = 2;
  const ReachableCensus reach = censusReachable(map, robot, half, options);
  ASSERT_TRUE(reach.valid);
  EXPECT_LT(reach.reached, rim.reached);
  EXPECT_LT(reach.unknown, rim.unknown);
  // Left unknown in the region: the stage's unseen front face (x = 8, three layers, from the
  // hall), the patch itself (the box over it dips into the top layer), and the layer under the
  // patch grown by a voxel, seen by the box's outer shell.
  EXPECT_EQ(reach.unknown, 15 * 3 + 5 * 5 + 7 * 7);
}

TEST(ReachableCensus, ATopReadFreeWhereRaysGrazedItStillClosesWithHitCaps) {
  // The stage's top is seen all over, but a 5 x 5 patch of it reads free: rays ended on it there
  // (hits), and more rays grazed over it later (misses).
  const Vec3 half(0.2, 0.2, 0.15);
  const Vec3 robot(0.5, 1.5, 0.9);
  const VoxelIndex lo = hallAndStage().range().min;
  const auto withPatch = [&](bool hit) {
    OccupancyMap map = hallAndStage();
    for (int x = 14; x < 19; ++x)
      for (int y = 5; y < 10; ++y) {
        const VoxelIndex v = lo + VoxelIndex(x, y, 3);
        if (hit) map.setState(v, VoxelState::kOccupied);
        map.setState(v, VoxelState::kFree);
      }
    return map;
  };
  CensusOptions options{0, true};
  options.close_feet = true;
  const OccupancyMap grazed = withPatch(true);
  const ReachableCensus feet = censusReachable(grazed, robot, half, options);
  ASSERT_TRUE(feet.valid);
  EXPECT_GE(feet.unknown, 3 * 3 * 3) << "the box goes down under the free patch";
  options.hit_caps = true;
  const ReachableCensus capped = censusReachable(grazed, robot, half, options);
  ASSERT_TRUE(capped.valid);
  EXPECT_LT(capped.reached, feet.reached);
  // As if the stage's inside were known to be solid: the same voxels reached.
  OccupancyMap solid = withPatch(true);
  for (int x = 8; x < 25; ++x)
    for (int y = 0; y < 15; ++y)
      for (int z = 0; z < 3; ++z) solid.setState(lo + VoxelIndex(x, y, z), VoxelState::kOccupied);
  options.hit_caps = false;
  EXPECT_EQ(capped.reached, censusReachable(solid, robot, half, options).reached);
  // A patch no ray ended in (open space seen through) stays open.
  options.hit_caps = true;
  EXPECT_EQ(censusReachable(withPatch(false), robot, half, options).reached, feet.reached);
  // Without the column rules hit_caps closes nothing.
  options.close_feet = false;
  const ReachableCensus plain = censusReachable(grazed, robot, half, options);
  options.hit_caps = false;
  EXPECT_EQ(plain.reached, censusReachable(grazed, robot, half, options).reached);
}

TEST(ReachableCensus, TheSpaceAboveARoofSeenFromBelowIsClosedWithCloseTops) {
  // 25 x 15 x 8 voxels: free up to z = 3, a roof at z = 4 seen from below but for a 5 x 5
  // patch, unknown above it.
  OccupancyMap map(OccupancyMapParams{}, Aabb{Vec3(0, 0, 0), Vec3(5.0, 3.0, 1.6)});
  const VoxelIndex lo = map.range().min;
  for (int x = 0; x < 25; ++x)
    for (int y = 0; y < 15; ++y) {
      for (int z = 0; z < 4; ++z) map.setState(lo + VoxelIndex(x, y, z), VoxelState::kFree);
      const bool patch = x >= 10 && x < 15 && y >= 5 && y < 10;
      if (!patch) map.setState(lo + VoxelIndex(x, y, 4), VoxelState::kOccupied);
    }
  const Vec3 half(0.2, 0.2, 0.15);
  const Vec3 robot(1.0, 1.0, 0.3);
  CensusOptions options{0, true};
  const ReachableCensus open = censusReachable(map, robot, half, options);
  ASSERT_TRUE(open.valid);
  EXPECT_GE(open.unknown, 25 * 15 * 3) << "the flood rises through the patch over the roof";
  options.close_tops = true;
  const ReachableCensus tops = censusReachable(map, robot, half, options);
  ASSERT_TRUE(tops.valid);
  // Only the patch's own columns stay open, grown by the box and a voxel.
  EXPECT_GT(tops.unknown, 0);
  EXPECT_LE(tops.unknown, 9 * 9 * 4);
  // close_feet alone leaves the space above open.
  options.close_tops = false;
  options.close_feet = true;
  EXPECT_EQ(censusReachable(map, robot, half, options).unknown, open.unknown);
}

TEST(ReachableCensus, KeepsTheBoxInsideTheGrid) {
  // 15 x 6 x 5 voxels: a known free room x < 7 over an unknown floor layer (z = 0), a wall at
  // x = 7 seen from z = 2 up (its base unseen), unknown space beyond. A box centred on the floor
  // layer pokes below the grid and passes under the wall.
  OccupancyMap map(OccupancyMapParams{}, Aabb{Vec3(0, 0, 0), Vec3(3.0, 1.2, 1.0)});
  const VoxelIndex lo = map.range().min;
  for (int x = 0; x < 8; ++x)
    for (int y = 0; y < 6; ++y)
      for (int z = 1; z < 5; ++z) {
        const VoxelIndex v = lo + VoxelIndex(x, y, z);
        if (x < 7) {
          map.setState(v, VoxelState::kFree);
        } else if (z >= 2) {
          map.setState(v, VoxelState::kOccupied);
        }
      }
  const Vec3 half(0.2, 0.2, 0.15);
  const Vec3 robot(0.7, 0.6, 0.5);
  const ReachableCensus under = censusReachable(map, robot, half, CensusOptions{0, false});
  const ReachableCensus inside = censusReachable(map, robot, half, CensusOptions{0, true});
  ASSERT_TRUE(under.valid);
  ASSERT_TRUE(inside.valid);
  EXPECT_GE(under.unknown, 7 * 6 * 5) << "the far side";
  // Inside the grid, only the room's floor layer and the wall's base are left unknown.
  EXPECT_EQ(inside.unknown, 7 * 6 + 6 * 2);
}

TEST(ReachableCensus, NeedsAKnownFreeVoxelAtTheRobot) {
  OccupancyMap map(OccupancyMapParams{}, Aabb{Vec3(0, 0, 0), Vec3(1, 1, 1)});
  const ReachableCensus c = censusReachable(map, Vec3(0.5, 0.5, 0.5), Vec3(0.2, 0.2, 0.15));
  EXPECT_FALSE(c.valid);
  EXPECT_EQ(c.knownFraction(), 0.0);
}

}  // namespace
}  // namespace dep
