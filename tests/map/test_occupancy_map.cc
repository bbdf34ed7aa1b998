// OccupancyMap: parameters, grid geometry, log-odds clamping, per-frame update rules, dynamic
// clearing, clipping, MapUpdate contents, voxel classes.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>
#include <string>

#include "analytic_scene.h"
#include "dep/core/config_error.h"
#include "dep/map/occupancy_map.h"

namespace dep {
namespace {

float logit(double p) { return static_cast<float>(std::log(p / (1.0 - p))); }

std::string configErrorOf(const OccupancyMapParams& p, const Aabb& bounds) {
  try {
    OccupancyMap map(p, bounds);
  } catch (const ConfigError& e) {
    return e.what();
  }
  return "";
}

const Aabb kBounds(Vec3(-1.0, -3.0, -1.5), Vec3(6.0, 3.0, 1.5));

test::AnalyticScene wallAt(double x) {
  test::AnalyticScene s;
  s.planes.push_back({Vec3::UnitX(), x});
  return s;
}

TEST(OccupancyMapParams, DefaultsAreOctomaps) {
  const OccupancyMapParams p;
  EXPECT_DOUBLE_EQ(p.resolution_m, 0.2);
  EXPECT_DOUBLE_EQ(p.p_hit, 0.7);
  EXPECT_DOUBLE_EQ(p.p_miss, 0.4);
  EXPECT_DOUBLE_EQ(p.p_clamp_min, 0.12);
  EXPECT_DOUBLE_EQ(p.p_clamp_max, 0.97);
  EXPECT_DOUBLE_EQ(p.p_occupied, 0.5);
  EXPECT_EQ(p.ray_sampling, RaySampling::kSampled);
  EXPECT_NO_THROW(p.validate());
}

TEST(OccupancyMapParams, ValidateNamesTheField) {
  const auto bad = [](auto mutate, const std::string& field) {
    OccupancyMapParams p;
    mutate(p);
    const std::string msg = configErrorOf(p, kBounds);
    EXPECT_NE(msg.find("map." + field), std::string::npos) << "message: '" << msg << "'";
  };
  bad([](OccupancyMapParams& p) { p.resolution_m = 0.0; }, "resolution_m");
  bad([](OccupancyMapParams& p) { p.resolution_m = std::nan(""); }, "resolution_m");
  bad([](OccupancyMapParams& p) { p.p_hit = 0.5; }, "p_hit");
  bad([](OccupancyMapParams& p) { p.p_hit = 1.0; }, "p_hit");
  bad([](OccupancyMapParams& p) { p.p_miss = 0.5; }, "p_miss");
  bad([](OccupancyMapParams& p) { p.p_miss = 0.0; }, "p_miss");
  bad([](OccupancyMapParams& p) { p.p_occupied = 1.0; }, "p_occupied");
  bad([](OccupancyMapParams& p) { p.p_clamp_min = 0.6; }, "p_clamp_min");
  bad([](OccupancyMapParams& p) { p.p_clamp_max = 0.4; }, "p_clamp_max");
  OccupancyMapParams p;
  p.p_hit = 2.0;
  try {
    p.validate("planner.map");
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find("planner.map.p_hit"), std::string::npos);
  }
}

TEST(OccupancyMap, BadBoundsNameTheField) {
  const OccupancyMapParams p;
  EXPECT_NE(configErrorOf(p, Aabb()).find("bounds"), std::string::npos);
  EXPECT_NE(configErrorOf(p, Aabb(Vec3(0, 0, 0), Vec3(1, 0, 1))).find("bounds"), std::string::npos);
  EXPECT_NE(
      configErrorOf(p, Aabb(Vec3(0, 0, 0), Vec3(1, std::numeric_limits<double>::infinity(), 1)))
          .find("bounds"),
      std::string::npos);
  EXPECT_NE(configErrorOf(p, Aabb(Vec3(0, 0, 0), Vec3(1e4, 1e4, 1e3))).find("bounds"),
            std::string::npos);
}

TEST(OccupancyMap, GridCoversTheBoundsOnTheWorldLattice) {
  const OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(-1.05, 0.1, 0.0), Vec3(2.0, 1.01, 0.5)));
  EXPECT_EQ(map.range().min, VoxelIndex(-6, 0, 0));
  EXPECT_EQ(map.range().dims, VoxelIndex(16, 6, 3));
  EXPECT_TRUE(map.gridBox().contains(map.bounds().min));
  EXPECT_TRUE(map.gridBox().contains(map.bounds().max));
  EXPECT_EQ(map.lattice().indexOf(Vec3(-0.01, 0.0, 0.0)), VoxelIndex(-1, 0, 0));
  // Everything starts unknown; outside the grid is unknown too.
  EXPECT_EQ(map.state(VoxelIndex(0, 0, 0)), VoxelState::kUnknown);
  EXPECT_EQ(map.state(VoxelIndex(100, 0, 0)), VoxelState::kUnknown);
  EXPECT_EQ(map.state(Vec3(-50.0, 0.0, 0.0)), VoxelState::kUnknown);
  EXPECT_EQ(map.logOdds(VoxelIndex(100, 0, 0)), 0.0f);
  EXPECT_EQ(map.classify(VoxelIndex(100, 0, 0)), VoxelClass::kUnknownNormal);
  EXPECT_EQ(map.knownCount(), 0);
  EXPECT_DOUBLE_EQ(map.knownVolume_m3(), 0.0);
}

