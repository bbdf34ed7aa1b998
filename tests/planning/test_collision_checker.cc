// CollisionChecker against brute force: the swept voxel set equals an analytic set (every voxel
// whose box the moving robot box overlaps with positive volume for some t in [0, 1], computed per
// voxel from the overlap intervals) and contains every voxel of a dense sampling of box positions
// (401 along each segment, at most 5 mm apart);
// isFree / segmentFree agree with checking those sets on random maps.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <set>
#include <tuple>

#include "dep/core/config_error.h"
#include "dep/core/rng.h"
#include "dep/map/esdf.h"
#include "dep/map/occupancy_map.h"
#include "dep/planning/collision_checker.h"
#include "planning_maps.h"

namespace dep {
namespace {

using VoxelSet = std::set<std::tuple<int, int, int>>;

std::tuple<int, int, int> key(const VoxelIndex& v) { return {v.x(), v.y(), v.z()}; }

// Voxels (on a lattice of resolution res) that the box of half extents h centred on a + t (b - a)
// overlaps with positive volume for some t in [0, 1]: per axis the open interval of t where the
// box and the voxel overlap, intersected over the axes and with [0, 1].
VoxelSet analyticSweep(const Vec3& a, const Vec3& b, const Vec3& h, double res) {
  VoxelSet out;
  const Vec3 lo_m = a.cwiseMin(b) - h;
  const Vec3 hi_m = a.cwiseMax(b) + h;
  VoxelIndex lo, hi;
  for (int k = 0; k < 3; ++k) {
    lo[k] = static_cast<int>(std::floor(lo_m[k] / res)) - 1;
    hi[k] = static_cast<int>(std::floor(hi_m[k] / res)) + 1;
  }
  for (int z = lo.z(); z <= hi.z(); ++z) {
    for (int y = lo.y(); y <= hi.y(); ++y) {
      for (int x = lo.x(); x <= hi.x(); ++x) {
        const VoxelIndex v(x, y, z);
        double t_lo = -1e300, t_hi = 1e300;
        for (int k = 0; k < 3; ++k) {
          const double v0 = v[k] * res, v1 = (v[k] + 1) * res;
          const double d = b[k] - a[k];
          // overlap iff v0 < a + t d + h  and  a + t d - h < v1
          if (d == 0.0) {
            if (!(v0 < a[k] + h[k] && a[k] - h[k] < v1)) t_lo = 1e300;
            continue;
          }
          double e0 = (v0 - a[k] - h[k]) / d, e1 = (v1 - a[k] + h[k]) / d;
          if (d < 0.0) std::swap(e0, e1);
          t_lo = std::max(t_lo, e0);
          t_hi = std::min(t_hi, e1);
        }
        if (t_lo < t_hi && t_lo < 1.0 && t_hi > 0.0) out.insert(key(v));
      }
    }
  }
  return out;
}

// Voxels overlapped by the box at `samples` + 1 evenly spaced positions along [a, b].
VoxelSet sampledSweep(const Vec3& a, const Vec3& b, const Vec3& h, double res, int samples) {
  VoxelSet out;
  for (int i = 0; i <= samples; ++i) {
    const Vec3 c = a + (b - a) * (static_cast<double>(i) / samples);
    VoxelIndex lo, hi;
    for (int k = 0; k < 3; ++k) {
      lo[k] = static_cast<int>(std::floor((c[k] - h[k]) / res));
      hi[k] = static_cast<int>(std::ceil((c[k] + h[k]) / res)) - 1;
    }
    for (int z = lo.z(); z <= hi.z(); ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int x = lo.x(); x <= hi.x(); ++x) out.insert({x, y, z});
      }
    }
  }
  return out;
}

bool allFree(const OccupancyMap& map, const VoxelSet& voxels) {
  for (const auto& [x, y, z] : voxels) {
    if (map.state(VoxelIndex(x, y, z)) != VoxelState::kFree) return false;
  }
  return true;
}

bool noneOccupied(const OccupancyMap& map, const VoxelSet& voxels) {
  for (const auto& [x, y, z] : voxels) {
    if (map.state(VoxelIndex(x, y, z)) == VoxelState::kOccupied) return false;
  }
  return true;
}

