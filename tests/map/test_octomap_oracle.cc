// Oracle: DEP's integration against OctoMap's own insertPointCloud on the same scans.
//
// Fairness. Same sensor origin, same max range (4 m), same probabilities and clamping, same
// lattice (OctoMap's keys are origin-anchored like dep::VoxelLattice), and OctoMap is given, per
// pixel, exactly the end point DEP integrates:
// - a pixel with a return within range: its world point (a hit, free space before it);
// - a pixel without a return (+inf): a point twice the range away along the pixel ray, which
//   OctoMap's maxrange clipping turns into a free-only ray ending at range_m -- the semantics DEP
//   gives +inf pixels (free up to the range limit, the voxel holding the limit not updated);
// - in the "returns only" variants, no-return pixels are set to NaN, which DEP ignores, and are
//   not given to OctoMap at all.
// We then compare the three-valued state of every voxel inside the grid that either map knows.
//
// What is expected. RaySampling::kPerPixel casts OctoMap's rays and must agree on (nearly) every
// voxel. RaySampling::kSampled casts far fewer rays; where the per-pixel rays' union has a
// boundary (frustum sides, silhouettes, the range limit) a few voxels differ. It must agree on
// >= 99% of the voxels on rays with returns; with range-limited no-return rays the residual at
// the 4 m sphere is larger for the 640x480 camera (measured ~98.7-99.0%), so that variant has a
// 98.5% bound.

#include <gtest/gtest.h>
#include <octomap/OcTree.h>

#include <algorithm>
#include <cmath>
#include <cstdio>
#include <limits>
#include <string>

#include "analytic_scene.h"
#include "dep/map/occupancy_map.h"

