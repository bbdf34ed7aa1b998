// Esdf against a brute-force distance transform, on random maps and after incremental updates.

#include <gtest/gtest.h>

#include <algorithm>
#include <cmath>
#include <limits>
#include <string>

#include "analytic_scene.h"
#include "dep/core/config_error.h"
#include "dep/map/esdf.h"

namespace dep {
namespace {

bool isObstacle(VoxelState s, bool unknown_as_occupied) {
  return unknown_as_occupied ? s != VoxelState::kFree : s == VoxelState::kOccupied;
}

// Signed capped distance at every voxel by direct search: for each voxel, the nearest voxel of
// the opposite kind among all voxels within the cap's box (beyond it the value is the cap).
std::vector<double> bruteForce(const OccupancyMap& map, const EsdfParams& p) {
  const VoxelBlockRange& r = map.range();
  const double res = map.resolution();
  const int reach = static_cast<int>(std::ceil(p.max_distance_m / res)) + 1;
  std::vector<double> out(static_cast<std::size_t>(r.count()));
  for (std::int64_t k = 0; k < r.count(); ++k) {
    const VoxelIndex i = r.fromLinear(k);
    const bool obs = isObstacle(map.state(i), p.unknown_as_occupied);
    std::int64_t best = std::numeric_limits<std::int64_t>::max();
    const VoxelIndex lo = (i - VoxelIndex::Constant(reach)).cwiseMax(r.min);
    const VoxelIndex hi =
        (i + VoxelIndex::Constant(reach)).cwiseMin(r.min + r.dims - VoxelIndex::Ones());
    for (int z = lo.z(); z <= hi.z(); ++z) {
      for (int y = lo.y(); y <= hi.y(); ++y) {
        for (int x = lo.x(); x <= hi.x(); ++x) {
          if (isObstacle(map.state(VoxelIndex(x, y, z)), p.unknown_as_occupied) == obs) continue;
          const VoxelIndex d = VoxelIndex(x, y, z) - i;
          best = std::min<std::int64_t>(best, d.cast<std::int64_t>().squaredNorm());
        }
      }
    }
    const double dist =
        best == std::numeric_limits<std::int64_t>::max()
            ? p.max_distance_m
            : std::min(std::sqrt(static_cast<double>(best)) * res, p.max_distance_m);
    out[k] = obs ? -dist : dist;
  }
  return out;
}

void expectMatchesBruteForce(const Esdf& esdf, const OccupancyMap& map, const std::string& what) {
  const std::vector<double> want = bruteForce(map, esdf.params());
  const VoxelBlockRange& r = map.range();
  int bad = 0;
  for (std::int64_t k = 0; k < r.count() && bad < 10; ++k) {
    const double got = esdf.distance(r.fromLinear(k));
    if (std::abs(got - want[k]) > 1e-9) {
      ++bad;
      ADD_FAILURE() << what << ": voxel " << r.fromLinear(k).transpose() << " got " << got
                    << " want " << want[k];
    }
  }
}

void randomise(OccupancyMap& map, Rng& rng, const VoxelBlockRange& region, double p_occ,
               double p_unknown, MapUpdate& update) {
  for (std::int64_t k = 0; k < region.count(); ++k) {
    const VoxelIndex i = region.fromLinear(k);
    const double r = rng.uniform();
    map.setState(i,
                 r < p_occ ? VoxelState::kOccupied
                           : (r < p_occ + p_unknown ? VoxelState::kUnknown : VoxelState::kFree),
                 update);
  }
}

struct Case {
  double max_distance_m;
  bool unknown_as_occupied;
  double p_occ;
};

class EsdfBruteForce : public ::testing::TestWithParam<Case> {};

TEST_P(EsdfBruteForce, FullAndIncrementalMatchBruteForce) {
  const Case c = GetParam();
  EsdfParams params;
  params.max_distance_m = c.max_distance_m;
  params.unknown_as_occupied = c.unknown_as_occupied;
  // 24 x 20 x 10 voxels, not starting at the origin.
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(-1.3, 0.4, -0.6), Vec3(3.5, 4.4, 1.4)));
  Rng rng(17 + static_cast<std::uint64_t>(c.max_distance_m * 10));
  MapUpdate ignored;
  randomise(map, rng, map.range(), c.p_occ, 0.3, ignored);
  Esdf esdf(map, params);
  expectMatchesBruteForce(esdf, map, "full");
  for (int round = 0; round < 6; ++round) {
    MapUpdate u;
    if (round % 3 == 2) {
      // Scattered single flips across the map.
      for (int n = 0; n < 5; ++n) {
        const VoxelIndex i =
            map.range().min + VoxelIndex(static_cast<int>(rng.uniformIndex(map.range().dims.x())),
                                         static_cast<int>(rng.uniformIndex(map.range().dims.y())),
                                         static_cast<int>(rng.uniformIndex(map.range().dims.z())));
        const VoxelState s =
            map.state(i) == VoxelState::kOccupied ? VoxelState::kFree : VoxelState::kOccupied;
        map.setState(i, s, u);
      }
    } else {
      // A random block re-drawn (a new obstacle appears, an old one goes).
      const VoxelIndex size(1 + static_cast<int>(rng.uniformIndex(8)),
                            1 + static_cast<int>(rng.uniformIndex(8)),
                            1 + static_cast<int>(rng.uniformIndex(5)));
      const VoxelIndex lo =
          map.range().min +
          VoxelIndex(static_cast<int>(rng.uniformIndex(map.range().dims.x() - size.x() + 1)),
                     static_cast<int>(rng.uniformIndex(map.range().dims.y() - size.y() + 1)),
                     static_cast<int>(rng.uniformIndex(map.range().dims.z() - size.z() + 1)));
      randomise(map, rng, {lo, size}, round % 2 ? 0.6 : 0.05, 0.2, u);
    }
    const VoxelBlockRange recomputed = esdf.update(map, u);
    EXPECT_GT(recomputed.count(), 0);
    expectMatchesBruteForce(esdf, map, "after round " + std::to_string(round));
  }
}

