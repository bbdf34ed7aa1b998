#include <gtest/gtest.h>

#include <numbers>

#include "dep/map/occupancy_map.h"
#include "dep/session/coverage.h"
#include "dep/sim/ground_truth.h"
#include "dep/sim/ray_scene.h"
#include "dep/sim/triangle_mesh.h"

namespace dep {
namespace {

// A closed 6 x 4 x 2.6 m room with a pillar, walls off voxel boundaries.
TriangleMesh room() {
  TriangleMesh m;
  auto add = [&m](const Vec3& size, const Vec3& center) {
    m.append(makeBoxMesh(size), makeIsometry(center, Vec3::Zero()));
  };
  add({6.3, 4.3, 0.15}, {0.0, 0.0, -0.05});  // floor
  add({6.3, 4.3, 0.15}, {0.0, 0.0, 2.63});   // ceiling
  add({0.15, 4.3, 2.7}, {-3.03, 0.0, 1.3});
  add({0.15, 4.3, 2.7}, {3.07, 0.0, 1.3});
  add({6.3, 0.15, 2.7}, {0.0, -2.03, 1.3});
  add({6.3, 0.15, 2.7}, {0.0, 2.07, 1.3});
  add({0.5, 0.5, 2.7}, {1.1, 0.3, 1.3});  // pillar
  return m;
}

const Aabb kBounds(Vec3(-3.2, -2.2, -0.2), Vec3(3.2, 2.2, 2.8));

TEST(Coverage, MapBuiltFromGroundTruthCoversEverything) {
  const RayScene scene(room());
  const GroundTruth truth(scene, RobotParams{}, kBounds, 0.2);
  const ObservableSet o = truth.observableSet(Vec3(-1.5, -1.0, 1.0));
  ASSERT_GT(o.free_count, 1000);
  ASSERT_GT(o.occupied_count, 100);
  OccupancyMap map(OccupancyMapParams{}, kBounds);
  CoverageTracker tracker(o);
  MapUpdate update;
  for (std::int64_t k = 0; k < truth.grid().range.count(); ++k) {
    const VoxelIndex v = truth.grid().range.fromLinear(k);
    map.setState(v, truth.grid().isOccupied(v) ? VoxelState::kOccupied : VoxelState::kFree, update);
  }
  tracker.update(map, update);
  EXPECT_DOUBLE_EQ(computeCoverage(map, o), 1.0);
  EXPECT_DOUBLE_EQ(tracker.coverage(), 1.0);
  EXPECT_EQ(tracker.covered(), tracker.size());
}

TEST(Coverage, EmptyMapCoversNothingAndHalfMapIsCountedExactly) {
  const RayScene scene(room());
  const GroundTruth truth(scene, RobotParams{}, kBounds, 0.2);
  const ObservableSet o = truth.observableSet(Vec3(-1.5, -1.0, 1.0));
  OccupancyMap map(OccupancyMapParams{}, kBounds);
  EXPECT_DOUBLE_EQ(computeCoverage(map, o), 0.0);
  // Mark only O's voxels with x < 0 as known: coverage is exactly their share.
  MapUpdate update;
  std::int64_t west = 0;
  for (const VoxelIndex& v : o.voxels) {
    if (v.x() < 0) {
      map.setState(v, VoxelState::kFree, update);
      ++west;
    }
  }
  CoverageTracker tracker(o);
  tracker.update(map, update);
  const double expected = static_cast<double>(west) / static_cast<double>(o.voxels.size());
  EXPECT_DOUBLE_EQ(computeCoverage(map, o), expected);
  EXPECT_DOUBLE_EQ(tracker.coverage(), expected);
}

TEST(Coverage, IncrementalTrackerMatchesBruteForceOverRealFrames) {
  const RayScene scene(room());
  const GroundTruth truth(scene, RobotParams{}, kBounds, 0.2);
  const ObservableSet o = truth.observableSet(Vec3(-1.5, -1.0, 1.0));
  const CameraModel camera{CameraParams{}};
  OccupancyMap map(OccupancyMapParams{}, kBounds);
  CoverageTracker tracker(o);
  MapUpdate update;
  double last = 0.0;
  for (int i = 0; i < 16; ++i) {
    DepthImage frame(camera.width(), camera.height());
    frame.body_pose.position_m = Vec3(-1.5 + 0.15 * i, -1.0, 1.0);
    frame.body_pose.yaw_rad = i * std::numbers::pi / 8.0;
    scene.renderDepth(camera, frame.body_pose, &frame);
    map.integrate(frame, camera, update);
    tracker.update(map, update);
    EXPECT_DOUBLE_EQ(tracker.coverage(), computeCoverage(map, o)) << "frame " << i;
    EXPECT_GE(tracker.coverage(), last);
    last = tracker.coverage();
  }
  EXPECT_GT(last, 0.6);
}

}  // namespace
}  // namespace dep

namespace dep {
namespace {

TEST(Coverage, ObservableAreaCountsVoxelColumnsOnce) {
  ObservableSet o;
  o.lattice = VoxelLattice(0.2);
  // Three columns, one of them three voxels tall.
  o.voxels = {{0, 0, 0}, {0, 0, 1}, {0, 0, 2}, {1, 0, 0}, {5, 7, 3}};
  EXPECT_NEAR(observableArea_m2(o), 3 * 0.04, 1e-12);
}

TEST(Coverage, LowerBoundTimeIsTheSweptStripOverTheTopSpeed) {
  // 200 m^2, r = 4 m, 0.3 m/s: L = (200 - 16 pi) / 8 m.
  EXPECT_NEAR(lowerBoundTime_s(200.0, 4.0, 0.3), (200.0 - 16.0 * std::numbers::pi) / 8.0 / 0.3,
              1e-9);
  EXPECT_DOUBLE_EQ(lowerBoundTime_s(10.0, 4.0, 0.3), 0.0);  // one view sees it all
}

}  // namespace
}  // namespace dep
