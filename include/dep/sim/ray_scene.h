#pragma once
/// @file Embree ray casting against the ground truth: one BVH for the static triangles (built once)
/// and a small separate scene for the walker boxes (rebuilt each frame).

#include <memory>
#include <optional>
#include <vector>

#include "dep/core/aabb.h"
#include "dep/geometry/camera_model.h"
#include "dep/geometry/depth_image.h"
#include "dep/sim/triangle_mesh.h"

namespace dep {

/// Ray-casting scene. Triangles are double-sided. Not copyable; queries are const and thread-safe
/// between calls to setDynamicBoxes().
class RayScene {
 public:
  explicit RayScene(const TriangleMesh& static_mesh);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  /// Replaces the dynamic boxes (walker bodies). Cheap: only the small dynamic BVH is rebuilt.
  void setDynamicBoxes(const std::vector<Aabb>& boxes);

  /// Distance along unit direction `dir` to the first hit within [0, t_max], static or dynamic.
  [[nodiscard]] std::optional<double> raycast(const Vec3& origin, const Vec3& dir,
                                              double t_max) const;

  /// Renders a depth image (depth along the optical axis, kNoReturn beyond range) from body pose
  /// `pose` through `camera`, using packets of rays.
  void renderDepth(const CameraModel& camera, const Pose& pose, DepthImage* out) const;

  /// Distance from p to the nearest static triangle, searched up to max_distance_m (returns
  /// max_distance_m if nothing is closer).
  [[nodiscard]] double distanceToStatic(const Vec3& p, double max_distance_m) const;

  /// Indices of static triangles whose bounding boxes overlap `box` (candidates for exact tests).
  [[nodiscard]] std::vector<std::uint32_t> staticTrianglesNear(const Aabb& box) const;

  [[nodiscard]] const TriangleMesh& staticMesh() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// Exact test: does the closed triangle (a, b, c) intersect the closed box? (separating axes)
[[nodiscard]] bool triangleIntersectsBox(const Vec3& a, const Vec3& b, const Vec3& c,
                                         const Aabb& box);

}  // namespace dep
