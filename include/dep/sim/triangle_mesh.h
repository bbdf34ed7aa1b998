#pragma once
/// @file Indexed triangle soup in the world frame: the static geometry of a world.

#include <array>
#include <cstdint>
#include <vector>

#include "dep/core/aabb.h"
#include "dep/core/types.h"

namespace dep {

/// Triangles as indices into a vertex array (float precision: what Embree consumes).
struct TriangleMesh {
  std::vector<Vec3f> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;

  [[nodiscard]] std::size_t triangleCount() const { return triangles.size(); }
  [[nodiscard]] bool empty() const { return triangles.empty(); }
  /// Bounding box of the vertices referenced by triangles.
  [[nodiscard]] Aabb bounds() const;
  /// Appends `other`, transformed by `T_world_other` (which may include scaling via `scale`,
  /// applied before the transform).
  void append(const TriangleMesh& other, const Isometry3& T_world_other,
              const Vec3& scale = Vec3::Ones());
  /// Vertex positions of triangle i.
  [[nodiscard]] std::array<Vec3, 3> triangle(std::size_t i) const;
};

/// An axis-aligned box as 12 triangles (for primitives and walker proxies).
[[nodiscard]] TriangleMesh makeBoxMesh(const Vec3& size_m);
/// A closed cylinder along +z centred at the origin, `segments` facets around.
[[nodiscard]] TriangleMesh makeCylinderMesh(double radius_m, double length_m, int segments = 24);
/// A UV sphere centred at the origin.
[[nodiscard]] TriangleMesh makeSphereMesh(double radius_m, int segments = 16);
/// A square plane of the given size in the xy plane with normal +z (two triangles).
[[nodiscard]] TriangleMesh makePlaneMesh(const Vec3& normal, double size_x_m, double size_y_m);

}  // namespace dep