TEST(OccupancyMap, SetStateCountsAndUpdate) {
  OccupancyMap map(OccupancyMapParams{}, kBounds);
  MapUpdate u;
  EXPECT_TRUE(map.setState({1, 1, 1}, VoxelState::kOccupied, u));
  EXPECT_TRUE(map.setState({2, 1, 1}, VoxelState::kFree, u));
  EXPECT_FALSE(map.setState({2, 1, 1}, VoxelState::kFree, u));
  EXPECT_FALSE(map.setState({1000, 1, 1}, VoxelState::kFree, u));
  EXPECT_EQ(map.state(VoxelIndex(1, 1, 1)), VoxelState::kOccupied);
  EXPECT_EQ(map.logOdds({1, 1, 1}), logit(0.97));
  EXPECT_EQ(map.logOdds({2, 1, 1}), logit(0.12));
  EXPECT_EQ(map.knownCount(), 2);
  EXPECT_EQ(map.occupiedCount(), 1);
  EXPECT_NEAR(map.knownVolume_m3(), 2 * 0.008, 1e-12);
  EXPECT_EQ(u.state_changes, 2);
  EXPECT_EQ(u.newly_known, 2);
  EXPECT_EQ(u.voxels_updated, 0);
  ASSERT_EQ(u.occupancy_flips.size(), 1u);
  EXPECT_EQ(u.occupancy_flips[0], VoxelIndex(1, 1, 1));
  EXPECT_EQ(u.changed.min, VoxelIndex(1, 1, 1));
  EXPECT_EQ(u.changed.dims, VoxelIndex(2, 1, 1));
  EXPECT_NEAR((u.changed_box.min - Vec3(0.2, 0.2, 0.2)).norm(), 0.0, 1e-12);
  EXPECT_NEAR((u.changed_box.max - Vec3(0.6, 0.4, 0.4)).norm(), 0.0, 1e-12);
  MapUpdate v;
  EXPECT_TRUE(map.setState({1, 1, 1}, VoxelState::kUnknown, v));
  EXPECT_EQ(map.knownCount(), 1);
  EXPECT_EQ(map.occupiedCount(), 0);
  EXPECT_EQ(v.occupancy_flips.size(), 1u);
  EXPECT_EQ(v.newly_known, 0);
  u.merge(v);
  EXPECT_EQ(u.state_changes, 3);
  EXPECT_EQ(u.occupancy_flips.size(), 2u);
  map.clear();
  EXPECT_EQ(map.knownCount(), 0);
  EXPECT_EQ(map.state(VoxelIndex(2, 1, 1)), VoxelState::kUnknown);
}