namespace dep {
namespace {

octomap::Pointcloud toPointcloud(const DepthImage& image, const CameraModel& camera) {
  octomap::Pointcloud cloud;
  const Isometry3 t = camera.cameraToWorld(image.body_pose);
  for (int v = 0; v < image.height; ++v) {
    for (int u = 0; u < image.width; ++u) {
      const double d = image.at(u, v);
      if (std::isnan(d)) continue;
      const Vec3 ray = t.linear() * camera.pixelRay(u, v);
      const Vec3 p = std::isfinite(d)
                         ? Vec3(t.translation() + d * ray)
                         : Vec3(t.translation() + (2.0 * camera.range_m() / ray.norm()) * ray);
      cloud.push_back(static_cast<float>(p.x()), static_cast<float>(p.y()),
                      static_cast<float>(p.z()));
    }
  }
  return cloud;
}

VoxelState octoState(const octomap::OcTree& tree, const Vec3& c) {
  const octomap::OcTreeNode* n = tree.search(c.x(), c.y(), c.z());
  if (n == nullptr) return VoxelState::kUnknown;
  return tree.isNodeOccupied(n) ? VoxelState::kOccupied : VoxelState::kFree;
}

struct Agreement {
  std::int64_t compared = 0;
  std::int64_t agree = 0;
  std::int64_t occupied_both = 0;
  std::int64_t occupied_either = 0;
  [[nodiscard]] double ratio() const {
    return compared == 0 ? 0.0 : static_cast<double>(agree) / static_cast<double>(compared);
  }
};

Agreement compare(const OccupancyMap& map, const octomap::OcTree& tree) {
  Agreement a;
  const VoxelBlockRange& r = map.range();
  for (std::int64_t k = 0; k < r.count(); ++k) {
    const VoxelIndex i = r.fromLinear(k);
    const VoxelState ours = map.state(i);
    const VoxelState theirs = octoState(tree, map.lattice().center(i));
    if (ours == VoxelState::kUnknown && theirs == VoxelState::kUnknown) continue;
    ++a.compared;
    a.agree += ours == theirs;
    const bool oo = ours == VoxelState::kOccupied;
    const bool to = theirs == VoxelState::kOccupied;
    a.occupied_both += oo && to;
    a.occupied_either += oo || to;
  }
  return a;
}

struct Scene {
  std::string name;
  test::AnalyticScene scene;
  Aabb bounds;
  std::vector<Pose> poses;
};

Scene roomScene() {
  // Walls at x = -2.93 / 3.07, y = -2.51 / 2.49, z = 0.03 / 2.87: none on a voxel face.
  return {"room",
          test::officeRoom(),
          Aabb(Vec3(-3.5, -3.0, -0.2), Vec3(3.5, 3.0, 3.2)),
          {{Vec3(-1.9, -1.2, 1.2), 0.3},
           {Vec3(-1.5, -0.9, 1.4), 0.9},
           {Vec3(-0.4, 1.6, 0.9), -1.1},
           {Vec3(0.2, -1.8, 1.7), 2.0},
           {Vec3(-2.2, 1.9, 1.1), -0.6},
           {Vec3(0.5, 0.0, 1.5), 3.0}}};
}

Scene openScene() {
  // A slanted ground plane and two boxes, many rays without a return; the bounds are smaller
  // than the sensor's reach so rays are also clipped at the grid faces.
  test::AnalyticScene s;
  s.planes.push_back({Vec3(0.05, -0.08, 1.0).normalized(), 0.11});
  s.boxes.push_back(Aabb(Vec3(1.37, -0.61, 0.0), Vec3(2.03, 0.49, 1.77)));
  s.boxes.push_back(Aabb(Vec3(2.91, 0.83, 0.0), Vec3(3.33, 1.41, 0.67)));
  return {"open",
          s,
          Aabb(Vec3(-1.0, -2.5, -0.5), Vec3(3.1, 2.5, 2.5)),
          {{Vec3(-0.3, 0.1, 1.0), 0.05}, {Vec3(0.2, -1.0, 1.3), 0.6}, {Vec3(0.4, 1.2, 0.8), -0.4}}};
}

void runOracle(const Scene& sc, const CameraParams& camera_params, RaySampling sampling,
               bool returns_only, double min_ratio, int max_frames = 100) {
  const CameraModel camera(camera_params);
  OccupancyMapParams params;
  params.ray_sampling = sampling;
  OccupancyMap map(params, sc.bounds);
  octomap::OcTree tree(map.resolution());
  tree.setProbHit(0.7);
  tree.setProbMiss(0.4);
  tree.setClampingThresMin(0.12);
  tree.setClampingThresMax(0.97);
  tree.setOccupancyThres(0.5);
  int frames = 0;
  double worst = 1.0;
  for (const Pose& pose : sc.poses) {
    if (frames == max_frames) break;
    DepthImage image = sc.scene.render(camera, pose);
    if (returns_only) {
      for (float& d : image.depth_m) {
        if (std::isinf(d)) d = std::numeric_limits<float>::quiet_NaN();
      }
    }
    map.integrate(image, camera);
    const Vec3 o = camera.cameraToWorld(pose).translation();
    tree.insertPointCloud(toPointcloud(image, camera),
                          octomap::point3d(static_cast<float>(o.x()), static_cast<float>(o.y()),
                                           static_cast<float>(o.z())),
                          camera.range_m());
    ++frames;
    const Agreement a = compare(map, tree);
    worst = std::min(worst, a.ratio());
    SCOPED_TRACE(sc.name + " after frame " + std::to_string(frames));
    EXPECT_GT(a.compared, 500);
    EXPECT_GE(a.ratio(), min_ratio) << a.agree << " of " << a.compared << " cells agree";
    // Occupied voxels are few; nearly all must agree (they only differ through free-space rays
    // reaching a voxel hit in an earlier frame).
    EXPECT_GE(static_cast<double>(a.occupied_both), 0.98 * static_cast<double>(a.occupied_either))
        << a.occupied_both << " of " << a.occupied_either << " occupied cells agree";
  }
  std::printf("[ oracle   ] %s %dx%d: worst agreement over %d frames %.4f\n", sc.name.c_str(),
              camera_params.width_px, camera_params.height_px, frames, worst);
}

TEST(OctomapOracle, PerPixelMatchesOctomapInRoom) {
  runOracle(roomScene(), CameraParams{}, RaySampling::kPerPixel, false, 0.999);
}
TEST(OctomapOracle, PerPixelMatchesOctomapInOpenScene) {
  runOracle(openScene(), CameraParams{}, RaySampling::kPerPixel, false, 0.999);
}
TEST(OctomapOracle, PerPixelMatchesOctomapWithPaperCamera) {
  runOracle(roomScene(), CameraParams::paper(), RaySampling::kPerPixel, false, 0.999, 2);
}
TEST(OctomapOracle, SampledReturnsOnlyInRoom) {
  runOracle(roomScene(), CameraParams{}, RaySampling::kSampled, true, 0.99);
}
TEST(OctomapOracle, SampledReturnsOnlyInOpenScene) {
  runOracle(openScene(), CameraParams{}, RaySampling::kSampled, true, 0.99);
}
TEST(OctomapOracle, SampledReturnsOnlyWithPaperCamera) {
  runOracle(roomScene(), CameraParams::paper(), RaySampling::kSampled, true, 0.99, 3);
}
TEST(OctomapOracle, SampledWithRangeLimitedRaysInRoom) {
  runOracle(roomScene(), CameraParams{}, RaySampling::kSampled, false, 0.99);
}
TEST(OctomapOracle, SampledWithRangeLimitedRaysInOpenScene) {
  runOracle(openScene(), CameraParams{}, RaySampling::kSampled, false, 0.99);
}
TEST(OctomapOracle, SampledWithRangeLimitedRaysWithPaperCamera) {
  runOracle(roomScene(), CameraParams::paper(), RaySampling::kSampled, false, 0.985, 3);
}

}  // namespace
}  // namespace dep