Vec3 randomIn(Rng& rng, const Aabb& b) {
  return {rng.uniform(b.min.x(), b.max.x()), rng.uniform(b.min.y(), b.max.y()),
          rng.uniform(b.min.z(), b.max.z())};
}

// A segment from a random point: random direction (sometimes axis-aligned or diagonal), length up
// to 2 m.
std::pair<Vec3, Vec3> randomSegment(Rng& rng, const Aabb& b, int i) {
  const Vec3 a = randomIn(rng, b);
  Vec3 d(rng.normal(0, 1), rng.normal(0, 1), rng.normal(0, 1));
  switch (i % 6) {
    case 0:
      d = Vec3(rng.uniform(-1, 1), 0, 0);
      break;
    case 1:
      d = Vec3(1, 1, 0) * rng.uniform(-1, 1);
      break;
    case 2:
      d = Vec3(0, rng.uniform(-1, 1), rng.uniform(-1, 1));
      break;
    case 3:
      d = Vec3::Zero();
      break;
    default:
      break;
  }
  if (d.norm() > 0) d = d.normalized() * rng.uniform(0.0, 2.0);
  return {a, a + d};
}

TEST(CollisionChecker, SweptVoxelsEqualAnalyticSetAndContainDenseSampling) {
  const OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(-3, -3, -1), Vec3(3, 3, 2)));
  Rng rng(17);
  // The default body (2 voxels wide: faces cross planes simultaneously), odd sizes, a margin.
  const std::vector<std::pair<Vec3, double>> bodies = {{Vec3(0.4, 0.4, 0.3), 0.0},
                                                       {Vec3(0.37, 0.23, 0.11), 0.0},
                                                       {Vec3(0.4, 0.4, 0.3), 0.1},
                                                       {Vec3(0.05, 0.05, 0.05), 0.0},
                                                       {Vec3(1.0, 0.6, 0.5), 0.03}};
  for (const auto& [size, margin] : bodies) {
    RobotParams robot;
    robot.size_m = size;
    const CollisionChecker cc(map, robot, CollisionParams{margin});
    std::vector<VoxelIndex> swept;
    for (int i = 0; i < 300; ++i) {
      const auto [a, b] = randomSegment(rng, map.bounds(), i);
      cc.sweptVoxels(a, b, swept);
      VoxelSet got;
      for (const VoxelIndex& v : swept) EXPECT_TRUE(got.insert(key(v)).second) << "visited twice";
      const VoxelSet want = analyticSweep(a, b, cc.halfExtent_m(), map.resolution());
      EXPECT_EQ(got, want) << "segment " << a.transpose() << " -> " << b.transpose();
      const VoxelSet sampled = sampledSweep(a, b, cc.halfExtent_m(), map.resolution(), 400);
      EXPECT_TRUE(std::includes(got.begin(), got.end(), sampled.begin(), sampled.end()));
    }
  }
}

TEST(CollisionChecker, FootprintAndIsFreeMatchBruteForce) {
  Rng rng(4);
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(0, 0, 0), Vec3(4, 4, 2)));
  test::randomStates(map, rng, 0.96, 0.02);
  const CollisionChecker cc(map, RobotParams{});
  const CollisionChecker vertical(map, RobotParams{}, CollisionParams{0.0, 0.2});
  const Vec3 h = cc.halfExtent_m();
  int free_count = 0, vertical_free = 0;
  std::vector<VoxelIndex> fp;
  for (int i = 0; i < 3000; ++i) {
    // Some points outside the bounds too.
    const Vec3 p = randomIn(rng, map.bounds().inflated(0.3));
    cc.footprintVoxels(p, fp);
    const VoxelSet want = analyticSweep(p, p, h, map.resolution());
    VoxelSet got;
    for (const VoxelIndex& v : fp) got.insert(key(v));
    EXPECT_EQ(got, want);
    const bool expect = map.bounds().contains(p) && allFree(map, want);
    EXPECT_EQ(cc.isFree(p), expect) << p.transpose();
    EXPECT_EQ(vertical.isFree(p),
              expect && noneOccupied(map, analyticSweep(p, p, vertical.clearHalfExtent_m(),
                                                        map.resolution())))
        << p.transpose();
    vertical_free += vertical.isFree(p) ? 1 : 0;
    free_count += expect ? 1 : 0;
  }
  // Both outcomes occur often enough for the comparison to mean something.
  EXPECT_GT(free_count, 100);
  EXPECT_LT(free_count, 2900);
  EXPECT_GT(vertical_free, 50);
  EXPECT_LT(vertical_free, free_count);
}