TEST(OccupancyMap, ImageSizeMustMatchCameraAndPoseBeFinite) {
  OccupancyMap map(OccupancyMapParams{}, kBounds);
  const CameraModel camera{CameraParams{}};
  EXPECT_THROW(map.integrate(DepthImage(10, 10), camera), std::invalid_argument);
  DepthImage image(camera.width(), camera.height());
  image.body_pose.position_m.x() = std::numeric_limits<double>::quiet_NaN();
  EXPECT_THROW(map.integrate(image, camera), std::invalid_argument);
}

TEST(OccupancyMap, NanAndNonPositivePixelsAreIgnored) {
  OccupancyMap map(OccupancyMapParams{}, kBounds);
  const CameraModel camera{CameraParams{}};
  DepthImage image(camera.width(), camera.height());
  for (std::size_t i = 0; i < image.depth_m.size(); ++i) {
    image.depth_m[i] = i % 2 ? std::numeric_limits<float>::quiet_NaN() : (i % 3 ? 0.0f : -1.0f);
  }
  const MapUpdate u = map.integrate(image, camera);
  EXPECT_TRUE(u.empty());
  EXPECT_EQ(u.voxels_updated, 0);
  EXPECT_EQ(map.knownCount(), 0);
}

TEST(OccupancyMap, NoReturnIsFreeUpToRange) {
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(-1.0, -5.0, -3.0), Vec3(6.0, 5.0, 3.0)));
  const CameraModel camera{CameraParams{}};
  DepthImage image(camera.width(), camera.height());  // all +inf
  image.body_pose = {Vec3(0.1, 0.1, 0.1), 0.0};
  map.integrate(image, camera);
  EXPECT_EQ(map.occupiedCount(), 0);
  EXPECT_GT(map.knownCount(), 1000);
  EXPECT_EQ(map.state(Vec3(0.15, 0.1, 0.1)), VoxelState::kFree);  // the sensor's own voxel
  EXPECT_EQ(map.state(Vec3(3.7, 0.1, 0.1)), VoxelState::kFree);
  EXPECT_EQ(map.state(Vec3(4.5, 0.1, 0.1)), VoxelState::kUnknown);
  EXPECT_EQ(map.state(Vec3(-0.5, 0.1, 0.1)), VoxelState::kUnknown);  // behind the camera
  // Nothing beyond the range is known.
  const VoxelBlockRange& r = map.range();
  for (std::int64_t k = 0; k < r.count(); ++k) {
    const VoxelIndex i = r.fromLinear(k);
    if (map.state(i) == VoxelState::kUnknown) continue;
    EXPECT_LT(map.lattice().voxelBox(i).distance(Vec3(0.1, 0.1, 0.1)), 4.0);
  }
}

TEST(OccupancyMap, EachVoxelUpdatedOncePerFrameAndHitsWin) {
  // A slanted wall seen at grazing angles: many rays pass through voxels other rays end in.
  for (const RaySampling sampling : {RaySampling::kSampled, RaySampling::kPerPixel}) {
    OccupancyMapParams params;
    params.ray_sampling = sampling;
    OccupancyMap map(params, kBounds);
    const CameraModel camera{CameraParams{}};
    test::AnalyticScene scene;
    scene.planes.push_back({Vec3(1.0, 2.5, 0.3).normalized(), 1.13});
    const Pose pose{Vec3(0.05, 0.05, 0.05), 0.0};
    const DepthImage image = scene.render(camera, pose);
    const MapUpdate u = map.integrate(image, camera);
    std::set<std::int64_t> ends;
    const Isometry3 t = camera.cameraToWorld(pose);
    for (int v = 0; v < image.height; ++v) {
      for (int uu = 0; uu < image.width; ++uu) {
        const double d = image.at(uu, v);
        if (!std::isfinite(d)) continue;
        const Vec3 ray = camera.pixelRay(uu, v);
        const double biased = d + OccupancyMap::kSurfaceBias_m / ray.norm();
        const VoxelIndex i = map.lattice().indexOf(t * (biased * ray));
        if (map.contains(i)) ends.insert(map.range().linear(i));
      }
    }
    ASSERT_GT(ends.size(), 100u);
    std::int64_t known = 0;
    for (std::int64_t k = 0; k < map.range().count(); ++k) {
      const VoxelIndex i = map.range().fromLinear(k);
      if (map.state(i) == VoxelState::kUnknown) continue;
      ++known;
      // One update each: a single hit for end voxels, a single miss for the rest.
      if (ends.count(k)) {
        EXPECT_EQ(map.logOdds(i), logit(0.7));
      } else {
        EXPECT_EQ(map.logOdds(i), logit(0.4));
      }
    }
    EXPECT_EQ(u.voxels_updated, known);
    EXPECT_EQ(map.occupiedCount(), static_cast<std::int64_t>(ends.size()));
  }
}