INSTANTIATE_TEST_SUITE_P(
    Caps, EsdfBruteForce,
    ::testing::Values(Case{1.0, false, 0.03}, Case{1.0, true, 0.03}, Case{0.5, false, 0.05},
                      Case{0.5, true, 0.02}, Case{0.2, false, 0.1}, Case{2.0, false, 0.005},
                      Case{5.0, false, 0.001}, Case{0.7, true, 0.3}),
    [](const ::testing::TestParamInfo<Case>& param_info) {
      return "cap" +
             std::to_string(static_cast<int>(std::lround(param_info.param.max_distance_m * 10))) +
             "dm" + (param_info.param.unknown_as_occupied ? "_unknown_occ" : "") + "_" +
             std::to_string(param_info.index);
    });

// Single flips on a nearly empty map change voxels right up to the cap, so an update region one
// voxel too small (or a read window too small) shows up here for every cap.
TEST_P(EsdfBruteForce, SingleFlipsOnASparseMap) {
  const Case c = GetParam();
  EsdfParams params;
  params.max_distance_m = c.max_distance_m;
  params.unknown_as_occupied = c.unknown_as_occupied;
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(-1.3, 0.4, -0.6), Vec3(3.5, 4.4, 1.4)));
  MapUpdate ignored;
  for (std::int64_t k = 0; k < map.range().count(); ++k) {
    map.setState(map.range().fromLinear(k), VoxelState::kFree, ignored);
  }
  Esdf esdf(map, params);
  Rng rng(99);
  for (int n = 0; n < 12; ++n) {
    MapUpdate u;
    const VoxelIndex i =
        map.range().min + VoxelIndex(static_cast<int>(rng.uniformIndex(map.range().dims.x())),
                                     static_cast<int>(rng.uniformIndex(map.range().dims.y())),
                                     static_cast<int>(rng.uniformIndex(map.range().dims.z())));
    const VoxelState s = n % 3 == 2
                             ? (c.unknown_as_occupied ? VoxelState::kUnknown : VoxelState::kFree)
                             : VoxelState::kOccupied;
    map.setState(i, s, u);
    esdf.update(map, u);
    expectMatchesBruteForce(esdf, map, "after flip " + std::to_string(n));
  }
}