TEST(CollisionChecker, SegmentFreeMatchesBruteForceOnRandomMaps) {
  Rng rng(8);
  for (const double p_blocked : {0.002, 0.01, 0.03}) {
    OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(0, 0, 0), Vec3(5, 5, 2.4)));
    // Occupied and unknown alike block.
    test::randomStates(map, rng, 1.0 - p_blocked, 0.5 * p_blocked);
    for (const CollisionParams params :
         {CollisionParams{0.0}, CollisionParams{0.1}, CollisionParams{0.1, 0.1}}) {
      const CollisionChecker cc(map, RobotParams{}, params);
      int free_count = 0, total = 0;
      for (int i = 0; i < 600; ++i) {
        const auto [a, b] = randomSegment(rng, map.bounds().inflated(0.2), i);
        // The vertical extra: the grown sweep holds no occupied voxel (unknown is allowed).
        const bool expect = map.bounds().contains(a) && map.bounds().contains(b) &&
                            allFree(map, analyticSweep(a, b, cc.halfExtent_m(), 0.2)) &&
                            noneOccupied(map, analyticSweep(a, b, cc.clearHalfExtent_m(), 0.2));
        EXPECT_EQ(cc.segmentFree(a, b), expect) << a.transpose() << " -> " << b.transpose();
        EXPECT_EQ(cc.pathFree({a, b}), expect);
        free_count += expect ? 1 : 0;
        ++total;
      }
      EXPECT_GT(free_count, 0);
      EXPECT_LT(free_count, total);
    }
  }
}

TEST(CollisionChecker, WallWithGap) {
  // A free 4 x 4 x 2 m room with a wall at x in [2.0, 2.2) and a door: y in [1.6, 2.4), z < 1.6.
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(0, 0, 0), Vec3(4, 4, 2)));
  const VoxelBlockRange& r = map.range();
  for (std::int64_t k = 0; k < r.count(); ++k) {
    const VoxelIndex i = r.fromLinear(k);
    const bool wall = i.x() == 10 && !(i.y() >= 8 && i.y() < 12 && i.z() < 8);
    map.setState(i, wall ? VoxelState::kOccupied : VoxelState::kFree);
  }
  const CollisionChecker cc(map, RobotParams{});                        // 0.4 x 0.4 x 0.3
  EXPECT_TRUE(cc.segmentFree(Vec3(1, 2, 1), Vec3(3, 2, 1)));            // through the door
  EXPECT_FALSE(cc.segmentFree(Vec3(1, 1.2, 1), Vec3(3, 1.2, 1)));       // into the wall
  EXPECT_FALSE(cc.segmentFree(Vec3(1, 2, 1.6), Vec3(3, 2, 1.6)));       // the lintel
  EXPECT_TRUE(cc.segmentFree(Vec3(1, 2.0, 1.44), Vec3(3, 2.0, 1.44)));  // just under it
  // The body exactly fills the door's width: touching a face is not a collision.
  EXPECT_TRUE(cc.segmentFree(Vec3(1, 1.8, 1), Vec3(3, 2.2, 1)));
  EXPECT_FALSE(cc.segmentFree(Vec3(1, 1.79, 1), Vec3(3, 1.79, 1)));
  const CollisionChecker wide(map, RobotParams{}, CollisionParams{0.25});
  EXPECT_FALSE(wide.segmentFree(Vec3(1, 2, 1), Vec3(3, 2, 1)));
  // Outside the bounds, or over unknown space, is not free.
  EXPECT_FALSE(cc.isFree(Vec3(-0.1, 2, 1)));
  EXPECT_FALSE(cc.segmentFree(Vec3(1, 2, 1), Vec3(1, 2, 2.1)));
  map.setState(map.lattice().indexOf(Vec3(1.5, 2.0, 1.0)), VoxelState::kUnknown);
  EXPECT_FALSE(cc.segmentFree(Vec3(1, 2, 1), Vec3(3, 2, 1)));  // the checker reads the map live
  EXPECT_FALSE(cc.pathFree({}));
  EXPECT_TRUE(cc.pathFree({Vec3(3, 3, 1)}));
}