TEST(OccupancyMap, LogOddsClampAndOccupiedTurnsFreeAfterNineMisses) {
  OccupancyMap map(OccupancyMapParams{}, kBounds);
  const CameraModel camera{CameraParams{}};
  const Pose pose{Vec3(0.05, 0.05, 0.05), 0.0};
  const DepthImage near = wallAt(2.07).render(camera, pose);
  const DepthImage far = wallAt(3.53).render(camera, pose);
  const VoxelIndex wall = map.lattice().indexOf(Vec3(2.07, 0.3, 0.3));
  const VoxelIndex before = map.lattice().indexOf(Vec3(1.0, 0.3, 0.3));
  for (int n = 0; n < 20; ++n) map.integrate(near, camera);
  EXPECT_EQ(map.logOdds(wall), logit(0.97));
  EXPECT_EQ(map.logOdds(before), logit(0.12));
  // Misses needed to go from the upper clamp below the threshold, in OctoMap's float arithmetic:
  // 3.476 - 9 * 0.405 < 0 < 3.476 - 8 * 0.405.
  int expected = 0;
  for (float l = logit(0.97); l >= logit(0.5); l = std::max(l + logit(0.4), logit(0.12))) {
    ++expected;
  }
  EXPECT_EQ(expected, 9);
  for (int n = 1; n <= 12; ++n) {
    const MapUpdate u = map.integrate(far, camera);
    EXPECT_EQ(map.state(wall), n < expected ? VoxelState::kOccupied : VoxelState::kFree) << n;
    if (n == expected) {
      EXPECT_GT(u.occupancy_flips.size(), 100u);  // the whole old wall at once
    }
  }
  float l = logit(0.97);
  for (int n = 0; n < 12; ++n) l = std::max(l + logit(0.4), logit(0.12));
  EXPECT_EQ(map.logOdds(wall), l);
  EXPECT_EQ(map.state(map.lattice().indexOf(Vec3(3.53, 0.3, 0.3))), VoxelState::kOccupied);
}

TEST(OccupancyMap, MovingObstacleIsClearedByLaterFreeRays) {
  const CameraModel camera{CameraParams{}};
  test::AnalyticScene with_box = wallAt(3.63);
  with_box.boxes.push_back(Aabb(Vec3(1.53, -0.41, -0.57), Vec3(1.97, 0.33, 0.49)));
  const test::AnalyticScene without_box = wallAt(3.63);
  const Pose pose{Vec3(0.05, 0.05, 0.05), 0.0};
  for (const RaySampling sampling : {RaySampling::kSampled, RaySampling::kPerPixel}) {
    OccupancyMapParams params;
    params.ray_sampling = sampling;
    OccupancyMap map(params, kBounds);
    map.integrate(with_box.render(camera, pose), camera);
    std::vector<VoxelIndex> box_voxels;
    for (std::int64_t k = 0; k < map.range().count(); ++k) {
      const VoxelIndex i = map.range().fromLinear(k);
      if (map.state(i) == VoxelState::kOccupied && map.lattice().center(i).x() < 3.0) {
        box_voxels.push_back(i);
      }
    }
    ASSERT_GT(box_voxels.size(), 10u);
    const DepthImage empty = without_box.render(camera, pose);
    // One hit (0.85) survives two misses (0.85 - 0.81 >= 0) and goes with the third.
    map.integrate(empty, camera);
    map.integrate(empty, camera);
    for (const VoxelIndex& i : box_voxels) EXPECT_EQ(map.state(i), VoxelState::kOccupied);
    const MapUpdate u = map.integrate(empty, camera);
    for (const VoxelIndex& i : box_voxels) EXPECT_EQ(map.state(i), VoxelState::kFree);
    EXPECT_EQ(u.occupancy_flips.size(), box_voxels.size());
  }
}

