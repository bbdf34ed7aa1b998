#pragma once
/// @file Indexed triangle soup in the world frame: the static geometry of a world.

#include <array>
#include <cstdint>
#include <optional>
#include <vector>

#include "dep/core/aabb.h"
#include "dep/core/types.h"

namespace dep {

/// Triangles as indices into a vertex array (float precision: what Embree consumes). Triangles
/// built here are wound counter-clockwise seen from outside (outward normals); ray casting treats
/// them as double-sided anyway.
struct TriangleMesh {
  std::vector<Vec3f> vertices;
  std::vector<std::array<std::uint32_t, 3>> triangles;

  [[nodiscard]] std::size_t triangleCount() const { return triangles.size(); }
  [[nodiscard]] bool empty() const { return triangles.empty(); }
  /// Bounding box of the vertices referenced by triangles (empty box for an empty mesh). O(n).
  [[nodiscard]] Aabb bounds() const;
  /// Appends `other`, transformed by `T_world_other` (which may include scaling via `scale`,
  /// applied before the transform). A scale with an odd number of negative components mirrors the
  /// mesh; the winding is flipped so the normals stay outward.
  void append(const TriangleMesh& other, const Isometry3& T_world_other,
              const Vec3& scale = Vec3::Ones());
  /// Vertex positions of triangle i.
  [[nodiscard]] std::array<Vec3, 3> triangle(std::size_t i) const;
  /// Bounding box of triangles [first, first + count) (empty box if count is 0).
  [[nodiscard]] Aabb bounds(std::size_t first, std::size_t count) const;
};

/// An axis-aligned box centred at the origin as 8 vertices and 12 triangles (for primitives and
/// walker proxies). Closed and outward-wound.
[[nodiscard]] TriangleMesh makeBoxMesh(const Vec3& size_m);
/// A closed cylinder along +z centred at the origin, `segments` facets around (at least 3): the
/// vertices lie on the circle, so the facets are inscribed. 2 + 2*segments vertices and
/// 4*segments triangles; closed and outward-wound.
[[nodiscard]] TriangleMesh makeCylinderMesh(double radius_m, double length_m, int segments = 24);
/// A UV sphere centred at the origin with `segments` meridians (at least 3) and max(2,
/// segments / 2) latitude bands; the vertices lie on the sphere (inscribed facets).
/// 2 + segments*(bands - 1) vertices and 2*segments*(bands - 1) triangles; closed, outward-wound.
[[nodiscard]] TriangleMesh makeSphereMesh(double radius_m, int segments = 16);
/// A rectangle of size_x_m by size_y_m centred at the origin, facing `normal` (two triangles,
/// wound so their normal is `normal`). For normal +z it lies in the xy plane with its sides along
/// x and y; otherwise it is that rectangle rotated by the shortest rotation taking +z to `normal`
/// (SDF <plane> semantics). A zero normal is treated as +z.
[[nodiscard]] TriangleMesh makePlaneMesh(const Vec3& normal, double size_x_m, double size_y_m);

/// Exact test: does the closed triangle (a, b, c) intersect the closed box? Separating-axis test
/// (3 box axes, the triangle normal, 9 edge cross products); degenerate triangles (segments,
/// points) are handled. Implemented in ray_scene.cc.
[[nodiscard]] bool triangleIntersectsBox(const Vec3& a, const Vec3& b, const Vec3& c,
                                         const Aabb& box);

/// Index of the first triangle of `mesh` that intersects the closed box (exact test), or nothing
/// if none does. Brute force, O(triangles).
[[nodiscard]] std::optional<std::size_t> firstTriangleInBox(const TriangleMesh& mesh,
                                                            const Aabb& box);

/// True if `p` lies inside the solid the mesh bounds: rays in 14 fixed directions from p mostly
/// (at least 12 of those that hit) hit a triangle from behind first (outward-wound meshes, as every
/// primitive builder makes). Works for unions of overlapping closed primitives, where parity
/// counting fails. O(14 * triangles).
[[nodiscard]] bool pointInsideSolid(const TriangleMesh& mesh, const Vec3& p);

}  // namespace dep