TEST(CollisionChecker, CentreMustStayInsideTheBounds) {
  // Bounds that end inside a voxel: the grid reaches x = 4.0, the bounds x = 3.9. A small body
  // centred in the sliver between them overlaps only free grid voxels but is outside the bounds.
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(0, 0, 0), Vec3(3.9, 3, 2)));
  const VoxelBlockRange& r = map.range();
  for (std::int64_t k = 0; k < r.count(); ++k) map.setState(r.fromLinear(k), VoxelState::kFree);
  RobotParams small;
  small.size_m = Vec3(0.05, 0.05, 0.05);
  const CollisionChecker cc(map, small);
  EXPECT_TRUE(cc.isFree(Vec3(3.85, 1, 1)));
  EXPECT_FALSE(cc.isFree(Vec3(3.95, 1, 1)));
  EXPECT_TRUE(cc.segmentFree(Vec3(1, 1, 1), Vec3(3.85, 1, 1)));
  EXPECT_FALSE(cc.segmentFree(Vec3(1, 1, 1), Vec3(3.95, 1, 1)));
  EXPECT_FALSE(cc.segmentFree(Vec3(3.95, 1, 1), Vec3(1, 1, 1)));
}

TEST(CollisionChecker, CornerContactIsNotACollision) {
  // A 0.5 m body on 0.25 m voxels (binary-exact numbers, so the faces land exactly on lattice
  // planes) moving diagonally from (1.25, 1.25) to (1.75, 1.75): at t = 0.5 its trailing faces
  // leave voxels x = 4 and y = 4 exactly when its leading faces enter x = 7 and y = 7, so voxels
  // (7, 4) and (4, 7) touch the body at one instant only (along an edge): not a collision.
  OccupancyMapParams mp;
  mp.resolution_m = 0.25;
  OccupancyMap map(mp, Aabb(Vec3(0, 0, 0), Vec3(3, 3, 2)));
  const VoxelBlockRange& r = map.range();
  for (std::int64_t k = 0; k < r.count(); ++k) map.setState(r.fromLinear(k), VoxelState::kFree);
  map.setState(VoxelIndex(7, 4, 4), VoxelState::kOccupied);
  map.setState(VoxelIndex(4, 7, 4), VoxelState::kOccupied);
  RobotParams robot;
  robot.size_m = Vec3(0.5, 0.5, 0.3);
  const CollisionChecker cc(map, robot);
  const Vec3 a(1.25, 1.25, 1.125), b(1.75, 1.75, 1.125);
  EXPECT_TRUE(cc.segmentFree(a, b));
  std::vector<VoxelIndex> swept;
  cc.sweptVoxels(a, b, swept);
  VoxelSet got;
  for (const VoxelIndex& v : swept) got.insert(key(v));
  EXPECT_EQ(got, analyticSweep(a, b, cc.halfExtent_m(), map.resolution()));
  EXPECT_EQ(got.count({7, 4, 4}), 0u);
  // Per z layer: 2x2 at the start (faces on planes), slabs of 2 and 3 as the leading faces leave
  // the planes at once, then 2 and 3 more at t = 0.5.
  EXPECT_EQ(got.size(), 3u * (4 + 2 + 3 + 2 + 3));
  // One voxel further in, the body does overlap an obstacle.
  map.setState(VoxelIndex(7, 5, 4), VoxelState::kOccupied);
  EXPECT_FALSE(cc.segmentFree(a, b));
}

TEST(CollisionChecker, ClearanceFromEsdf) {
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(0, 0, 0), Vec3(4, 4, 2)));
  const VoxelBlockRange& r = map.range();
  for (std::int64_t k = 0; k < r.count(); ++k) map.setState(r.fromLinear(k), VoxelState::kFree);
  map.setState(VoxelIndex(10, 10, 5), VoxelState::kOccupied);
  const Esdf esdf(map);
  const CollisionChecker without(map, RobotParams{});
  EXPECT_FALSE(without.hasEsdf());
  EXPECT_EQ(without.clearance_m(Vec3(1, 1, 1)), std::numeric_limits<double>::infinity());
  const CollisionChecker cc(map, RobotParams{}, CollisionParams{}, &esdf);
  ASSERT_TRUE(cc.hasEsdf());
  const Vec3 obstacle = map.lattice().center(VoxelIndex(10, 10, 5));
  // At voxel centres the field is the distance between centres.
  EXPECT_NEAR(cc.clearance_m(obstacle + Vec3(1.0, 0, 0)), 1.0, 1e-9);
  // Along a segment passing 0.6 m from the obstacle centre, the minimum is at the closest centre.
  const double c =
      cc.segmentClearance_m(obstacle + Vec3(-1.0, 0.6, 0), obstacle + Vec3(1.0, 0.6, 0));
  EXPECT_NEAR(c, 0.6, 1e-9);
  EXPECT_GE(cc.segmentClearance_m(obstacle + Vec3(1.0, 0, 0), obstacle + Vec3(1.4, 0, 0)),
            1.0 - 1e-9);
}

