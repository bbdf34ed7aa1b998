// OctoMap export: the .bt file read back by liboctomap holds the map's known voxels; failures
// name the path and leave nothing behind.

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <filesystem>
#include <fstream>
#include <string>

#include "analytic_scene.h"
#include "dep/core/config_error.h"
#include "dep/map/octomap_conversion.h"
#include "dep/map/octomap_export.h"

namespace dep {
namespace {

namespace fs = std::filesystem;

OccupancyMap roomMap() {
  OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(-3.5, -3.0, -0.2), Vec3(3.5, 3.0, 3.2)));
  const CameraModel camera{CameraParams{}};
  const test::AnalyticScene scene = test::officeRoom();
  for (const Pose& pose : {Pose{Vec3(-1.9, -1.2, 1.2), 0.3}, Pose{Vec3(0.3, 1.6, 1.0), -2.0}}) {
    map.integrate(scene.render(camera, pose), camera);
  }
  return map;
}

fs::path scratchDir(const std::string& name) {
  const fs::path dir = fs::path(::testing::TempDir()) / ("dep_test_map_" + name);
  fs::remove_all(dir);
  fs::create_directories(dir);
  return dir;
}

TEST(OctomapExport, ConversionKeepsLogOdds) {
  const OccupancyMap map = roomMap();
  const auto tree = toOcTree(map);
  EXPECT_DOUBLE_EQ(tree->getResolution(), map.resolution());
  std::int64_t known = 0;
  for (std::int64_t k = 0; k < map.range().count(); ++k) {
    const VoxelIndex i = map.range().fromLinear(k);
    const Vec3 c = map.lattice().center(i);
    const octomap::OcTreeNode* n = tree->search(c.x(), c.y(), c.z());
    if (map.state(i) == VoxelState::kUnknown) {
      EXPECT_EQ(n, nullptr);
      continue;
    }
    ++known;
    ASSERT_NE(n, nullptr);
    EXPECT_EQ(n->getLogOdds(), map.logOdds(i));
    EXPECT_EQ(tree->isNodeOccupied(n), map.state(i) == VoxelState::kOccupied);
  }
  EXPECT_EQ(known, map.knownCount());
  EXPECT_EQ(static_cast<std::int64_t>(tree->getNumLeafNodes()), known);
}

TEST(OctomapExport, BinaryFileRoundTrip) {
  const OccupancyMap map = roomMap();
  const fs::path path = scratchDir("roundtrip") / "map.bt";
  // The library never prints (liboctomap's own writer does).
  ::testing::internal::CaptureStderr();
  ::testing::internal::CaptureStdout();
  writeOctomapBinary(map, path);
  EXPECT_EQ(::testing::internal::GetCapturedStdout(), "");
  EXPECT_EQ(::testing::internal::GetCapturedStderr(), "");
  ASSERT_TRUE(fs::exists(path));
  EXPECT_FALSE(fs::exists(path.string() + ".tmp"));
  octomap::OcTree tree(0.1);
  ASSERT_TRUE(tree.readBinary(path.string()));
  EXPECT_DOUBLE_EQ(tree.getResolution(), 0.2);
  for (std::int64_t k = 0; k < map.range().count(); ++k) {
    const VoxelIndex i = map.range().fromLinear(k);
    const Vec3 c = map.lattice().center(i);
    const octomap::OcTreeNode* n = tree.search(c.x(), c.y(), c.z());
    const VoxelState s = map.state(i);
    if (s == VoxelState::kUnknown) {
      EXPECT_EQ(n, nullptr) << i.transpose();
    } else {
      ASSERT_NE(n, nullptr) << i.transpose();
      EXPECT_EQ(tree.isNodeOccupied(n), s == VoxelState::kOccupied) << i.transpose();
    }
  }
  // Writing again replaces the file.
  writeOctomapBinary(OccupancyMap(OccupancyMapParams{}, map.bounds()), path);
  octomap::OcTree empty(0.1);
  ASSERT_TRUE(empty.readBinary(path.string()));
  EXPECT_EQ(empty.size(), 0u);
}

TEST(OctomapExport, UnwritablePathThrowsNamingItAndLeavesNothing) {
  const OccupancyMap map(OccupancyMapParams{}, Aabb(Vec3(0, 0, 0), Vec3(1, 1, 1)));
  const fs::path missing = scratchDir("missing") / "no_such_folder" / "map.bt";
  try {
    writeOctomapBinary(map, missing);
    FAIL() << "no ConfigError";
  } catch (const ConfigError& e) {
    EXPECT_NE(std::string(e.what()).find(missing.string()), std::string::npos) << e.what();
  }
  EXPECT_FALSE(fs::exists(missing.parent_path()));
  // A path that is an existing, non-empty folder cannot be replaced by the file.
  const fs::path dir = scratchDir("isdir") / "taken";
  fs::create_directories(dir);
  std::ofstream(dir / "keep.txt") << "x";
  EXPECT_THROW(writeOctomapBinary(map, dir), ConfigError);
  EXPECT_TRUE(fs::is_directory(dir));
  EXPECT_FALSE(fs::exists(dir.string() + ".tmp"));
}

}  // namespace
}  // namespace dep