TEST(Esdf, DefaultsAndValidate) {
  const EsdfParams p;
  EXPECT_DOUBLE_EQ(p.max_distance_m, 2.0);
  EXPECT_FALSE(p.unknown_as_occupied);
  EXPECT_NO_THROW(p.validate());
  const OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(0, 0, 0), Vec3(1, 1, 1)));
  for (double bad : {0.0, -1.0, std::nan(""), 1000.0}) {
    EsdfParams q;
    q.max_distance_m = bad;
    try {
      Esdf esdf(map, q);
      ADD_FAILURE() << "no ConfigError for " << bad;
    } catch (const ConfigError& e) {
      EXPECT_NE(std::string(e.what()).find("esdf.max_distance_m"), std::string::npos);
    }
  }
}

TEST(Esdf, SingleObstacleValues) {
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(-2, -2, -2), Vec3(2, 2, 2)));
  MapUpdate u;
  map.setState({0, 0, 0}, VoxelState::kOccupied, u);
  Esdf esdf(map);  // cap 2 m
  EXPECT_DOUBLE_EQ(esdf.distance(VoxelIndex(0, 0, 0)), -0.2);
  EXPECT_DOUBLE_EQ(esdf.distance(VoxelIndex(1, 0, 0)), 0.2);
  EXPECT_DOUBLE_EQ(esdf.distance(VoxelIndex(1, 1, 0)), std::sqrt(2.0) * 0.2);
  EXPECT_DOUBLE_EQ(esdf.distance(VoxelIndex(3, 4, 0)), 1.0);
  EXPECT_DOUBLE_EQ(esdf.distance(VoxelIndex(9, 9, 9)), 2.0);  // beyond the cap
  EXPECT_EQ(esdf.squaredVoxels(VoxelIndex(3, 4, 0)), 25);
  EXPECT_EQ(esdf.capSquaredVoxels(), 100);
  // The interpolated field crosses zero on the obstacle's faces.
  EXPECT_NEAR(esdf.distance(Vec3(0.2, 0.1, 0.1)), 0.0, 1e-12);
  // Outside the grid: the nearest grid voxel's value.
  EXPECT_DOUBLE_EQ(esdf.distance(VoxelIndex(100, 0, 0)), esdf.distance(VoxelIndex(9, 0, 0)));
  // Removing it: everything at the cap again.
  MapUpdate v;
  map.setState({0, 0, 0}, VoxelState::kFree, v);
  esdf.update(map, v);
  EXPECT_DOUBLE_EQ(esdf.distance(VoxelIndex(0, 0, 0)), 2.0);
  EXPECT_DOUBLE_EQ(esdf.distance(VoxelIndex(1, 0, 0)), 2.0);
}

TEST(Esdf, UnknownAsOccupied) {
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(-2, -2, -2), Vec3(2, 2, 2)));
  EsdfParams p;
  p.unknown_as_occupied = true;
  Esdf esdf(map, p);
  EXPECT_DOUBLE_EQ(esdf.distance(VoxelIndex(0, 0, 0)), -2.0);  // all unknown: all obstacle
  MapUpdate u;
  map.setState({0, 0, 0}, VoxelState::kFree, u);
  EXPECT_TRUE(u.occupancy_flips.empty());     // unknown -> free is no occupancy flip...
  EXPECT_GT(esdf.update(map, u).count(), 0);  // ...but the field still updates
  EXPECT_DOUBLE_EQ(esdf.distance(VoxelIndex(0, 0, 0)), 0.2);
  EXPECT_DOUBLE_EQ(esdf.distance(VoxelIndex(1, 0, 0)), -0.2);
  EXPECT_DOUBLE_EQ(esdf.distance(VoxelIndex(2, 0, 0)), -0.4);
  // With the default, unknown space is not an obstacle.
  const Esdf plain(map);
  EXPECT_DOUBLE_EQ(plain.distance(VoxelIndex(1, 0, 0)), 2.0);
}

TEST(Esdf, NothingChangedNothingRecomputed) {
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(0, 0, 0), Vec3(2, 2, 2)));
  Esdf esdf(map);
  EXPECT_EQ(esdf.update(map, MapUpdate{}).count(), 0);
  const OccupancyMap other(OccupancyMapParams{}, Aabb(Vec3(0, 0, 0), Vec3(3, 2, 2)));
  EXPECT_THROW(esdf.update(other, MapUpdate{}), std::invalid_argument);
}