TEST(CollisionChecker, VerticalExtraKeepsTheBoxOffAFenceTop) {
  // A fence along x = 2 whose voxels are occupied up to z = 1.2 and free above: the top of the
  // real fence may hide in the free voxel [1.2, 1.4), so with vertical_extra_m the box must stay
  // a whole voxel (0.1 + 0.1 m) above the last occupied one; sideways nothing changes.
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(0, 0, 0), Vec3(4, 4, 2.4)));
  const VoxelBlockRange& r = map.range();
  for (std::int64_t k = 0; k < r.count(); ++k) {
    const VoxelIndex i = r.fromLinear(k);
    map.setState(i, i.x() == 10 && i.z() < 6 ? VoxelState::kOccupied : VoxelState::kFree);
  }
  const CollisionChecker margin(map, RobotParams{}, CollisionParams{0.1});
  const CollisionChecker vertical(map, RobotParams{}, CollisionParams{0.1, 0.1});
  EXPECT_TRUE(vertical.halfExtent_m().isApprox(Vec3(0.3, 0.3, 0.25), 1e-12));
  EXPECT_TRUE(vertical.clearHalfExtent_m().isApprox(Vec3(0.3, 0.3, 0.35), 1e-12));
  // Over the fence: the margin alone lets the body's bottom rest at 1.30 m.
  EXPECT_TRUE(margin.isFree(Vec3(2.1, 2, 1.45)));
  EXPECT_FALSE(vertical.isFree(Vec3(2.1, 2, 1.45)));
  EXPECT_FALSE(vertical.isFree(Vec3(2.1, 2, 1.54)));
  EXPECT_TRUE(vertical.isFree(Vec3(2.1, 2, 1.55)));
  EXPECT_FALSE(vertical.segmentFree(Vec3(1, 2, 1.45), Vec3(3, 2, 1.45)));
  EXPECT_TRUE(vertical.segmentFree(Vec3(1, 2, 1.55), Vec3(3, 2, 1.55)));
  // Unknown voxels in the extra layers do not block; an unknown voxel in the box itself does.
  map.setState(VoxelIndex(5, 10, 9), VoxelState::kUnknown);  // [1.0, 1.2) x [2.0, 2.2) x [1.8, 2.0)
  EXPECT_TRUE(vertical.isFree(Vec3(1.1, 2.1, 1.55)));        // box top 1.80, extra to 1.90
  EXPECT_FALSE(vertical.isFree(Vec3(1.1, 2.1, 1.65)));       // box top 1.90
  // Beside the fence both stop at the same place.
  for (const CollisionChecker* cc : {&margin, &vertical}) {
    EXPECT_TRUE(cc->isFree(Vec3(1.7, 2, 0.8)));
    EXPECT_FALSE(cc->isFree(Vec3(1.71, 2, 0.8)));
  }
}

TEST(CollisionChecker, ParamsValidation) {
  const OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(0, 0, 0), Vec3(1, 1, 1)));
  try {
    const CollisionChecker cc(map, RobotParams{}, CollisionParams{-0.1});
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("collision.safety_margin_m"), std::string::npos);
  }
  try {
    const CollisionChecker cc(map, RobotParams{}, CollisionParams{0.1, -0.05});
    FAIL() << "expected ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("collision.vertical_extra_m"), std::string::npos);
  }
  RobotParams bad;
  bad.size_m = Vec3(0.4, -1.0, 0.3);
  EXPECT_THROW(CollisionChecker(map, bad), ConfigError);
}

}  // namespace
}  // namespace dep
