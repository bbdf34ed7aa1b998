// GroundTruth: the truth grid against a brute-force rasteriser, the observable set on analytic
// rooms (closed room, narrow and wide doorways), collisions and clearances.

#include <gtest/gtest.h>

#include <cmath>
#include <limits>
#include <set>

#include "dep/core/config_error.h"
#include "dep/sim/ground_truth.h"
#include "runtime_test_util.h"

namespace dep {
namespace {

using test::addBox;
using test::addQuad;
using test::addTriangle;

TEST(TruthGrid, MatchesBruteForceOnRandomTriangles) {
  Rng rng(31);
  TriangleMesh mesh;
  const Aabb region(Vec3(0, 0, 0), Vec3(3, 2, 1.5));
  for (int i = 0; i < 60; ++i) {
    const Vec3 m = test::randomPoint(rng, region);
    const double s = i % 10 == 0 ? 1.5 : 0.3;
    addTriangle(&mesh, m + s * test::randomDirection(rng), m + s * test::randomDirection(rng),
                m + s * test::randomDirection(rng));
  }
  RayScene scene(mesh);
  const GroundTruth truth(scene, RobotParams{}, region, 0.2);
  const TruthGrid& g = truth.grid();
  ASSERT_EQ(g.range.min, VoxelIndex(0, 0, 0));
  ASSERT_EQ(g.range.dims, VoxelIndex(15, 10, 8));
  int occupied = 0;
  for (std::int64_t k = 0; k < g.range.count(); ++k) {
    const VoxelIndex i = g.range.fromLinear(k);
    bool brute = false;
    for (std::size_t t = 0; t < mesh.triangleCount() && !brute; ++t) {
      const auto tri = mesh.triangle(t);
      brute = triangleIntersectsBox(tri[0], tri[1], tri[2], g.lattice.voxelBox(i));
    }
    ASSERT_EQ(g.isOccupied(i), brute) << i.transpose();
    occupied += brute;
  }
  EXPECT_GT(occupied, 100);
  EXPECT_FALSE(g.isOccupied(VoxelIndex(-1, 0, 0)));  // outside the range
}

TEST(TruthGrid, AnalyticQuad) {
  TriangleMesh mesh;
  // x = 1.125 is mid-voxel at 0.25 m; y, z in [0.1, 0.9] cover voxels 0..3.
  addQuad(&mesh, Vec3(1.125, 0.1, 0.1), Vec3(1.125, 0.9, 0.1), Vec3(1.125, 0.9, 0.9),
          Vec3(1.125, 0.1, 0.9));
  RayScene scene(mesh);
  const GroundTruth truth(scene, RobotParams{}, Aabb(Vec3(0, 0, 0), Vec3(2, 2, 2)), 0.25);
  int count = 0;
  const TruthGrid& g = truth.grid();
  for (std::int64_t k = 0; k < g.range.count(); ++k) {
    const VoxelIndex i = g.range.fromLinear(k);
    const bool expected = i.x() == 4 && i.y() <= 3 && i.z() <= 3;
    EXPECT_EQ(g.isOccupied(i), expected) << i.transpose();
    count += g.isOccupied(i);
  }
  EXPECT_EQ(count, 16);
}

// A closed room with inner faces at x, y in {x0, x1} / {0.125, 4.875}, floor top 0.125 and
// ceiling 2.375, walls 0.25 thick. All coordinates are multiples of 1/8, exact in float.
void addRoom(TriangleMesh* m, double x0, double x1) {
  const double t = 0.25;
  addBox(m, Aabb(Vec3(x0 - t, -0.125, -0.125), Vec3(x1 + t, 5.125, 0.125)));  // floor
  addBox(m, Aabb(Vec3(x0 - t, -0.125, 2.375), Vec3(x1 + t, 5.125, 2.625)));   // ceiling
  addBox(m, Aabb(Vec3(x0 - t, -0.125, -0.125), Vec3(x0, 5.125, 2.625)));      // west
  addBox(m, Aabb(Vec3(x1, -0.125, -0.125), Vec3(x1 + t, 5.125, 2.625)));      // east
  addBox(m, Aabb(Vec3(x0 - t, -0.125, -0.125), Vec3(x1 + t, 0.125, 2.625)));  // south
  addBox(m, Aabb(Vec3(x0 - t, 4.875, -0.125), Vec3(x1 + t, 5.125, 2.625)));   // north
}

TEST(ObservableSet, ClosedRoomIsItsInteriorPlusTheWallsAround) {
  TriangleMesh mesh;
  addRoom(&mesh, 0.125, 4.875);
  RayScene scene(mesh);
  const Aabb bounds(Vec3(-0.5, -0.5, -0.25), Vec3(5.5, 5.5, 2.75));
  const GroundTruth truth(scene, RobotParams{}, bounds, 0.25);
  const ObservableSet o = truth.observableSet(Vec3(2.5, 2.5, 1.2));
  // Interior voxels 1..18 in x and y, 1..8 in z; the shell 0..19 x 0..19 x 0..9 around them.
  std::int64_t free_expected = 0;
  std::int64_t occ_expected = 0;
  for (std::int64_t k = 0; k < o.range.count(); ++k) {
    const VoxelIndex i = o.range.fromLinear(k);
    const bool interior =
        i.x() >= 1 && i.x() <= 18 && i.y() >= 1 && i.y() <= 18 && i.z() >= 1 && i.z() <= 8;
    const bool shell = !interior && i.x() >= 0 && i.x() <= 19 && i.y() >= 0 && i.y() <= 19 &&
                       i.z() >= 0 && i.z() <= 9;
    ASSERT_EQ(o.member[static_cast<std::size_t>(k)] != 0, interior || shell) << i.transpose();
    if (shell) {
      ASSERT_TRUE(truth.grid().isOccupied(i)) << i.transpose();
    }
    if (interior) {
      ASSERT_FALSE(truth.grid().isOccupied(i)) << i.transpose();
    }
    free_expected += interior;
    occ_expected += shell;
  }
  EXPECT_EQ(free_expected, 18 * 18 * 8);
  EXPECT_EQ(o.free_count, free_expected);
  EXPECT_EQ(o.occupied_count, occ_expected);
  EXPECT_EQ(static_cast<std::int64_t>(o.voxels.size()), free_expected + occ_expected);
  for (std::size_t j = 1; j < o.voxels.size(); ++j) {
    ASSERT_LT(o.range.linear(o.voxels[j - 1]), o.range.linear(o.voxels[j]));
  }
}

// Two rooms x in [0.125, 4.875] and [5.125, 9.875] sharing a wall with a door y in [y0, y1].
TriangleMesh twoRooms(double y0, double y1) {
  TriangleMesh mesh;
  const double t = 0.25;
  addBox(&mesh, Aabb(Vec3(-0.125, -0.125, -0.125), Vec3(10.125, 5.125, 0.125)));
  addBox(&mesh, Aabb(Vec3(-0.125, -0.125, 2.375), Vec3(10.125, 5.125, 2.625)));
  addBox(&mesh, Aabb(Vec3(-0.125, -0.125, -0.125), Vec3(0.125, 5.125, 2.625)));
  addBox(&mesh, Aabb(Vec3(9.875, -0.125, -0.125), Vec3(10.125, 5.125, 2.625)));
  addBox(&mesh, Aabb(Vec3(-0.125, -0.125, -0.125), Vec3(10.125, 0.125, 2.625)));
  addBox(&mesh, Aabb(Vec3(-0.125, 4.875, -0.125), Vec3(10.125, 5.125, 2.625)));
  addBox(&mesh, Aabb(Vec3(4.875, -0.125, -0.125), Vec3(4.875 + t, y0, 2.625)));  // shared wall
  addBox(&mesh, Aabb(Vec3(4.875, y1, -0.125), Vec3(4.875 + t, 5.125, 2.625)));
  return mesh;
}

TEST(ObservableSet, DoorwayNarrowerThanTheRobotExcludesTheOtherRoom) {
  const Aabb bounds(Vec3(-0.5, -0.5, -0.25), Vec3(10.5, 5.5, 2.75));
  const Vec3 start(2.5, 2.5, 1.2);
  {
    RayScene scene(twoRooms(2.375, 2.625));  // 0.25 m door, robot 0.4 m wide
    const GroundTruth truth(scene, RobotParams{}, bounds, 0.25);
    const ObservableSet o = truth.observableSet(start);
    EXPECT_EQ(o.free_count, 18 * 18 * 8);
    for (const VoxelIndex& i : o.voxels) ASSERT_LE(i.x(), 20) << i.transpose();
    // Started in the other room, the set mirrors.
    const ObservableSet other = truth.observableSet(Vec3(7.5, 2.5, 1.2));
    EXPECT_EQ(other.free_count, 18 * 18 * 8);
    for (const VoxelIndex& i : other.voxels) ASSERT_GE(i.x(), 19) << i.transpose();
  }
  {
    RayScene scene(twoRooms(2.0, 2.75));  // 0.75 m door: the robot passes
    const GroundTruth truth(scene, RobotParams{}, bounds, 0.25);
    const ObservableSet o = truth.observableSet(start);
    EXPECT_GT(o.free_count, 2 * 18 * 18 * 8);
    bool far_side = false;
    for (const VoxelIndex& i : o.voxels) far_side = far_side || i.x() >= 30;
    EXPECT_TRUE(far_side);
  }
}

TEST(ObservableSet, StartChecks) {
  TriangleMesh mesh;
  addRoom(&mesh, 0.125, 4.875);
  RayScene scene(mesh);
  const Aabb bounds(Vec3(-0.5, -0.5, -0.25), Vec3(5.5, 5.5, 2.75));
  const GroundTruth truth(scene, RobotParams{}, bounds, 0.25);
  EXPECT_THROW((void)truth.observableSet(Vec3(0.1, 2.5, 1.2)), ConfigError);  // in the wall
  EXPECT_THROW((void)truth.observableSet(Vec3(9.0, 2.5, 1.2)), ConfigError);  // out of bounds
  // Coarse voxels (0.5 m, larger than the robot): the start's voxel centre is blocked (its box
  // reaches 4.95 > 4.875) but the start fits; the fill seeds from a neighbour.
  const GroundTruth coarse(scene, RobotParams{}, bounds, 0.5);
  const ObservableSet o = coarse.observableSet(Vec3(4.6, 2.6, 1.1));
  EXPECT_GT(o.free_count, 50);
  EXPECT_THROW(GroundTruth(scene, RobotParams{}, Aabb(), 0.25), ConfigError);
  EXPECT_THROW(GroundTruth(scene, RobotParams{}, bounds, 0.0), ConfigError);
}

TEST(GroundTruth, CollisionsAndClearances) {
  TriangleMesh mesh;
  addQuad(&mesh, Vec3(1, -5, -5), Vec3(1, 5, -5), Vec3(1, 5, 5), Vec3(1, -5, 5));  // wall x = 1
  RayScene scene(mesh);
  const GroundTruth truth(scene, RobotParams{}, Aabb(Vec3(-2, -2, -2), Vec3(2, 2, 2)), 0.2);
  EXPECT_FALSE(truth.collidesStatic(Vec3(0.75, 0, 0)));
  EXPECT_TRUE(truth.collidesStatic(Vec3(0.85, 0, 0)));
  EXPECT_TRUE(truth.collidesStatic(Vec3(1.15, 0, 0)));
  EXPECT_NEAR(truth.staticClearance(Vec3(0.5, 0, 0), 4.0), 0.3, 1e-6);
  EXPECT_NEAR(truth.staticClearance(Vec3(-1.5, 0, 0), 4.0), 2.3, 1e-6);
  EXPECT_DOUBLE_EQ(truth.staticClearance(Vec3(-1.5, 0, 0), 1.0), 1.0);
  EXPECT_EQ(truth.staticClearance(Vec3(0.9, 0, 0), 4.0), 0.0);

  WalkerSpec s;
  s.name = "p";
  s.waypoints_m = {Vec3(2, 0, 0), Vec3(2, 3, 0)};
  s.start_delay_s = 1e9;  // stands still at (2, 0, 0): box [1.75, 2.25] x [-0.25, 0.25] x [0, 1.8]
  const std::vector<Walker> walkers{Walker(s)};
  EXPECT_FALSE(truth.collidesWalker(Vec3(1.5, 0, 1), walkers));
  EXPECT_NEAR(truth.walkerClearance(Vec3(1.5, 0, 1), walkers), 0.05, 1e-12);
  EXPECT_TRUE(truth.collidesWalker(Vec3(1.6, 0, 1), walkers));
  EXPECT_EQ(truth.walkerClearance(Vec3(1.6, 0, 1), walkers), 0.0);
  // Above the walker's head (1.8 m + 0.15 m half height).
  EXPECT_FALSE(truth.collidesWalker(Vec3(2, 0, 2.0), walkers));
  EXPECT_EQ(truth.walkerClearance(Vec3(0, 0, 1), {}), std::numeric_limits<double>::infinity());
}

}  // namespace
}  // namespace dep