TEST(Esdf, IncrementalAfterIntegrationEqualsRecompute) {
  const CameraModel camera{CameraParams{}};
  const test::AnalyticScene scene = test::officeRoom();
  const Aabb bounds(Vec3(-3.5, -3.0, -0.2), Vec3(3.5, 3.0, 3.2));
  const std::vector<Pose> poses = {{Vec3(-1.9, -1.2, 1.2), 0.3}, {Vec3(-1.5, -0.9, 1.4), 0.9},
                                   {Vec3(-0.4, 1.6, 0.9), -1.1}, {Vec3(0.2, -1.8, 1.7), 2.0},
                                   {Vec3(-2.2, 1.9, 1.1), -0.6}, {Vec3(0.5, 0.0, 1.5), 3.0}};
  for (const bool unknown_as_occupied : {false, true}) {
    EsdfParams p;
    p.unknown_as_occupied = unknown_as_occupied;
    p.max_distance_m = 1.0;
    OccupancyMap map(OccupancyMapParams{}, bounds);
    Esdf esdf(map, p);
    MapUpdate pending;
    for (std::size_t f = 0; f < poses.size(); ++f) {
      const MapUpdate u = map.integrate(scene.render(camera, poses[f]), camera);
      pending.merge(u);
      if (f % 2 == 0) continue;  // every other update covers two merged frames
      esdf.update(map, pending);
      pending.clear();
      const Esdf fresh(map, p);
      for (std::int64_t k = 0; k < map.range().count(); ++k) {
        const VoxelIndex i = map.range().fromLinear(k);
        ASSERT_EQ(esdf.squaredVoxels(i), fresh.squaredVoxels(i))
            << "frame " << f << " voxel " << i.transpose();
      }
    }
    expectMatchesBruteForce(esdf, map, unknown_as_occupied ? "room, unknown" : "room");
  }
}

TEST(Esdf, InterpolationAndGradient) {
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(-2, -2, -1), Vec3(2, 2, 1)));
  Rng rng(23);
  MapUpdate u;
  for (int n = 0; n < 12; ++n) {
    map.setState(
        map.lattice().indexOf(Vec3(rng.uniform(-2, 2), rng.uniform(-2, 2), rng.uniform(-1, 1))),
        VoxelState::kOccupied, u);
  }
  const Esdf esdf(map);
  // At voxel centres the interpolation returns the stored values.
  for (std::int64_t k = 0; k < map.range().count(); k += 7) {
    const VoxelIndex i = map.range().fromLinear(k);
    EXPECT_NEAR(esdf.distance(map.lattice().center(i)), esdf.distance(i), 1e-12);
  }
  // Gradient = derivative of the interpolation (inside a cell, away from its faces).
  const double res = map.resolution();
  for (int n = 0; n < 300; ++n) {
    Vec3 p(rng.uniform(-1.8, 1.8), rng.uniform(-1.8, 1.8), rng.uniform(-0.8, 0.8));
    // Keep away from the cell boundaries of the interpolation (centre-to-centre cells).
    for (int a = 0; a < 3; ++a) {
      const double f = p[a] / res - 0.5 - std::floor(p[a] / res - 0.5);
      if (f < 0.05 || f > 0.95) p[a] += 0.1 * res;
    }
    const Vec3 g = esdf.gradient(p);
    Vec3 dist_grad;
    const double value = esdf.distanceAndGradient(p, dist_grad);
    EXPECT_DOUBLE_EQ(value, esdf.distance(p));
    EXPECT_LT((dist_grad - g).norm(), 1e-12);
    const double h = 1e-6;
    for (int a = 0; a < 3; ++a) {
      Vec3 e = Vec3::Zero();
      e[a] = h;
      const double fd = (esdf.distance(Vec3(p + e)) - esdf.distance(Vec3(p - e))) / (2 * h);
      EXPECT_NEAR(g[a], fd, 1e-5);
    }
  }
  // Near a lone obstacle the gradient points away from it.
  OccupancyMap one(OccupancyMapParams{}, Aabb(Vec3(-2, -2, -2), Vec3(2, 2, 2)));
  one.setState({0, 0, 0}, VoxelState::kOccupied);
  const Esdf e1(one);
  for (int n = 0; n < 100; ++n) {
    const Vec3 dir = Vec3(rng.normal(0, 1), rng.normal(0, 1), rng.normal(0, 1)).normalized();
    const Vec3 p = Vec3(0.1, 0.1, 0.1) + rng.uniform(0.4, 1.2) * dir;
    EXPECT_GT(e1.gradient(p).normalized().dot(dir), 0.8);
  }
}

}  // namespace
}  // namespace dep