TEST(OccupancyMap, EverHitMarksEndVoxelsAndOutlivesLaterMisses) {
  const CameraModel camera{CameraParams{}};
  test::AnalyticScene with_box = wallAt(3.63);
  with_box.boxes.push_back(Aabb(Vec3(1.53, -0.41, -0.57), Vec3(1.97, 0.33, 0.49)));
  const Pose pose{Vec3(0.05, 0.05, 0.05), 0.0};
  OccupancyMap map(OccupancyMapParams{}, kBounds);
  map.integrate(with_box.render(camera, pose), camera);
  // After one frame a voxel is hit exactly when it is occupied: hits win within a frame.
  std::vector<VoxelIndex> box_voxels;
  for (std::int64_t k = 0; k < map.range().count(); ++k) {
    const VoxelIndex i = map.range().fromLinear(k);
    ASSERT_EQ(map.everHit(i), map.state(i) == VoxelState::kOccupied) << k;
    if (map.everHit(i) && map.lattice().center(i).x() < 3.0) box_voxels.push_back(i);
  }
  ASSERT_GT(box_voxels.size(), 10u);
  EXPECT_EQ(map.everHitData()[map.range().linear(box_voxels.front())], 1);
  // The box goes; three frames of misses free its voxels, which stay marked as hit.
  const DepthImage empty = wallAt(3.63).render(camera, pose);
  for (int frame = 0; frame < 3; ++frame) map.integrate(empty, camera);
  for (const VoxelIndex& i : box_voxels) {
    EXPECT_EQ(map.state(i), VoxelState::kFree);
    EXPECT_TRUE(map.everHit(i));
  }
  // Set directly: occupied counts as a hit, free does not, unknown and clear() forget it.
  const VoxelIndex far = map.lattice().indexOf(Vec3(5.5, 2.5, 1.2));
  ASSERT_EQ(map.state(far), VoxelState::kUnknown);
  map.setState(far, VoxelState::kFree);
  EXPECT_FALSE(map.everHit(far));
  map.setState(far, VoxelState::kOccupied);
  map.setState(far, VoxelState::kFree);
  EXPECT_TRUE(map.everHit(far));
  map.setState(far, VoxelState::kUnknown);
  EXPECT_FALSE(map.everHit(far));
  map.clear();
  for (const VoxelIndex& i : box_voxels) EXPECT_FALSE(map.everHit(i));
  EXPECT_FALSE(map.everHit(map.range().min - VoxelIndex::Ones())) << "outside the grid";
}

