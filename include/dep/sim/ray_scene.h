#pragma once
/// @file Embree ray casting against the ground truth: one BVH for the static triangles (built once)
/// and a small separate scene for the walker boxes (rebuilt each frame).

#include <cstdint>
#include <memory>
#include <optional>
#include <vector>

#include "dep/core/aabb.h"
#include "dep/geometry/camera_model.h"
#include "dep/geometry/depth_image.h"
#include "dep/sim/triangle_mesh.h"

namespace dep {

/// Ray-casting scene. Triangles are double-sided. Not copyable; queries are const and thread-safe
/// between calls to setDynamicBoxes() (which must not run concurrently with any query). Geometry is
/// held in float precision (Embree), so hit distances are accurate to about 1e-6 relative.
class RayScene {
 public:
  /// Copies the mesh and builds the static BVH once (high quality). O(n log n).
  explicit RayScene(const TriangleMesh& static_mesh);
  ~RayScene();
  RayScene(const RayScene&) = delete;
  RayScene& operator=(const RayScene&) = delete;

  /// Replaces the dynamic boxes (walker bodies; each a closed box of 12 triangles). Cheap: only
  /// the small dynamic BVH is rebuilt, the static one is untouched. Empty boxes are skipped.
  void setDynamicBoxes(const std::vector<Aabb>& boxes);
  /// The boxes last given to setDynamicBoxes().
  [[nodiscard]] const std::vector<Aabb>& dynamicBoxes() const;

  /// Distance along `dir` (normalised internally; a zero vector hits nothing) to the first hit
  /// within [0, t_max] [m], static or dynamic; nothing if the ray is free up to t_max.
  [[nodiscard]] std::optional<double> raycast(const Vec3& origin, const Vec3& dir,
                                              double t_max) const;
  /// As raycast(), against the static triangles only.
  [[nodiscard]] std::optional<double> raycastStatic(const Vec3& origin, const Vec3& dir,
                                                    double t_max) const;

  /// Renders a depth image from body pose `pose` through `camera`: per pixel the depth along the
  /// optical axis of the first hit (static or dynamic) whose Euclidean distance is within
  /// camera.range_m(), else DepthImage::kNoReturn. Resizes `out` if needed and sets its
  /// body_pose (not its stamp). Traces 4x4-pixel packets (rtcIntersect16); dynamic boxes are
  /// traced only for tiles their screen-space bounds cover. Single-threaded.
  void renderDepth(const CameraModel& camera, const Pose& pose, DepthImage* out) const;

  /// Distance from p to the nearest static triangle, searched up to max_distance_m (returns
  /// max_distance_m if nothing is closer). Embree closest-point query; exact up to rounding.
  [[nodiscard]] double distanceToStatic(const Vec3& p, double max_distance_m) const;
  /// Distance from the closed box to the nearest static triangle (0 if one touches it), searched
  /// up to max_distance_m (returned if nothing is closer). Exact box-triangle distances
  /// (boxTriangleDistance) on the candidates of a closest-point query around the box centre.
  [[nodiscard]] double distanceToStatic(const Aabb& box, double max_distance_m) const;

  /// Indices of static triangles whose bounding boxes overlap the closed `box` (candidates for
  /// exact tests), sorted ascending, without duplicates.
  [[nodiscard]] std::vector<std::uint32_t> staticTrianglesNear(const Aabb& box) const;
  /// True if some static triangle intersects the closed box (exact, triangleIntersectsBox).
  [[nodiscard]] bool staticIntersects(const Aabb& box) const;

  [[nodiscard]] const TriangleMesh& staticMesh() const;

 private:
  struct Impl;
  std::unique_ptr<Impl> impl_;
};

/// The point of the closed triangle (a, b, c) closest to p (degenerate triangles allowed).
[[nodiscard]] Vec3 closestPointOnTriangle(const Vec3& p, const Vec3& a, const Vec3& b,
                                          const Vec3& c);

/// Euclidean distance between the closed triangle (a, b, c) and the closed box: 0 if they
/// intersect, else the minimum over vertex-to-other-body and edge-edge distances (which is exact
/// for two disjoint convex polytopes).
[[nodiscard]] double boxTriangleDistance(const Vec3& a, const Vec3& b, const Vec3& c,
                                         const Aabb& box);

}  // namespace dep