TEST(OccupancyMap, MapUpdateReportsWhatChanged) {
  OccupancyMap map(OccupancyMapParams{}, kBounds);
  const CameraModel camera{CameraParams{}};
  test::AnalyticScene scene = wallAt(3.07);
  scene.spheres.push_back({Vec3(1.6, 0.4, 0.1), 0.35});
  const DepthImage image = scene.render(camera, {Vec3(0.05, 0.05, 0.05), 0.2});
  const MapUpdate u = map.integrate(image, camera);
  EXPECT_EQ(u.newly_known, map.knownCount());
  EXPECT_EQ(u.state_changes, map.knownCount());
  EXPECT_EQ(static_cast<std::int64_t>(u.occupancy_flips.size()), map.occupiedCount());
  VoxelIndex lo = VoxelIndex::Constant(1 << 30), hi = VoxelIndex::Constant(-(1 << 30));
  for (std::int64_t k = 0; k < map.range().count(); ++k) {
    const VoxelIndex i = map.range().fromLinear(k);
    if (map.state(i) == VoxelState::kUnknown) continue;
    lo = lo.cwiseMin(i);
    hi = hi.cwiseMax(i);
  }
  EXPECT_EQ(u.changed.min, lo);
  EXPECT_EQ(u.changed.dims, VoxelIndex(hi - lo + VoxelIndex::Ones()));
  const Aabb box = map.lattice().voxelBox(lo);
  EXPECT_NEAR((u.changed_box.min - box.min).norm(), 0.0, 1e-9);
  // The same frame again: log-odds move, no state does.
  const MapUpdate again = map.integrate(image, camera);
  EXPECT_TRUE(again.empty());
  EXPECT_TRUE(again.occupancy_flips.empty());
  EXPECT_EQ(again.changed.count(), 0);
  EXPECT_TRUE(again.changed_box.empty());
  EXPECT_GT(again.voxels_updated, 0);
}

TEST(OccupancyMap, EndPointsOutsideTheGridAreClipped) {
  const CameraModel camera{CameraParams{}};
  // The wall at x = 5.5 lies outside a grid ending at x = 3: free up to the grid face.
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(-1.0, -3.0, -1.5), Vec3(3.0, 3.0, 1.5)));
  map.integrate(wallAt(5.5).render(camera, {Vec3(0.05, 0.05, 0.05), 0.0}), camera);
  EXPECT_EQ(map.occupiedCount(), 0);
  EXPECT_EQ(map.state(Vec3(2.9, 0.1, 0.1)), VoxelState::kFree);  // the exit voxel itself
  EXPECT_EQ(map.state(Vec3(1.5, 0.1, 0.1)), VoxelState::kFree);
}

TEST(OccupancyMap, SensorOutsideTheGrid) {
  const CameraModel camera{CameraParams{}};
  // The sensor at x = -1.9 looks into a grid starting at x = -1; the wall is inside.
  OccupancyMap map(OccupancyMapParams{}, kBounds);
  map.integrate(wallAt(1.07).render(camera, {Vec3(-1.9, 0.05, 0.05), 0.0}), camera);
  EXPECT_GT(map.occupiedCount(), 100);
  EXPECT_EQ(map.state(Vec3(1.07, 0.1, 0.1)), VoxelState::kOccupied);
  EXPECT_EQ(map.state(Vec3(-0.9, 0.1, 0.1)), VoxelState::kFree);
  EXPECT_EQ(map.state(Vec3(0.5, 0.1, 0.1)), VoxelState::kFree);
  EXPECT_EQ(map.state(Vec3(1.5, 0.1, 0.1)), VoxelState::kUnknown);
}

TEST(OccupancyMap, ToStringNames) {
  EXPECT_EQ(toString(VoxelState::kOccupied), "occupied");
  EXPECT_EQ(toString(VoxelClass::kUnknownSurface), "unknown_surface");
  EXPECT_EQ(toString(VoxelClass::kUnknownFrontier), "unknown_frontier");
}

// --- Voxel classes ---

TEST(VoxelClasses, HandBuiltNeighbourhoods) {
  OccupancyMap map(OccupancyMapParams{}, kBounds);
  const VoxelIndex c(5, 0, 0);
  EXPECT_EQ(map.classify(c), VoxelClass::kUnknownNormal);
  // Diagonal neighbours do not count.
  map.setState(c + VoxelIndex(1, 1, 0), VoxelState::kFree);
  map.setState(c + VoxelIndex(1, 1, 1), VoxelState::kOccupied);
  EXPECT_EQ(map.classify(c), VoxelClass::kUnknownNormal);
  // An occupied face neighbour alone: still normal.
  map.setState(c + VoxelIndex(0, 0, -1), VoxelState::kOccupied);
  EXPECT_EQ(map.classify(c), VoxelClass::kUnknownNormal);
  // Add a free face neighbour: surface.
  map.setState(c + VoxelIndex(0, -1, 0), VoxelState::kFree);
  EXPECT_EQ(map.classify(c), VoxelClass::kUnknownSurface);
  // Remove the occupied one: frontier.
  map.setState(c + VoxelIndex(0, 0, -1), VoxelState::kUnknown);
  EXPECT_EQ(map.classify(c), VoxelClass::kUnknownFrontier);
  // Known voxels classify as themselves.
  map.setState(c, VoxelState::kFree);
  EXPECT_EQ(map.classify(c), VoxelClass::kFree);
  map.setState(c, VoxelState::kOccupied);
  EXPECT_EQ(map.classify(c), VoxelClass::kOccupied);
  // A voxel on the grid's corner: the neighbours outside count as unknown.
  const VoxelIndex corner = map.range().min;
  map.setState(corner + VoxelIndex(1, 0, 0), VoxelState::kFree);
  EXPECT_EQ(map.classify(corner), VoxelClass::kUnknownFrontier);
}

TEST(VoxelClasses, RandomMapMatchesNaiveClassification) {
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(-0.5, -0.7, 0.0), Vec3(1.9, 1.3, 1.0)));
  Rng rng(9);
  for (std::int64_t k = 0; k < map.range().count(); ++k) {
    const double r = rng.uniform();
    map.setState(
        map.range().fromLinear(k),
        r < 0.2 ? VoxelState::kOccupied : (r < 0.5 ? VoxelState::kFree : VoxelState::kUnknown));
  }
  int counts[5] = {};
  for (std::int64_t k = 0; k < map.range().count(); ++k) {
    const VoxelIndex i = map.range().fromLinear(k);
    VoxelClass want;
    if (map.state(i) == VoxelState::kFree) {
      want = VoxelClass::kFree;
    } else if (map.state(i) == VoxelState::kOccupied) {
      want = VoxelClass::kOccupied;
    } else {
      bool free = false, occ = false;
      for (int a = 0; a < 3; ++a) {
        for (int s : {-1, 1}) {
          VoxelIndex n = i;
          n[a] += s;
          free |= map.state(n) == VoxelState::kFree;
          occ |= map.state(n) == VoxelState::kOccupied;
        }
      }
      want = free && occ ? VoxelClass::kUnknownSurface
                         : (free ? VoxelClass::kUnknownFrontier : VoxelClass::kUnknownNormal);
    }
    EXPECT_EQ(map.classify(i), want);
    ++counts[static_cast<int>(want)];
  }
  for (int c = 0; c < 5; ++c) EXPECT_GT(counts[c], 0) << "class " << c << " not exercised";
}

TEST(VoxelClasses, FrontierAndSurfaceAfterIntegration) {
  // After one frame of a wall: unknown voxels just beyond the frustum's side next to free space
  // are frontier; unknown voxels behind the wall next to both wall and free space are surface.
  OccupancyMap map(OccupancyMapParams{}, kBounds);
  const CameraModel camera{CameraParams{}};
  map.integrate(wallAt(2.07).render(camera, {Vec3(0.05, 0.05, 0.05), 0.0}), camera);
  int frontier = 0, surface = 0;
  for (std::int64_t k = 0; k < map.range().count(); ++k) {
    const VoxelIndex i = map.range().fromLinear(k);
    const VoxelClass c = map.classify(i);
    frontier += c == VoxelClass::kUnknownFrontier;
    surface += c == VoxelClass::kUnknownSurface;
    if (c == VoxelClass::kUnknownSurface) {
      EXPECT_GE(map.lattice().center(i).x(), 1.9);
    }
  }
  EXPECT_GT(frontier, 50);
  EXPECT_GT(surface, 0);
}

}  // namespace
}  // namespace dep
